# tdcbim: evolution, tables, figures and the claims table of the TD-CB-IM reproduction.
#
#   snakemake --cores 2                                  default scale (README: about 3 min)
#   snakemake --cores 2 --configfile config/paper.yaml   the paper's full protocol
#   snakemake --cores 2 --configfile config/tiny.yaml    a one-minute end-to-end check
#   snakemake --cores 2 sweep                            the RECON sweep (config/sweep.yaml)
#   snakemake --cores 2 beyond                           beyond the paper: ablation, unlearnable, experts
#
# The config is validated as loaded against workflow/schemas/config.schema.yaml, and
# then by tdcbim itself (cross-key checks), before any job starts. Every rule calls the
# `tdcbim` command, so every job also runs by hand.
#
# The default config is found beside this Snakefile (workflow.basedir), wherever it is
# run from; the outputs go to the working directory (or --directory).

import os

from snakemake.utils import min_version

min_version("9.0")


configfile: os.path.join(workflow.basedir, "config/config.yaml")


# the user's config against the schema, then tdcbim's typed config (one line naming the
# key and the allowed values); from there on `config` is the typed, complete one
include: "workflow/rules/common.smk"
include: "workflow/rules/settings.smk"
include: "workflow/rules/evolution.smk"
include: "workflow/rules/learning.smk"
include: "workflow/rules/tables.smk"
include: "workflow/rules/figures.smk"
include: "workflow/rules/sweep.smk"
include: "workflow/rules/beyond.smk"


report: "workflow/report/workflow.rst"


# ---- the default target: the figures, the claims table and the audit
rule all:
    default_target: True
    input:
        rules.fig3a.output,
        rules.fig3b.output,
        expand(rules.fig4.output.png, fig4=FIG4),
        expand(rules.fig4.output.pdf, fig4=FIG4),
        rules.summary.output,
        rules.audit.output,
