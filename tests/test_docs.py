"""The README's links and images point at files that are in git (a fresh clone has them)."""

import re
import subprocess

from helpers import ROOT

LINK = re.compile(r"\]\(([^)#\s]+)\)")  # [text](path) and ![alt](path)


def test_every_local_file_the_readme_links_or_shows_is_in_git():
    tracked = set(subprocess.run(["git", "ls-files"], cwd=ROOT, capture_output=True, text=True).stdout.split())
    local = [p for p in LINK.findall((ROOT / "README.md").read_text()) if "://" not in p]
    assert local, "the README links no local file: the pattern is wrong"
    missing = [p for p in local if p not in tracked]
    assert not missing, f"linked from README.md but not in git: {missing}"
