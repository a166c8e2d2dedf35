# Default scale: every figure at a reduced but meaningful scale, in about 6-9 minutes on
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
# The model itself is the paper's closest reading (issue 34; docs/model.md): each expert's
# childhood reward is its reinforcer's output for the view (life.reinforcer_credit: view)
# and the selector learns by the one-hot delta rule (learning.selector_rule: onehot), both
# built-in defaults, on the layout whose sub-tasks each need a switch of expert, set here
# (the built-in arena.layout stays rings, which the logs made before it existed leave
# out). Each lever that moves away from this model is a file of config/levers/.
arena:
  layout: junctions
learning_test:
  repeats: 4
  steps: 200000
  window: 5000
