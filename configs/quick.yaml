# Quick CPU training on the default synthetic scene (issue 4): a narrow ResNet-18 (width 16,
# light stem) at 96x72 with the image cache on, Adam 1e-3 with a cosine schedule, 8 epochs of
# 300 steps (77k pairs); about 5 minutes on 2 free cores (~260 pairs/s). Validation: queries
# from the last train sequence (an unseen trajectory), anchors from the others; MASE < 1 means
# better than the naive model. Measured on the default scene (27 training paths, 2 cores, OpenBLAS;
# scripts/main_job.sh, 2026-12-18): 295 s of training, validation MASE t 0.48 / R 0.37 after
# epoch 8; on the test split (rpr eval) MASE t 0.24-0.69 and R 0.43-0.61 at the thresholds
# 0.1 .. 0.9 (the naive model: 1). 12 epochs (7.2 min): test MASE t 0.24-0.66, hardly better.
#   rpr synth --config configs/synth.yaml --out runs/synth
#   rpr train --config configs/quick.yaml --out runs/quick
seed: 1
threads: 0                  # torch threads (0: all cores)
dataset:
  format: 7scenes
  root: runs/synth
train:
  min_overlap: 0.2          # training and validation pairs: frustum overlap >= 0.2 (0.3 gave
                            # validation MASE 0.46 / 0.44 and test MASE R 0.44-0.68 instead)
  max_pairs: 0
  epochs: 8
  steps_per_epoch: 300
  lr: 1.0e-3
  weight_decay: 1.0e-4
  schedule: cosine
  warmup_steps: 100
  min_lr_factor: 0.05
  log_every: 50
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
  workers: 1                # one decoding thread beside torch's two: 89.7 vs 82.4 pairs/s with 2
                            # (2 cores, AMD EPYC); the batches are the same either way
  cache: true
  swap_probability: 0.5     # half the pairs as (query, anchor) with the inverted label
model:
  backbone: {depth: 18, width: 16, stem: light}
  descriptor_dim: 256
  decoder_hidden: [512, 256]
loss:
  form: squared
  init_alpha: 1.0
  init_beta: 1.0
