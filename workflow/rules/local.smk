# What runs in the Snakemake process itself. On a cluster, the jobs of seconds (settings,
# tables, figures, the claims table, the audit, the sweep's and the studies' summaries),
# not as one cluster job each; the simulations (evolve, learn, trace, compose,
# best_curve, the adult sweep's lives, the baseline, the study arms and bench) go to the cluster. targets.smk declares these
# LOCAL_RULES, once every rule is defined, and sweep.smk each sweep point's namesakes.
# At the end of a run, where its claims table is (print_claims).

import os
import sys

from snakemake.exceptions import WorkflowError


def defined(rule):
    """Whether this workflow has a rule of that name."""
    try:
        getattr(rules, rule)
    except (AttributeError, WorkflowError):
        return False
    return True


LOCAL_RULES = [
    "all",
    "baselines",
    "settings",
    "aggregate_evolution",
    "aggregate_learning",
    "aggregate_traces",
    "aggregate_composition",
    "aggregate_best_curve",
    "audit",
    "summary",
    "fig3a",
    "fig3b",
    "fig3b_tasks",
    "fig4",
    "specialisation",
    "claims_figure",
    "composition_figure",
    "sweep_config",
    "sweep_summary",
    "sweep",
    "study_aggregate",
    "study_audit",
    "study_summary",
    "study_figure",
    "ablation",
    "unlearnable",
    "experts",
    "aggregate_adult_sweep",
    "audit_adult_sweep",
    "adult_sweep_summary",
    "adult_sweep",
    "studies",
    "beyond",
]


def print_claims(summary="results/summary.md", numbers="results/summary.csv"):
    """After a run of the default target (or of `baselines`): where the claims table is,
    and its verdicts."""
    others = set(workflow.dag_settings.targets) - {"all", "baselines"}
    if others or not os.path.isfile(numbers):
        return  # another target (sweep, studies, a file): its own outputs say where
    from tdcbim.analysis.claims.table import verdict_line  # pandas: only when it prints

    print(f"Claims table: {summary} (as numbers: {numbers})", file=sys.stderr)
    print(f"Verdicts: {verdict_line(numbers)}", file=sys.stderr)
