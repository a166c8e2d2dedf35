# The names of the sweep's points as modules (sweep.smk's rules), and whether the command
# line asks for the sweep.

import re
import sys


def point_rules(point):
    """The prefix of the names of a sweep point's rules."""
    name = re.sub(r"\W", "_", point)
    return f"sweep_{name}_"


def point_target(point):
    """What a sweep point makes: its default target's files (its `all` rule's inputs)."""
    return getattr(rules, f"{point_rules(point)}all").input


def sweep_wanted(argv=sys.argv):
    """Whether the command line asks for the sweep: the target `sweep`, one of the
    sweep's rules (sweep_...) or a file under results/sweep/, as a target or in
    --forcerun, --until and the like, or the jobs an executor hands a job's own Snakemake
    (--target-jobs names their rules). Snakemake reads the Snakefile before it sets its own view of
    the targets, so this reads the command line."""
    return any(
        arg == "sweep" or arg.startswith("sweep_") or "results/sweep/" in arg
        for token in argv[1:]
        for arg in token.split("=", 1)[-1].split(",")
    )
