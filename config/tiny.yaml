# Tiny scale: the whole default target in about a minute, to check that every job and
# file works (the end-to-end test runs it). Its numbers mean nothing.
#   snakemake --cores 2 --configfile config/tiny.yaml
experiment:
  runs: 2
evolution:
  generations: 4
  population: 6
  parents: 3
  reevaluations: 2
life:
  childhood_steps: 5000
  adult_steps: 1000
learning_test:
  repeats: 1
  steps: 2000
  window: 500
trace:
  childhood_steps: 1000
  adult_steps: 200
