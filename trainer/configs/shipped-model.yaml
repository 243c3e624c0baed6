# The configuration models/agv_actor.onnx was trained with (models/agv_actor.md):
#   build/bin/agv train --config trainer/configs/shipped-model.yaml --seed 1 --out RUN --steps 300000 --threads 1
# Every key it leaves out has the value default.yaml documents (a test holds default.yaml to
# the built-in defaults). What differs: training through the vehicle's safety shield, a cost
# for each step the shield changed the action, and a mixture of scenes.
seed: 1

env:
  shield: true           # the ego's action passes the shield before the simulator; validation drives as drl+shield
  mixture:
    - {weight: 3}        # static Table-2 aisles, as default.yaml's env draws them
    - {weight: 1, obstacles_min: 1, other_agvs: 2, other_agv_planners: [self], same_way_probability: 0.5}  # self-play
    - {weight: 1, min_gap: 0.5}  # static aisles whose obstacles may leave gaps down to 0.5 m

reward:
  shield_cost: 0.5       # r^s per step the shield changed the action
