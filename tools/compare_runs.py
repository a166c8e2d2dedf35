"""Is a run the same as another? Compares two run folders log by log and file by file.

    python tools/compare_runs.py A B

A and B are each a published run (docs/results/...) or a workflow's working directory
(its results/ and figures/ are looked in). For every MCAP log found in both, the
messages (topic, log time, payload bytes) and the attachments must be identical, and the
metadata too, less the keys that name the code rather than the run (`git_revision`,
the package versions, and `evolution_sha256`, which follows from the revision).
summary.md, summary.csv, metrics.csv and every figure (PNG) must be byte-identical.
Prints one line per difference and exits 1 if there is any; else prints
"same run: N logs, M files" and exits 0.

Used to check that a refactor changes no result (the default run before and after).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from mcap.reader import make_reader

# the folders of a run's logs (not a nested published run's)
LOGS = ("evolution", "learning", "traces", "composition", "best_curve")
FILES = ("summary.md", "summary.csv", "metrics.csv")
# keys that name the code rather than the run; an evolution log's sha256 changes with its revision
CODE_KEYS = {"git_revision", "tdcbim", "python", "numpy", "numba", "mcap", "evolution_sha256"}


def _roots(folder: Path) -> tuple[Path, Path]:
    """(where the logs and tables are, where the figures are) of a run folder."""
    if (folder / "results").is_dir():
        return folder / "results", folder / "figures"
    return folder, folder


def _logs(root: Path) -> dict[str, Path]:
    found = (p for sub in LOGS for p in sorted((root / sub).rglob("*.mcap")))
    return {str(p.relative_to(root)): p for p in found}


def _content(path: Path):
    with open(path, "rb") as fh:
        reader = make_reader(fh)
        messages = [(c.topic, m.log_time, m.data) for _, c, m in reader.iter_messages(log_time_order=False)]
        attachments = [(a.name, a.media_type, a.data) for a in reader.iter_attachments()]
        metadata = {m.name: {k: v for k, v in m.metadata.items() if k not in CODE_KEYS} for m in reader.iter_metadata()}
    return messages, attachments, metadata


def compare(a: Path, b: Path) -> tuple[list[str], int, int]:
    """The differences between runs a and b, the number of logs and of files compared."""
    (la, fa), (lb, fb) = _roots(a), _roots(b)
    out = []
    logs_a, logs_b = _logs(la), _logs(lb)
    for name in sorted(set(logs_a) ^ set(logs_b)):
        out.append(f"{name}: only in {a if name in logs_a else b}")
    common = sorted(set(logs_a) & set(logs_b))
    for name in common:
        (ma, aa, da), (mb, ab, db) = _content(logs_a[name]), _content(logs_b[name])
        if ma != mb:
            first = next((i for i, (x, y) in enumerate(zip(ma, mb)) if x != y), min(len(ma), len(mb)))
            out.append(f"{name}: messages differ ({len(ma)} vs {len(mb)}; first at {first})")
        if aa != ab:
            out.append(f"{name}: attachments differ")
        if da != db:
            keys = sorted(
                {
                    f"{r}.{k}"
                    for r in set(da) | set(db)
                    for k in set(da.get(r, {})) | set(db.get(r, {}))
                    if da.get(r, {}).get(k) != db.get(r, {}).get(k)
                }
            )
            out.append(f"{name}: metadata differ ({', '.join(keys)})")
    files = [(la / f, lb / f) for f in FILES]
    files += [(fa / p.name, fb / p.name) for p in sorted(fa.glob("*.png"))]
    files += [(fa / p.name, fb / p.name) for p in sorted(fb.glob("*.png")) if not (fa / p.name).exists()]
    n = 0
    for x, y in files:
        if not x.is_file() or not y.is_file():
            if x.is_file() or y.is_file():
                out.append(f"{x.name}: only in {a if x.is_file() else b}")
            continue
        n += 1
        if x.read_bytes() != y.read_bytes():
            out.append(f"{x.name}: differs")
    return out, len(common), n


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("a", type=Path, help="a run folder (published, or a working directory)")
    parser.add_argument("b", type=Path, help="the other run folder")
    args = parser.parse_args(argv)
    diffs, logs, files = compare(args.a, args.b)
    for line in diffs:
        print(line)
    if not diffs:
        print(f"same run: {logs} logs, {files} files")
    return 1 if diffs else 0


if __name__ == "__main__":
    sys.exit(main())
