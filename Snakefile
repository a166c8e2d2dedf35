# tdcbim: evolution, tables, figures and the claims table of the TD-CB-IM reproduction.
#
#   snakemake --cores 2                                  default scale (README: about 3 min)
#   snakemake --cores 2 --configfile config/paper.yaml   the paper's full protocol
#   snakemake --cores 2 --configfile config/tiny.yaml    a one-minute end-to-end check
#   snakemake --cores 2 sweep                            the RECON sweep (config/sweep.yaml)
#   snakemake --cores 2 baselines                        PPO (stable-baselines3) beside the default target
#   snakemake --cores 2 studies                          beyond the paper: ablation, unlearnable, experts
#   snakemake --cores 2 adult_sweep                      beyond the paper: the adult selector's rates and mode
#
# Run from the repository root, Snakemake finds this file by itself (and workflow/Snakefile,
# Snakemake's standard layout, is this file for the workflow catalog and `module` usage).
# The default config is config/config.yaml beside this file, wherever Snakemake runs; the
# outputs go to the working directory (or --directory). The rules, the config's schema and
# the conda environment are in workflow/; every rule calls the `tdcbim` command.

import os

from snakemake.utils import min_version

min_version("9.17")  # 9.17: a priority may be a function (workflow/rules/resources.smk)

# this folder, whichever Snakefile Snakemake was given (workflow.basedir is that one's)
PROJECT = workflow.current_basedir.get_path_or_uri(secret_free=True)


configfile: os.path.join(PROJECT, "config/config.yaml")


include: "workflow/rules/config.smk"
include: "workflow/rules/environment.smk"
include: "workflow/rules/wildcards.smk"
include: "workflow/rules/local.smk"
include: "workflow/rules/resources.smk"
include: "workflow/rules/inputs.smk"
include: "workflow/rules/freshness.smk"
include: "workflow/rules/restored.smk"
include: "workflow/rules/settings.smk"
include: "workflow/rules/evolution.smk"
include: "workflow/rules/learning.smk"
include: "workflow/rules/composition.smk"
include: "workflow/rules/best_curve.smk"
include: "workflow/rules/tables.smk"
include: "workflow/rules/figures.smk"
include: "workflow/rules/baselines.smk"
include: "workflow/rules/sweep.smk"
include: "workflow/rules/studies.smk"
include: "workflow/rules/adult_sweep.smk"


report: "workflow/report/workflow.rst"


# ---- the default target: the figures, the claims table and the audit, and every file
#      the audit reads (so that one gone since is made again: workflow/rules/freshness.smk)
rule all:
    default_target: True
    input:
        rules.fig3a.output,
        rules.fig3b.output,
        rules.fig3b_tasks.output,
        rules.specialisation.output,
        rules.claims_figure.output,
        expand(rules.fig4.output.png, fig4=FIG4),
        expand(rules.fig4.output.pdf, fig4=FIG4),
        rules.composition_figure.output,
        rules.summary.output,
        rules.audit.output,
        rules.audit.input,


# the targets made of this one (`baselines`), what a run says at its end, the local rules
include: "workflow/rules/targets.smk"
