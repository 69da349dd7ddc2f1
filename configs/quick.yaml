# Quick CPU training on the default synthetic scene (issue 4): a narrow ResNet-18 (width 16,
# light stem) at 96x72 with the image cache on, Adam 1e-3 with a cosine schedule, 14 epochs of
# 300 steps (134k pairs), every camera turned by up to 20 degrees with its label (loader.rotate_deg,
# README); about 7.5 minutes on 2 free cores (~300 pairs/s). Validation: queries from the last
# train sequence (an unseen trajectory), anchors from the others; MASE < 1 means better than the
# naive model. Measured on the default scene (2 cores, OpenBLAS, 2026-12-18): on the test split
# (rpr eval) MASE t 0.40-0.49 and R 0.32-0.76 at the thresholds 0.1 .. 0.9 (the naive model: 1);
# 12 epochs: t 0.41-0.5004; without the turns (8 epochs): MASE t 0.53-0.69, R 0.43-0.61.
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
  epochs: 14
  steps_per_epoch: 300
  lr: 1.0e-3
  weight_decay: 1.0e-4
  schedule: cosine
  warmup_steps: 100
  min_lr_factor: 0.05
  log_every: 50
  # The backbone's convolutions in bfloat16 where the CPU has bfloat16 instructions (AVX512_BF16,
  # AMX-BF16), float elsewhere (README, Training precision). On a 2.6 GHz Xeon with AMX: 484 s
  # of training at 278 pairs/s and test MASE t 0.411-0.495, against 699 s at 192 pairs/s and
  # 0.400-0.472 in float (--set train.precision=fp32).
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
  workers: 1                # one decoding thread beside torch's two: 89.7 vs 82.4 pairs/s with 2
                            # (2 cores, AMD EPYC); the batches are the same either way
  cache: true
  swap_probability: 0.5     # half the pairs as (query, anchor) with the inverted label
  rotate_deg: 20            # each camera turned about its centre by up to 20 degrees, the image
                            # warped and the label turned exactly (test MASE t at >= 0.5: 0.66
                            # without, 0.61 with 10, 0.51 with 20; 8 epochs each)
model:
  backbone: {depth: 18, width: 16, stem: light}
  descriptor_dim: 256
  decoder_hidden: [512, 256]
loss:
  form: squared
  init_alpha: 1.0
  init_beta: 1.0
