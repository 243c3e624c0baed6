# A small, fast configuration for the trainer's tests.
seed: 3
algo: td3
env:
  envs_per_worker: 2
  obstacles_min: 1
  obstacles_max: 2
learner:
  actor_hidden: [16, 16]
  critic_hidden: [16, 16]
  batch_size: 32
  buffer_size: 5000
  warmup_steps: 200
  inserts_per_update: 2
noise:
  sigma_start: 0.3
  sigma_end: 0.1
  decay_steps: 1000
run:
  export_every: 50
  checkpoint_every: 50
  eval_episodes: 3
  sync_every: 10
