# The recipe of the project's shipped model: SUMO traffic (simulated, not recorded) on a 2-core
# CPU in under an hour. A smaller decoder than the paper's (configs/womd.yaml), same architecture.
# Keys not given here have their defaults (docs/config.md); the trainer writes the resolved
# config, every key, into each run directory. Named on the command line as `sumo`.

data:
  train: data/sumo/train        # shards written by `preprocess --source sumo` (directory of *.h5)
  val: data/sumo/val            # validation shards
  test: data/sumo/test          # held-out shards for `evaluate`
  max_segments: 256             # fewer lane segments per window than the default 384 (SUMO nets are small)
  workers: 2                    # loader threads: one per core
  val_windows: 256              # fixed validation windows for mADE/mFDE

# The paper's code book (every field at its default; docs/codes.md).
codes:
  speed_gap_mps: 2.5            # speed bins of 2.5 m/s
  vehicle_distance_gap_m: 15.0  # distance bins of 15 m

model:
  variant: full                 # vehicle + interaction branches with the fusion step
  d_model: 128                  # half the paper's 256, for CPU training
  map_dim: 64                   # 2 * map_dim = d_model
  mcg_layers: 5                 # the paper's 5 MCG layers
  num_layers: 1                 # one decoder layer per branch (as the authors' code)
  num_heads: 4                  # the paper's 4 heads
  fusion_heads: 4               # 4 fusion heads (paper: 8) keep 32 features a head
  ffn_dim: 256                  # feed-forward width 2 * d_model
  head_hidden: 256              # output MLP width (paper: 512)
  pe_dim: 16                    # sinusoidal features per code field
  gmm_components: 5             # mixture components, as the paper's code

train:
  batch_size: 32                # windows a step
  lr: 1.0e-3                    # peak learning rate (a small model takes a larger one)
  warmup_steps: 100             # linear warm-up over the first 100 steps
  max_steps: 1000               # 32,000 windows (0.6 epochs of the full corpus): about 35 min on 2 cores
  val_every: 250                # validation every 250 steps
  checkpoint_every: 250         # a checkpoint every 250 steps
  threads: 2                    # intra-op threads: the 2 cores
  device: cpu                   # CPU training
