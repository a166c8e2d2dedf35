"""Publish a finished run under docs/results/, or put a published run back under results/.

    python tools/publish.py DEST              results/ and figures/ -> DEST (e.g. docs/results/default)
    python tools/publish.py --restore SRC --directory DIR
                                              SRC -> DIR/results/, for `snakemake --directory DIR`
    python tools/publish.py --adult-sweep DEST --results DIR/results
                                              an adult sweep (target adult_sweep) -> DEST

Publishing copies what a reader needs to audit and rebuild a run without simulating it:
the resolved configs (results/config/), every MCAP log (evolution, learning tests,
traces, composition read-outs, best curves), the claims table (summary.md, summary.csv), metrics.csv,
the audit's report (and its replay certificate, replay.json and replay.md, where the run
has one) and the figures (PNG). The tables are left out: they are rebuilt from the logs,
byte for byte (the audit checks it). Files of an earlier publication in DEST that this
run lacks are removed, so DEST holds one run. Last, DEST gets its data package and its
Workflow Run RO-Crate (tools/crate.py): what a rebuild's tables hold, and every file with
its sha256.

Restoring first checks the folder against its crate (crate.check): a file missing,
changed or not listed, in it or a nested crate, refuses it with one line. Then it copies
the configs and logs back under results/ and makes each log newer than the config it
was made from and every learning and trace log newer than the evolution logs (a copy
keeps no order of times), so that `snakemake` with the run's config file runs only the
aggregation, the figures, the summary and the audit. It writes results/restored.json,
the log folders it put back: the workflow leaves out a stage of which the run holds no
logs (the best curve, in the runs published before it), so that nothing is simulated. A test does this for every
published run and compares the result with the published files, byte for byte.
DIR (default: the repository root) must not have run a workflow before: Snakemake's
records there (.snakemake/) would make the restored run's config look changed, and it
would simulate everything again. Such a folder is refused with one line.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))  # the tools beside this one
import crate  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
LOGS = ("evolution", "learning", "traces", "composition", "best_curve")  # in the order their jobs run
FILES = ("summary.md", "summary.csv", "metrics.csv", "audit.txt")
CERTIFICATE = ("replay.json", "replay.md")  # the audit's replay certificate, where the run has one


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
    for name in FILES + tuple(n for n in CERTIFICATE if (results / n).is_file()):
        written.append(Path(shutil.copyfile(results / name, dest / name)))
    for png in sorted(figures.glob("*.png")):
        written.append(Path(shutil.copyfile(png, dest / png.name)))
    written.append(crate.write(dest))  # the data package and the crate, of the files just written
    return written


ADULT_SWEEP = ("summary.md", "summary.csv", "adult_sweep.png", "audit.txt", *CERTIFICATE)  # results/adult_sweep/'s
ADULT_CONFIGS = ("adult.yaml", "report.yaml")  # the configs its jobs and its audit read


def publish_adult_sweep(dest: Path, results: Path) -> list[Path]:
    """Copy an adult sweep (results/adult_sweep/ of a run) into dest: its configs under
    config/, its logs (<condition>/run<R>.mcap), its read-out, figure, audit and replay
    certificate; then its data package and crate. A README.txt already in dest is kept
    (write it first: it says which published run's evolution logs the sweep read; each log
    names its own, evolution_log and evolution_sha256). Returns the files written."""
    src = results / "adult_sweep"
    missing = [src / f for f in ADULT_SWEEP if not (src / f).is_file()]
    if missing:
        raise SystemExit(f"publish: {missing[0]} is missing: run `snakemake adult_sweep` to the end first")
    for old in [dest / "config", *(p.parent for p in dest.glob("*/run*.mcap"))]:
        shutil.rmtree(old, ignore_errors=True)
    (dest / "config").mkdir(parents=True)
    written = [Path(shutil.copyfile(results / "config" / n, dest / "config" / n)) for n in ADULT_CONFIGS]
    for log in sorted(src.glob("*/run*.mcap")):
        (dest / log.parent.name).mkdir(exist_ok=True)
        written.append(Path(shutil.copyfile(log, dest / log.relative_to(src))))
    written += [Path(shutil.copyfile(src / n, dest / n)) for n in ADULT_SWEEP]
    written.append(crate.write(dest))
    return written


# Where each folder of a published run goes under results/, in the order its jobs run. The
# studies beyond the paper publish their arms' logs as logs/ and the reinforcers' evolution
# logs they read flat in evolution/.
RESTORED = (
    ("evolution", "evolution"),
    ("learning", "learning"),
    ("traces", "traces"),
    ("composition", "composition"),
    ("best_curve", "best_curve"),
    ("logs", "beyond/logs"),
)
MARKER = "restored.json"  # under results/: what a restore put back (workflow/rules/restored.smk reads it)


def restore(src: Path, results: Path = ROOT / "results") -> list[Path]:
    """Put a published run's configs and logs under results/, newest last, and MARKER, the
    log folders it put back; returns the logs.
    A folder whose files are not those its crate lists (crate.check: one missing, changed
    or unlisted, in it or a nested crate) is refused with one line, and nothing is copied."""
    if not (src / "config").is_dir():
        raise SystemExit(f"restore: {src} holds no config/ folder: not a published run")
    differ = crate.check(src)
    if differ:
        more = f" (and {len(differ) - 1} more)" if len(differ) > 1 else ""
        raise SystemExit(f"restore: {src} is not what its crate says: {differ[0]}{more}")
    shutil.copytree(src / "config", results / "config", dirs_exist_ok=True)
    stamp = max(p.stat().st_mtime_ns for p in (results / "config").glob("*.yaml"))
    logs = []
    for name, to in RESTORED:  # each kind one second after the one it is made from
        stamp += 1_000_000_000
        for log in sorted((src / name).rglob("*.mcap")) if (src / name).is_dir() else []:
            part = log.relative_to(src / name)
            if name == "evolution" and len(part.parts) == 1:
                part = "reinforcers" / part  # a study's evolution logs, published flat
            out = results / to / part
            out.parent.mkdir(parents=True, exist_ok=True)
            shutil.copyfile(log, out)
            os.utime(out, ns=(stamp, stamp))
            logs.append(out)
    folders = sorted({to for _, to in RESTORED for log in logs if log.is_relative_to(results / to)})
    marker = {"restored_from": str(src), "logs": folders}
    (results / MARKER).write_text(json.dumps(marker, indent=1) + "\n")
    return logs


def restore_into(src: Path, directory: Path) -> list[Path]:
    """restore() into a workflow directory that has not run a workflow yet."""
    used = [p for p in (directory / "results", directory / ".snakemake") if p.exists()]
    if used:
        raise SystemExit(
            f"restore: {directory} has run a workflow before ({used[0].name}/ is there), and Snakemake's records "
            "of that run would make it simulate again; restore into a new folder: --directory NEW"
        )
    return restore(src, directory / "results")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("folder", type=Path, help="where to publish to, or with --restore where to restore from")
    ap.add_argument("--restore", action="store_true", help="put the published run in FOLDER under DIR/results/")
    ap.add_argument("--directory", type=Path, default=ROOT, help="with --restore: a new workflow folder (default: .)")
    ap.add_argument("--adult-sweep", action="store_true", help="publish the adult sweep of --results to FOLDER")
    ap.add_argument("--results", type=Path, default=ROOT / "results", help="with --adult-sweep: the run's results/")
    args = ap.parse_args(argv)
    if args.adult_sweep:
        files = publish_adult_sweep(args.folder, args.results)
        print(f"published {len(files)} files of the adult sweep to {args.folder}", file=sys.stderr)
    elif args.restore:
        logs = restore_into(args.folder, args.directory)
        where = args.directory / "results"
        print(f"restored {len(logs)} logs and the configs of {args.folder} under {where}/", file=sys.stderr)
    else:
        files = publish(args.folder)
        print(f"published {len(files)} files to {args.folder}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
