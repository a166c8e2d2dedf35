"""The paper's claims C1-C5, each in one module that owns its paper value, its
computation, its verdict rule (fixed before any result was seen; documented in
docs/model.md, "Claims and how each verdict is decided") and its rows:

    c1      C1 evolution speed
    c2      C2 adult learning speed
    c3_c4   C3 one expert per colour, C4 structured exploration (one computation)
    c5      C5 sub-tasks solved at junctions

Each module exposes the same small interface:
    NEEDS                   the tables it reads (names as `tdcbim summarize` takes them)
    PAPER, paper_text()     the paper's value as data, and the paper column formatted from it
    compute(tables, seed)   every number of the claim (a dict), bootstraps seeded by `seed`
    verdict(result)         yes / partly / no (c3_c4: verdict_c3, verdict_c4)
    rows(result)            its rows of the claims table (a list of dicts, COLUMNS as keys)
    details(result)         its section under "## Details" of summary.md
    metrics(result)         its headline numbers as data (a list of dicts, METRIC_COLUMNS as
                            keys: claim, the row's id; metric; value, lo, hi, the 95% CI or
                            NaN; n; verdict, the row's; bound, ">=" for a lower bound), read
                            from the same result as its rows

`table` holds the registry (CLAIMS), the columns, the Markdown and CSV writers (markdown,
numbers) and
`write`, which `tdcbim summarize` calls.
"""

from tdcbim.analysis.claims.common import METRIC_COLUMNS
from tdcbim.analysis.claims.table import CLAIMS, COLUMNS, SUMMARY_COLUMNS, markdown, numbers, scale_text, write

__all__ = ["CLAIMS", "COLUMNS", "METRIC_COLUMNS", "SUMMARY_COLUMNS", "markdown", "numbers", "scale_text", "write"]
