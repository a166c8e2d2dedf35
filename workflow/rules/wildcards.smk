# The grid of jobs, after config.smk: the evolved conditions, the runs, the traced
# learners' Figure 4s, and each wildcard's one spelling.

import re

from tdcbim.config import STAGES
from tdcbim.constants import BASELINES
from tdcbim.experiments.plan import (  # no model: a Snakemake start imports no numba
    EVOLVED,
    LEARNERS,
    TRACED,
)

CONDITIONS = list(EVOLVED)
RUNS = list(range(CFG.experiment.runs))
# Figure 4 of each traced learner
FIG4 = {"fig4": "reinforcers", "fig4_handmade": "handmade"}


# A run is named one way: 0, 1, ... (not run00.mcap, a second name of run 0; nor a
# digit of another script, which \d takes), as `tdcbim --run` reads it.
wildcard_constraints:
    condition="|".join(CONDITIONS),
    run=r"0|[1-9][0-9]*",
    learner="|".join(LEARNERS),
    baseline="|".join(BASELINES),
    traced="|".join(TRACED),
    point="|".join(map(re.escape, SWEEP)),
    stage="|".join(STAGES),
