# agv train: the default configuration. Every value is documented; the paper's
# Table 1 (its hyper-parameters) is missing, so these are the well-known
# DDPG/TD3 defaults (Lillicrap et al. 2016, Fujimoto et al. 2018, CleanRL),
# changed only where noted.
seed: 1                  # every random draw of the run derives from it
algo: td3                # ddpg (the paper's eqs. 5-7) | td3 (twin critics, delayed actor, target smoothing)

env:
  envs_per_worker: 8     # environments each worker thread steps in lockstep
  shield: false          # train through the vehicle's safety shield: the ego's action passes it before the simulator
                         # (the replay keeps the policy's own action), and validation drives as drl+shield
  shield_share: 1.0      # with shield: the share of episodes driven through it; the rest drive without it, where a
                         # contact ends the episode, so that the policy also learns to keep clear by itself
  # Random training scenarios (Table 2: 10 m x 2 m aisle, 0.5 m obstacles, 5 m local target)
  obstacles_min: 1
  obstacles_max: 3
  curve_probability: 0.5 # half the aisles have an arc, so the policy also learns to turn
  moving_probability: 0.0  # chance that each obstacle moves (constant velocity along the aisle, <= 0.2 m/s)
  other_agvs: 0            # other AGVs in each scene, oncoming (or ahead, same_way_probability)
  other_agv_planners: [blind]  # each one's planner, drawn from these: blind (a path follower) | tentacle-rule | self
                           # (self-play: it drives with the actor being trained, as the paper trains)
  same_way_probability: 0.0  # chance that an other AGV drives ahead the same way instead of oncoming
  crossing_probability: 0.0  # chance of a person crossing the aisle ahead (0.8-1.3 m/s)
  cart_probability: 0.0      # chance of a slow cart ahead, along the aisle
  min_gap: 0.65              # free width [m] each obstacle leaves beside it, on one side at least (the AGV is 0.4 m
                             # wide; narrow-passage's gaps are 0.50-0.60 m, narrower than any scene trained on at 0.65)
  # maps: [warehouse.yaml]   # optional: Nav2 map_server files (relative to this file): scenes are random routes on
                             # them (A*, 8-25 m, obstacles_min..max obstacles, crossing_probability people) instead
                             # of aisles; in a mixture entry, `maps: []` turns them off for that kind
  # mixture:                 # optional: kinds of scenes, each episode drawing one by weight; an entry sets
  #   - {weight: 2}          # only the scene keys above that differ from these (at most 16 kinds)
  #   - {weight: 1, moving_probability: 0.5, crossing_probability: 0.5}
  #   - {weight: 1, obstacles_min: 0, other_agvs: 2, other_agv_planners: [self], same_way_probability: 0.5}

reward:                  # eq. (3) R = r^q + r^n + r^c + r^D, plus costs for waiting r^w, the shield r^s, the lateral offset r^l (sim/reward.hpp)
  tangent: 1.0           # w of r^q, progress along the path
  normal: 1.0            # w of r^n, change of the distance to the path
  collision: -100.0      # r^c
  zone: 1.0              # w of r^D, eq. (4)
  stop_cost: 0.5         # r^w per stopped step; 0 = eq. (3) as printed, which trains a policy to stand in front of obstacles
  shield_cost: 0.0       # r^s per step the shield changed the action (needs env.shield: true)
  lateral_cost: 0.0      # r^l per step at the aisle's edge, linear in the distance from the path (0 on it)

learner:
  actor_hidden: [128, 128]
  critic_hidden: [128, 128]
  gamma: 0.99            # reward discount
  tau: 0.005             # Polyak factor of the target networks
  actor_lr: 0.0003       # Adam (the TD3 paper's 3e-4; 1e-3 drifted into a dawdling policy here)
  critic_lr: 0.0003      # Adam
  batch_size: 256
  buffer_size: 1000000   # transitions (440 B each)
  warmup_steps: 5000     # uniform random actions before learning starts
  inserts_per_update: 2  # rate limiter: environment steps per learner update (samples per insert = 256 / 2)
  policy_delay: 2        # TD3: critic updates per actor update
  target_noise: 0.2      # TD3: target policy smoothing sigma
  target_noise_clip: 0.5 # TD3
  products: fp32         # the batched products: fp32 | bf16 (operands rounded to bfloat16, sums and weights fp32;
                         # where the CPU has AVX512_BF16, fp32 elsewhere) | bf16-backward (only backward's: the
                         # outputs, so Q values and targets, stay fp32). README, "Training"

noise:                   # exploration N of eq. (5): zero-mean Gaussian, removed at evaluation
  sigma_start: 0.4
  sigma_end: 0.1
  decay_steps: 150000    # linear decay over this many environment steps

run:
  export_every: 5000     # updates between ONNX exports (each also evaluated)
  checkpoint_every: 10000
  checkpoint_replay: false  # also store the replay buffer (440 MB at capacity)
  eval_episodes: 80      # validation episodes per export: seed set 0 of `agv eval` (never trained on), split evenly
                         # over random-static, random-dynamic, multi-agv, crossing and narrow-passage; every timeout is a failure.
                         # The best one is kept as OUT/best.onnx. Report on another set (agv eval --seed 1).
  # validation_suites: [random-static]  # optional: split validation over some of those five only (all five when absent)
  sync_every: 500        # updates between actor snapshots for the workers
