# Lever: each expert's childhood reward credited per distance (RECON, a change of the
# model). The reinforcer's output is multiplied by the executed translation command as a
# share of top speed, an innate reward for speed that a camera-only reinforcer cannot
# compute. Issue 20 took it as the protocol; issue 34 made it a lever beside the paper's
# reading. On top of any config:
#   snakemake --cores 2 --configfile config/paper.yaml config/levers/distance.yaml
life:
  reinforcer_credit: distance
