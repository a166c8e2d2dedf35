# The studies beyond the paper as published up to 2026-12-24 (default scale): each
# expert's childhood reward is its reinforcer's output for the view
# (life.reinforcer_credit: view, the schema's default). config/config.yaml now credits
# it per distance; this puts the view back:
#   snakemake --cores 2 studies --configfile docs/results/beyond_view/view.yaml
life:
  reinforcer_credit: view
