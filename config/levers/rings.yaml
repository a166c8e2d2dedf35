# Lever: the first sub-task layout, `rings`, where one colour follower solves sub-tasks
# 1-4 and only 5 and 6 need a switch of expert (arena.py). Every run published before
# 2026-12-25 lived on it. On top of any config:
#   snakemake --cores 2 --configfile config/paper.yaml config/levers/rings.yaml
arena:
  layout: rings
