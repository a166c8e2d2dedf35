arena:
  side: 1.0
  wall_margin: 0.02
  hex_side: 0.14
  line_width: 0.035
  raster: 1024
  target_radius: 0.04
  layout: junctions
robot:
  max_translation: 0.01
  speed_floor: 0.5
  max_rotation_deg: 30.0
camera:
  cell: 0.02
  offset: 0.02
  samples: 3
learning:
  gamma: 0.95
  expert_critic_lr: 0.02
  expert_actor_lr: 0.02
  expert_noise_child: 0.2
  expert_noise_adult: 0.0
  selector_critic_lr: 0.02
  selector_actor_lr_child: 0.1
  selector_actor_lr_adult: 1.0
  selector_critic_lr_adult: 0.02
  uniform_mix: 0.1
  selector_rule: onehot
  init_weight: 0.1
  flat_actor_lr: 0.02
  flat_critic_lr: 0.02
  flat_noise: 0.2
life:
  n_experts: 3
  childhood_steps: 200000
  adult_steps: 20000
  trial_timeout: 500
  window: 1000
  childhood_signal: td
  reinforcer_credit: distance
evolution:
  generations: 100
  population: 20
  parents: 5
  elites: 1
  mutation_rate: 0.1
  mutation_sd: 1.0
  gene_range: 1.0
  childhood_seeds: 2
  reevaluations: 10
experiment:
  seed: 2007
  runs: 10
