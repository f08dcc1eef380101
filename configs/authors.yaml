# The decoder size of the authors' released code (reference implementation, Sec. 3.1 and 7), on
# WOMD: d_model 512 (= 2 x 256 lane features), one decoder layer, FFN 2048. Their optimiser
# differs from the paper's too (weight decay 4e-4, eps 1e-9). Keys not given here have their
# defaults (docs/config.md). Named on the command line as `authors`.

data:
  train: data/womd/train        # shards written by `preprocess --source womd`
  val: data/womd/val            # validation shards
  test: data/womd/test          # held-out shards

model:
  d_model: 512                  # code: d_model = 2 x hidden_dim = 512 (paper: 256)
  map_dim: 256                  # code: hidden_dim 256 lane features
  mcg_layers: 5                 # code and paper: 5 MCG layers
  num_layers: 1                 # code: DECODER.NLAYER 1 (paper: 2)
  num_heads: 4                  # code: DECODER.NHEAD 4
  fusion_heads: 8               # code: self.head = 8
  ffn_dim: 2048                 # code: DECODER FFN 2048
  dropout: 0.1                  # code: 0.1
  pe_dim: 28                    # code: 252 = 9 x 28 features for the 9 code fields
  head_hidden: 512              # code: MLP_DIM 512
  gmm_components: 5             # code: ATTR_GMM_K 5

train:
  batch_size: 16                # code's train.yaml: 16 in total (inference.yaml: 64)
  lr: 3.0e-4                    # paper and inference.yaml (train.yaml: 3e-5)
  weight_decay: 4.0e-4          # code: AdamW weight decay 4e-4
  eps: 1.0e-9                   # code: AdamW eps 1e-9 (amsgrad, which this trainer lacks)
  grad_clip: 0.0                # code: no gradient clipping
  seed: 0                       # code's train.yaml seed
