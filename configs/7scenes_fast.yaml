# A starting config for a real 7-Scenes scene on a CPU: training finishes in about an hour on
# 2 cores (docs/training.md, "Real data on a CPU"), where the paper-faithful
# configs/7scenes_chess.yaml (ResNet-18 of width 64 at 224 x 224, ImageNet weights) needs about
# two days at its ~12 pairs/s. What makes it fast: the quick config's narrow ResNet-18 (width 16,
# light stem) at 96 x 72 from scratch, every frame decoded and resized once into the image cache,
# and bfloat16 convolutions where the CPU has bfloat16 instructions (train.precision: auto).
# 20 epochs x 1600 steps x 32 pairs = 1.02M pairs; the throughput of this config is measured on
# a synthetic scene in docs/benchmarks.md. To cut the time further: fewer train.epochs (the
# cosine schedule stretches over whatever is set), or train.max_pairs to cap the mined pairs.
# Set dataset.root to your copy of the scene (the 7-Scenes layout: seq-XX/frame-*.color.png,
# .pose.txt, TrainSplit.txt, TestSplit.txt); for another scene, change only the root.
#   rpr train --config configs/7scenes_fast.yaml --set dataset.root=/data/7scenes/chess --out runs/chess_fast
#   rpr eval --config configs/7scenes_fast.yaml --set dataset.root=/data/7scenes/chess \
#     --checkpoint runs/chess_fast/checkpoints/best.pt --out runs/chess_fast_eval
seed: 1
threads: 0                  # torch threads (0: all cores)
dataset:
  format: 7scenes
  root: /data/7scenes/chess
train:
  min_overlap: 0.2          # training and validation pairs: frustum overlap >= 0.2
  max_pairs: 0
  epochs: 20
  steps_per_epoch: 1600
  lr: 1.0e-3
  weight_decay: 1.0e-4
  schedule: cosine
  warmup_steps: 200
  min_lr_factor: 0.05
  log_every: 100
  checkpoint_every_steps: 2000
  precision: auto
validation:
  mode: sequences           # queries from the last train sequence, anchors from the others
  holdout: 1
  max_pairs: 1000
  every_epochs: 2
images:
  train: {width: 96, height: 72, resize_mode: shorter_side, resize: 72, crop: center,
          brightness: 0.2, contrast: 0.2, saturation: 0.2, hue: 0.02}
  eval: {width: 96, height: 72, resize_mode: shorter_side, resize: 72, crop: center}
loader:
  batch_size: 32
  workers: 1
  cache: true               # decode and resize each frame once (4000 frames of chess: ~83 MB)
  swap_probability: 0.5
  rotate_deg: 20            # camera turns with their exact labels (docs/keys_audit.md)
model:
  backbone: {depth: 18, width: 16, stem: light}
  descriptor_dim: 256
  decoder_hidden: [512, 256]
loss:
  form: squared
  init_alpha: 1.0
  init_beta: 1.0
