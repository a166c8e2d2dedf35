"""Publish a finished run under docs/results/, or put a published run back under results/.

    python tools/publish.py DEST              results/ and figures/ -> DEST (e.g. docs/results)
    python tools/publish.py --restore SRC     SRC -> results/, ready for `snakemake`

Publishing copies what a reader needs to audit and rebuild a run without simulating it:
the resolved configs (results/config/), every MCAP log (evolution, learning tests,
traces), the claims table (summary.md, summary.csv), metrics.csv, the audit's report and
the figures (PNG). The tables are left out: they are rebuilt from the logs, byte for byte
(the audit checks it). Files of an earlier publication in DEST that this run lacks are
removed, so DEST holds one run.

Restoring copies the configs and logs back under results/ and makes each log newer than
the config it was made from and every learning and trace log newer than the evolution
logs (a copy keeps no order of times), so that `snakemake` with the run's config file
runs only the aggregation, the figures, the summary and the audit. A test does this for
every published run and compares the result with the published files, byte for byte.
"""

from __future__ import annotations

import argparse
import os
import shutil
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
LOGS = ("evolution", "learning", "traces")  # in the order their jobs run
FILES = ("summary.md", "summary.csv", "metrics.csv", "audit.txt")


def publish(dest: Path, results: Path = ROOT / "results", figures: Path = ROOT / "figures") -> list[Path]:
    """Copy a finished run into dest; returns the files written."""
    missing = [results / f for f in FILES if not (results / f).is_file()]
    if missing:
        raise SystemExit(f"publish: {missing[0]} is missing: run the workflow to the end first")
    for name in ("config", *LOGS):
        shutil.rmtree(dest / name, ignore_errors=True)
    for png in dest.glob("*.png"):
        png.unlink()
    dest.mkdir(parents=True, exist_ok=True)
    written = []
    for name in ("config", *LOGS):
        for src in sorted((results / name).rglob("*")):
            if src.is_file() and (name == "config" or src.suffix == ".mcap"):
                out = dest / src.relative_to(results)
                out.parent.mkdir(parents=True, exist_ok=True)
                written.append(Path(shutil.copyfile(src, out)))
    for name in FILES:
        written.append(Path(shutil.copyfile(results / name, dest / name)))
    for png in sorted(figures.glob("*.png")):
        written.append(Path(shutil.copyfile(png, dest / png.name)))
    return written


def restore(src: Path, results: Path = ROOT / "results") -> list[Path]:
    """Put a published run's configs and logs under results/, newest last; returns the logs."""
    if not (src / "config").is_dir():
        raise SystemExit(f"restore: {src} holds no config/ folder: not a published run")
    for name in ("config", *LOGS):
        if (src / name).is_dir():
            shutil.copytree(src / name, results / name, dirs_exist_ok=True)
    stamp = max(p.stat().st_mtime_ns for p in (results / "config").glob("*.yaml"))
    logs = []
    for name in LOGS:  # each kind one second after the one it is made from
        stamp += 1_000_000_000
        for log in sorted((results / name).rglob("*.mcap")) if (results / name).is_dir() else []:
            os.utime(log, ns=(stamp, stamp))
            logs.append(log)
    return logs


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("folder", type=Path, help="where to publish to, or with --restore where to restore from")
    ap.add_argument("--restore", action="store_true", help="put the published run in FOLDER back under results/")
    args = ap.parse_args(argv)
    if args.restore:
        logs = restore(args.folder)
        print(f"restored {len(logs)} logs and the configs of {args.folder} under results/", file=sys.stderr)
    else:
        files = publish(args.folder)
        print(f"published {len(files)} files to {args.folder}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
