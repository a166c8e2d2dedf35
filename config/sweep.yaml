# The RECON sweep: `snakemake --cores 2 sweep`. Each point is `base` with the point's keys
# changed, and runs as a whole workflow of its own under results/sweep/<point>/ (its logs,
# tables, figures and claims table); results/sweep/claims.csv and claims.png gather every
# point's claims as numbers. A point that is already complete is not run again, and the
# default run under results/ is never touched. Edit the points (or add your own); names
# are folder names (letters, digits, _ . -).
#
# Scale (RECON, chosen to fit about 15 minutes on 2 cores for these points): 3 runs x 20
# generations, population 20, 100k-step childhoods, 3 learning tests per run of 6 x 100k
# steps. The numbers are noisier than the default run's; the sweep is for finding which
# settings move which claim, and by how much.
base:
  experiment:
    seed: 2007
    runs: 3
  evolution:
    generations: 20
    population: 20
    childhood_seeds: 1
    reevaluations: 3
  life:
    childhood_steps: 100000
    adult_steps: 5000
  learning_test:
    repeats: 3
    steps: 100000
    window: 5000
points:
  baseline: {}
  # the selector's actor rule (docs/model.md): the former one-hot delta rule
  onehot:
    learning: {selector_rule: onehot}
  # the adult selector's critic rate, 0.02 -> 0.1 (it composes skills faster)
  adult_critic_0.1:
    learning: {selector_critic_lr_adult: 0.1}
  # a longer adult phase inside the GA, 5k -> 20k steps per sub-task (the paper scale's)
  adult_20k:
    life: {adult_steps: 20000}
  # both: a fitness that rewards composing skills
  adult_20k_critic_0.1:
    life: {adult_steps: 20000}
    learning: {selector_critic_lr_adult: 0.1}
  # a longer childhood, 100k -> 200k steps (the paper scale's)
  childhood_200k:
    life: {childhood_steps: 200000}
  # no intrinsic motivation: a random childhood selector (the control of TD-CB-IM)
  random_selector:
    life: {childhood_signal: random}
