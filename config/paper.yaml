# Paper scale: the full protocol (10 runs x 100 generations, population 20, 200k-step
# childhood, 6 x 20k adult steps, fitness of reinforcers averaged over 2 childhoods).
# Use it on top of the default:   snakemake --cores 2 --configfile config/paper.yaml
# Every value the default config reduces is set back here (a test checks this).
experiment:
  runs: 10
evolution:
  generations: 100
  population: 20
  childhood_seeds: 2
  reevaluations: 10
life:
  childhood_steps: 200000
  adult_steps: 20000
  # the model (reward per view, one-hot rule, junctions) is config/config.yaml's; the
  # paper-scale runs published under other levers name them (docs/results-paper.md)
learning_test:
  repeats: 10
  steps: 1000000
  window: 10000
