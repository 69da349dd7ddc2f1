# The paper's chess experiment (Shalev et al., ECCV Workshops 2020) on a rendering of the real
# chess camera paths (issue 30 item 5; docs/paper_chess.md): train on pairs with frustum overlap
# >= 0.6, as the paper, then evaluate per overlap range and across thresholds. The scene is
# rendered by scripts/paper_chess.sh with rpr synth --trajectory around the pseudo-ground-truth
# chess poses (every 8th frame: 500 train, 250 test), at the quick configuration's 96x72; the
# model and training settings are configs/quick.yaml's (the ones that work on the synthetic
# default), with far fewer steps (300 of 32 pairs, against quick's 4,200) to fit about 10 minutes
# on the 2 cores it was run on while they were shared with five builds (16 pairs/s on one torch
# thread; two threads were slower there): a short budget, so the model is weak (docs).
#   bash scripts/paper_chess.sh
seed: 1
threads: 1                  # one torch thread: on oversubscribed cores two spin and lose
synth:
  width: 96
  height: 72
dataset:
  format: 7scenes
  root: runs/paper_chess/scene
train:
  min_overlap: 0.6          # the paper's training threshold
  max_pairs: 0
  epochs: 3
  steps_per_epoch: 100
  lr: 1.0e-3
  weight_decay: 1.0e-4
  schedule: cosine
  warmup_steps: 30
  min_lr_factor: 0.05
  log_every: 25
  precision: auto
validation:
  mode: sequences
  holdout: 1
  max_pairs: 500
images:
  train: {width: 96, height: 72, resize_mode: shorter_side, resize: 72, crop: center,
          brightness: 0.2, contrast: 0.2, saturation: 0.2, hue: 0.02}
  eval: {width: 96, height: 72, resize_mode: shorter_side, resize: 72, crop: center}
loader:
  batch_size: 32
  workers: 1
  cache: true
  swap_probability: 0.5
  rotate_deg: 20
model:
  backbone: {depth: 18, width: 16, stem: light}
  descriptor_dim: 256
  decoder_hidden: [512, 256]
loss:
  form: squared
  init_alpha: 1.0
  init_beta: 1.0
eval:
  thresholds: [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9]
