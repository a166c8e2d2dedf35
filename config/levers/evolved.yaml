# Lever: the credit for speed evolved (RECON, a change of the model between the reward per
# view and per distance). Each reinforcer gets one more gene g, its speed factor
# f = clip(0.5 + 0.5 g, 0, 1), and its reward is multiplied by 1 - f + f x the executed
# translation command's share of top speed: f = 0 is the reward per view, f = 1 per
# distance, and evolution decides whether paying for speed pays. On top of any config:
#   snakemake --cores 2 --configfile config/paper.yaml config/levers/evolved.yaml
life:
  reinforcer_credit: evolved
