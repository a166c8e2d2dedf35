# results/audit.txt names the sha256 of every file it calls OK. If one has changed or
# gone since, the report no longer holds: it is removed, so that the audit (and what
# depends on it) runs again, and a missing log or table is made again on the way
# (Snakemake alone would not re-make a missing intermediate file). A sweep point's files
# are under results/sweep/<point>/ (ROOT), which Snakemake puts before the rules' paths.

import os
import sys

from snakemake.exceptions import WorkflowError

from tdcbim.data.audit import stale_report

ROOT = f"results/sweep/{POINT}/" if POINT is not None else ""
AUDIT = f"{ROOT}results/audit.txt"
_stale = stale_report(AUDIT)
if _stale:
    try:
        os.remove(AUDIT)
    except OSError as exc:
        raise WorkflowError(
            f"{AUDIT}: {_stale}, and it cannot be removed ({exc.strerror})"
        )
    print(f"{AUDIT}: {_stale}; removed, the audit runs again", file=sys.stderr)
