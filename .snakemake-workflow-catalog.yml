# How the Snakemake workflow catalog shows this workflow's usage
# (https://snakemake.github.io/snakemake-workflow-catalog; its README lists the keys).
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
    conda: true
    singularity: false
    singularity+conda: false
  # `snakemake --report report.html` bundles the figures and the claims table (tested)
  report: true
