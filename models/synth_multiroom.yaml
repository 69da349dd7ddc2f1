datasets:
  - corpus: runs/corpus
    overlap:
      method: frustum
      near: 0.10000000000000001
      far: 3
      grid_u: 16
      grid_v: 12
      grid_depth: 16
      max_rotation_deg: 60
      symmetric: none
  - corpus: runs/corpus2
    overlap:
      method: frustum
      near: 0.10000000000000001
      far: 3
      grid_u: 16
      grid_v: 12
      grid_depth: 16
      max_rotation_deg: 60
      symmetric: none
  - corpus: runs/corpus3
    overlap:
      method: frustum
      near: 0.10000000000000001
      far: 3
      grid_u: 16
      grid_v: 12
      grid_depth: 16
      max_rotation_deg: 60
      symmetric: none
overlap:
  method: frustum
  near: 0.10000000000000001
  far: 3
  grid_u: 16
  grid_v: 12
  grid_depth: 16
  max_rotation_deg: 60
  symmetric: none
pairs:
  min_score: 0
  max_score: 1
threads: 1
train:
  pairs: ""
  min_overlap: 0.20000000000000001
  max_overlap: 1
  max_pairs: 0
  scene_weighting: balanced
  blas_threads: 1
  epochs: 13
  steps_per_epoch: 1100
  lr: 0.001
  weight_decay: 0.0001
  adam_beta1: 0.90000000000000002
  adam_beta2: 0.999
  schedule: cosine
  warmup_steps: 200
  step_epochs: 10
  step_gamma: 0.10000000000000001
  min_lr_factor: 0.050000000000000003
  deterministic: false
  freeze_batchnorm: false
  channels_last: true
  init_from_naive: true
  checkpoint_every_steps: 0
  checkpoint_every_epochs: 1
  keep_epoch_checkpoints: false
  log_every: 100
validation:
  mode: sequences
  sequences:
    []
  holdout: 1
  fraction: 0.10000000000000001
  max_pairs: 150
  every_epochs: 2
images:
  train:
    width: 96
    height: 72
    resize_mode: shorter_side
    resize: 72
    resize_width: 0
    resize_height: 0
    crop: center
    scale_min: 0.90000000000000002
    scale_max: 1
    brightness: 0.20000000000000001
    contrast: 0.20000000000000001
    saturation: 0.20000000000000001
    hue: 0.02
    grayscale: 0
    normalize: true
    mean:
      - 0.48500001430511475
      - 0.45600000023841858
      - 0.40599998831748962
    std:
      - 0.22900000214576721
      - 0.22400000691413879
      - 0.22499999403953552
  eval:
    width: 96
    height: 72
    resize_mode: shorter_side
    resize: 72
    resize_width: 0
    resize_height: 0
    crop: center
    scale_min: 1
    scale_max: 1
    brightness: 0
    contrast: 0
    saturation: 0
    hue: 0
    grayscale: 0
    normalize: true
    mean:
      - 0.48500001430511475
      - 0.45600000023841858
      - 0.40599998831748962
    std:
      - 0.22900000214576721
      - 0.22400000691413879
      - 0.22499999403953552
seed: 1
loader:
  batch_size: 32
  shuffle: true
  drop_last: false
  workers: 1
  prefetch: 4
  even_shards: true
  swap_probability: 0
  rotate_deg: 20
  shared_window: false
  cache: true
  cache_max_mb: 4096
model:
  type: siamese
  backbone:
    depth: 18
    width: 16
    stem: light
  descriptor_dim: 256
  decoder_hidden:
    - 256
    - 256
  pool_grid:
    - 3
    - 4
  decoder_input: correlation
  correlation_dim: 64
  correlation_stage: 3
  correlation_context: 16
  correlation_grid:
    - 9
    - 12
  pretrained: ""
loss:
  form: squared
  init_alpha: 1
  init_beta: 1
distributed:
  timeout_s: 300
