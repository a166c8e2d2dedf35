# Lever: the selector's actor moves the picked unit only (RECON, a change of the model).
# The paper trains the selector "with a delta rule" towards the executed choice, which is
# the one-hot rule (every unit towards one-hot(pick)); `picked` splits the colours better
# with hand-made reinforcers but loses TD-CB-IM's preference for the expert that is
# learning (tests/test_learning.py). On top of any config:
#   snakemake --cores 2 --configfile config/paper.yaml config/levers/picked.yaml
learning:
  selector_rule: picked
