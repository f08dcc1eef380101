# The paper's decoder on the Waymo Open Motion Dataset (InteractTraj, Sec. 5 "Experimental setup"
# and the appendix). Every key not given here has its default (docs/config.md lists them all);
# the trainer writes the resolved config, every key, into each run directory.
# Named on the command line as `womd` (a bare name is looked up in configs/) or by its path.

data:
  train: data/womd/train        # shards written by `preprocess --source womd` (directory of *.h5)
  val: data/womd/val            # validation shards (mADE/mFDE and the validation loss)
  test: data/womd/test          # held-out shards for `evaluate`
  max_segments: 384             # lane segments per window, nearest first
  segment_length_m: 5.0         # centrelines cut into 5 m pieces
  range_m: 50.0                 # the 50 m box of a window (preprocess --range-m)
  workers: 2                    # loader threads building samples
  prefetch_batches: 4           # batches built ahead of the optimiser
  val_windows: 256              # fixed validation windows for mADE/mFDE

# The code book: the paper's (15 m distance bins, 6 regions, 2.5 m/s speed bins, 1 s samples).
# Every CodeOptions field may be set here by name (docs/codes.md); these are the defaults.
codes:
  vehicle_distance_gap_m: 15.0      # vehicle code dim 1 bin width
  interaction_distance_gap_m: 15.0  # interaction distance bins
  speed_gap_mps: 2.5                # speed bin width
  num_regions: 6                    # equal 60-degree sectors around the ego
  sample_interval_s: 1.0            # samples at 0, 1, 2, 3, 4 s

model:
  variant: full                 # vehicle + interaction branches with the fusion step
  d_model: 256                  # paper: D_V = D_I = 256 (the authors' code uses 512)
  map_dim: 128                  # MCG lane features; 2 * map_dim = d_model
  mcg_layers: 5                 # paper: MCG blocks with 5 layers
  num_layers: 2                 # paper: a 2-layer transformer (the authors' code uses 1)
  num_heads: 4                  # paper: 4 heads
  fusion_heads: 8               # paper: 8-head cross-attention fusing interaction into vehicle features
  ffn_dim: 1024                 # transformer feed-forward width (the paper gives none; code: 2048)
  dropout: 0.1                  # as the authors' code
  pe_dim: 32                    # sinusoidal features per code field (code: 28 per field)
  head_hidden: 512              # paper: output MLP with a latent dimension of 512
  gmm_components: 5             # authors' code: 5 mixture components per attribute
  lctgen_modes: 6               # only for variant lctgen_like (the authors' K = 6)
  slot_query: true              # a learned embedding per code row added to its query

loss:
  start_segment: 1.0            # CE of the start segment
  position: 1.0                 # NLL of the position in the segment
  heading: 1.0                  # NLL of the heading
  box: 1.0                      # NLL of (length, width)
  speed: 1.0                    # MSE of the speed
  velocity_heading: 1.0         # L1 of the velocity direction
  trajectory: 1.0               # MSE of the positions
  trajectory_heading: 1.0       # L1 of the headings
  trajectory_velocity: 0.1      # MSE of the velocities
  relative_distance: 1.0        # paper Eq. 9 (inert in the authors' code)
  mode_classification: 0.1      # lctgen_like only

train:
  batch_size: 16                # authors' train.yaml: 16 in total; their inference.yaml says 64
  batch_size_is: per_rank       # with several ranks each takes 16 windows a step
  lr: 3.0e-4                    # paper: AdamW with an initial learning rate of 3e-4
  weight_decay: 1.0e-4          # the paper gives none (authors' code: 4e-4)
  beta1: 0.9                    # AdamW betas as the authors'
  beta2: 0.999                 # second-moment decay
  eps: 1.0e-8                   # (authors' code: 1e-9)
  warmup_steps: 500             # linear warm-up from 0
  max_steps: 20000              # cosine decay to min_lr_ratio * lr at this step
  min_lr_ratio: 0.01            # final learning rate = 1% of lr
  grad_clip: 1.0                # max global gradient norm (the authors clip none)
  seed: 0                       # as the authors' train.yaml
  threads: 2                    # intra-op threads
  log_every: 10                 # a CSV row every 10 steps
  val_every: 1000               # validation every 1000 steps
  checkpoint_every: 1000        # a checkpoint every 1000 steps
  keep_checkpoints: 3           # the last 3 are kept, and the best besides
  device: cpu                   # cpu | cuda
  on_bad_shard: error           # error | skip
  dist_timeout_s: 60.0          # distributed: give up on a missing rank after 60 s
