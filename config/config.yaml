# Default scale: every figure at a reduced but meaningful scale, in about 3 minutes on
# 2 cores (measured times in the README). Keys not given take their paper-scale
# defaults (see `tdcbim schema` or docs/model.md). For the full protocol add
#   --configfile config/paper.yaml
# and for the quick end-to-end check (what the tests run)
#   --configfile config/tiny.yaml
experiment:
  seed: 2007
  runs: 5
evolution:
  generations: 30
  population: 20
  childhood_seeds: 1
  reevaluations: 5
life:
  childhood_steps: 100000
  adult_steps: 5000
  # the protocol settled by issue 20 (RECON, docs/model.md): each expert's childhood reward
  # is credited per distance, so a skill pays for moving at the robot's speed
  reinforcer_credit: distance
learning_test:
  repeats: 4
  steps: 200000
  window: 5000
