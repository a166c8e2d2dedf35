# How the Snakemake workflow catalog shows this workflow's usage
# (https://snakemake.github.io/snakemake-workflow-catalog, "Adding workflows" lists the keys).
# The catalog also runs `snakemake --lint` from the root and `snakefmt --check` on
# workflow/Snakefile and workflow/rules/*.smk; the test suite runs both, and on the
# Snakefile at the root (which workflow/Snakefile includes whole).
usage:
  mandatory-flags:
    desc: >-
      Run Snakemake from the project's environment: `make setup` makes `.venv` from
      environment.lock (exact, hashed pins), then `.venv/bin/snakemake --cores 2`; the
      Snakefile imports the tdcbim package to check the config. The default config is a
      reduced scale (about 3 minutes on 2 cores); add `--configfile config/paper.yaml` for
      the paper's full protocol or `--configfile config/tiny.yaml` for a one-minute check.
      Every key is described in config/README.md.
    flags: --cores 2
  software-stack-deployment:
    # workflow/envs/tdcbim.yaml pins every package of environment.lock (a test checks it);
    # not tried here: our machines have no conda
    conda: true # --sdm conda
    apptainer: false # --sdm apptainer
    apptainer+conda: false # --sdm conda apptainer
  # `snakemake --report report.html` bundles the figures and the claims table (tested)
  report: true
