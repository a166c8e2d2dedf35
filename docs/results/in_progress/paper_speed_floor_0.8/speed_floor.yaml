# Issue 20 item 3: the paper scale with the translation floor at 0.8 (RECON lever)
robot:
  speed_floor: 0.8
# made under the reward per view, before config/paper.yaml credited it per distance
life:
  reinforcer_credit: view
