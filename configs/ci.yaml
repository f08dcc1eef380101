# A tiny model for the tests and CI: 200 steps on the small SUMO corpus on one core. Not a model
# to use; it checks that training runs end to end. Keys not given here have their defaults
# (docs/config.md). Named on the command line as `ci`.

data:
  train: data/sumo-small/train  # a few SUMO shards (preprocess --source sumo)
  val: data/sumo-small/val      # validation shards
  test: data/sumo-small/test    # held-out shards
  workers: 1                    # one loader thread
  prefetch_batches: 2           # two batches built ahead
  val_windows: 16               # 16 fixed validation windows

model:
  d_model: 32                   # tiny: 2 * map_dim
  map_dim: 16                   # MCG lane feature width
  mcg_layers: 2                 # two MCG layers
  num_layers: 1                 # one decoder layer per branch
  num_heads: 2                  # 16 features a head
  fusion_heads: 2               # 16 features a fusion head
  ffn_dim: 64                   # feed-forward width
  head_hidden: 64               # output MLP width
  pe_dim: 8                     # sinusoidal features per code field
  gmm_components: 2             # two mixture components

train:
  batch_size: 8                 # windows a step
  max_steps: 200                # a short run
  warmup_steps: 20              # linear warm-up over the first 20 steps
  val_every: 100                # validation twice
  checkpoint_every: 100         # two checkpoints
  log_every: 10                 # a CSV row every 10 steps
  threads: 1                    # one intra-op thread
