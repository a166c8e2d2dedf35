camera:
  samples: 2
evolution:
  childhood_seeds: 1
  generations: 20
  population: 20
  reevaluations: 3
experiment:
  runs: 3
  seed: 2007
learning_test:
  repeats: 3
  steps: 100000
  window: 5000
life:
  adult_steps: 5000
  childhood_steps: 100000
  reinforcer_credit: view  # made before config/config.yaml credited the reward per distance
