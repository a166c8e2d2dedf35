# The RECON sweep: `snakemake --cores 2 sweep`. Each point is `base` with the point's keys
# changed, and runs as a whole workflow of its own under results/sweep/<point>/ (its logs,
# tables, figures and claims table); results/sweep/claims.csv and claims.png gather every
# point's claims as numbers. A point that is already complete is not run again, and the
# default run under results/ is never touched. Edit the points (or add your own); names
# are folder names (letters, digits, _ . -).
#
# Scale (RECON, chosen to fit about 30 minutes on 2 cores for the first 13 points; the 8
# of issue 20 add about 45): 3 runs x 20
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
    # the protocol issue 20 settled on (config/config.yaml's): each expert's childhood
    # reward is credited per distance; point adult_20k_credit_view puts the view back
    reinforcer_credit: distance
  # the model of the runs published before 2026-12-25 (config/levers/picked.yaml and
  # rings.yaml): the sweep, published then, explores the RECON values around it
  learning:
    selector_rule: picked
  arena:
    layout: rings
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
  # on top of the 20k-step adult phase (the one lever above), what else might let evolved
  # reinforcers outdo evolved experts:
  # fitness noise: two childhoods per reinforcers individual (as paper.yaml has)
  adult_20k_seeds_2:
    life: {adult_steps: 20000}
    evolution: {childhood_seeds: 2}
  # less room for experts that reach targets by chance: trials cut after 250 steps
  adult_20k_timeout_250:
    life: {adult_steps: 20000, trial_timeout: 250}
  # a smaller target disk (0.04 -> 0.03 m)
  adult_20k_radius_0.03:
    life: {adult_steps: 20000}
    arena: {target_radius: 0.03}
  # smaller mutations (sd 1.0 -> 0.3)
  adult_20k_mutation_0.3:
    life: {adult_steps: 20000}
    evolution: {mutation_sd: 0.3}
  # experts that learn their skills faster in childhood (actor and critic 0.02 -> 0.05)
  adult_20k_expert_lr_0.05:
    life: {adult_steps: 20000}
    learning: {expert_actor_lr: 0.05, expert_critic_lr: 0.05}
  # a wider gene range (U[-1, 1] -> U[-2, 2]): reinforcer outputs nearer +-1 from the start
  adult_20k_genes_2:
    life: {adult_steps: 20000}
    evolution: {gene_range: 2.0}
  # issue 20, the task and the skills, each on top of the 20k-step adult phase:
  # the sub-task layout that needs composing skills (each sub-task a switch at a junction)
  adult_20k_junctions:
    life: {adult_steps: 20000}
    arena: {layout: junctions}
  # learned skills as fast as the robot: a translation floor of 0.8 or 1.0 (0.5 today)
  adult_20k_speed_0.8:
    life: {adult_steps: 20000}
    robot: {speed_floor: 0.8}
  adult_20k_speed_1.0:
    life: {adult_steps: 20000}
    robot: {speed_floor: 1.0}
  # mutation per genome: 11 mutated genes per offspring whatever the genome (the
  # reinforcers' load at rate 0.1), so C1 compares search, not mutation load
  adult_20k_mutated_11:
    life: {adult_steps: 20000}
    evolution: {mutated_genes: 11}
  # the adult selector's rates: an actor rate of 0.3 (1.0 today), a critic rate of 0.1
  adult_20k_selector_0.3_0.1:
    life: {adult_steps: 20000}
    learning: {selector_actor_lr_adult: 0.3, selector_critic_lr_adult: 0.1}
  # the reward per view, the protocol before issue 20 settled (each expert's childhood
  # reward is its reinforcer's output for the view, whatever the step's speed)
  adult_20k_credit_view:
    life: {adult_steps: 20000, reinforcer_credit: view}
  # the adult selector's levers (they lifted the gains of fixed elites,
  # tools/adult_selector.py): an actor rate of 3 with the critic rate 0.1
  adult_20k_selector_3_0.1:
    life: {adult_steps: 20000}
    learning: {selector_actor_lr_adult: 3.0, selector_critic_lr_adult: 0.1}
  # the levers together: the layout that needs composing, the speed floor 0.8, and
  # mutation per genome
  adult_20k_junctions_speed_0.8:
    life: {adult_steps: 20000}
    arena: {layout: junctions}
    robot: {speed_floor: 0.8}
  adult_20k_junctions_speed_0.8_mutated_11:
    life: {adult_steps: 20000}
    arena: {layout: junctions}
    robot: {speed_floor: 0.8}
    evolution: {mutated_genes: 11}
