# Paper scale (RynnVLA-002 on LIBERO Object/Goal): Chameleon-7B decoder, vocab 65536, 256 px, M=2, K=5.
# For `rynn model info` (dry run: parameter count, tokens per sample, training memory). Schema: docs/model.md.
name: paper_libero_k5
data:
  image_size: 256
vq:
  grid: 16
  codebook: 8192
  code_dim: 256
  channels: 128
  channel_mult: [1, 1, 2, 2, 4]
  res_blocks: 2
  attention: true
sequence:
  wrist: true
  state: true
  history: 2
  chunk: 5
  row_breaks: true
  action_mask: true
model:
  d_model: 4096
  layers: 32
  heads: 32
  ffn: 11008
  vocab: 65536
  head: continuous
  alpha: 10
  image_weight: 0.04
  z_loss: 1.0e-5
  head_d: 1024
  head_layers: 2
  head_heads: 4
  head_ffn: 4096
  head_dropout: 0.1
  head_queries: per_scalar
  action_dim: 7
  state_dim: 8
train:
  batch: 64
  lr: 5.0e-6
  weight_decay: 0.1
  beta1: 0.9
  beta2: 0.95
  clip: 4.0
