# The audit's freshness. results/audit.txt names the sha256 of every file it calls OK (each
# log and table, and each table's provenance record). When one has changed or gone since,
# the audit runs again, and a missing log or table is made again on the way. Nothing is
# removed or written while Snakemake reads the Snakefile (a dry run and --lint change no
# file): Snakemake's own rules see to it, and the stale report is removed only once jobs
# start (onstart, below).
#   - A file changed after the audit is newer than its report: the audit runs again.
#   - The audit's parameter `certified` is one sha256 of every file it reads, and a
#     changed parameter runs a job again (Snakemake's records in .snakemake/): so a file
#     changed under an older time does too. Snakemake computes it again just before the
#     job runs and records that one, so a file made again on the way counts once.
#   - The default target (`all`) lists every file the audit reads: one that is gone is
#     made again, and the audit and everything made from it after it. (Snakemake alone
#     leaves a missing intermediate file missing while what was made from it is newer.)
# A sweep point's files are under results/sweep/<point>/ (ROOT), which Snakemake puts
# before the rules' paths.

import hashlib
import os
import sys

from tdcbim.data.audit import stale_report
from tdcbim.data.files import sha256_file

ROOT = f"results/sweep/{POINT}/" if POINT is not None else ""
AUDIT = f"{ROOT}results/audit.txt"
_stale = stale_report(AUDIT)  # reads the files it names, writes nothing
if _stale:
    print(f"{AUDIT}: {_stale}; the audit runs again", file=sys.stderr)


# A report that no longer holds is removed when the jobs start (Snakemake runs `onstart`
# in a real run only, never in a dry run or --lint), so that a run that stops before the
# audit leaves no stale OK behind.
onstart:
    if _stale and os.path.isfile(AUDIT):
        os.remove(AUDIT)
        print(f"{AUDIT}: removed (it no longer holds)", file=sys.stderr)


def audit_reads(wildcards):
    """Every file the audit rule reads, as its job names them."""
    return [
        path
        for item in rules.audit.input
        for path in (item(wildcards) if callable(item) else [item])
    ]


def certified(wildcards):
    """One sha256 of every file the audit reads: each path with its own sha256, or
    `missing` (the audit's parameter; a function of the wildcards alone, as Snakemake
    compares only those)."""
    digest = hashlib.sha256()
    for path in audit_reads(wildcards):
        own = sha256_file(path) if os.path.isfile(path) else "missing"
        digest.update(f"{path} {own}\n".encode())
    return digest.hexdigest()
