# A scene-agnostic model (issue 10): the quick config's network trained on a corpus of synthetic
# rooms, each room one scene (pairs mined within it), so that the model learns relative pose
# rather than one room. models/synth_multiroom.pt was trained with this file:
#   rpr synth --config configs/synth.yaml --rooms 24 --set seed=1001 --set synth.sequences=12 \
#     --out runs/corpus
#   tools/launch_local.sh 2 build/tools/rpr train --config configs/multiroom.yaml --out runs/multiroom
# Two data-parallel processes of one thread each (a batch of 2 x 32 pairs per step), each with
# its own loader thread: 225 pairs/s over the whole run, 26 minutes (2 cores, AMD EPYC with
# AVX-512). One process of two threads ran at 90 pairs/s through its first 500 steps, where one
# loader thread decodes every image of the 24 rooms (on one warm room it trains at ~228 pairs/s).
# One process works too: rpr train --config configs/multiroom.yaml --set threads=0.
# The corpus's seeds (1001 .. 1024) leave the default room (seed 1), the main job's extra rooms
# (2, 3) and any other seed free for held-out evaluation. The README gives the held-out numbers.
seed: 1
threads: 1                  # per process: trained as 2 data-parallel processes (see top)
datasets:
  - corpus: runs/corpus     # every room of the corpus (rpr synth --rooms)
train:
  min_overlap: 0.2
  max_pairs: 0
  scene_weighting: balanced
  epochs: 10
  steps_per_epoch: 550      # per process (64 pairs a step with two)
  lr: 1.0e-3
  weight_decay: 1.0e-4
  schedule: cosine
  warmup_steps: 200
  min_lr_factor: 0.05
  log_every: 100
validation:
  mode: sequences
  holdout: 1                # queries from each room's last train sequence
  max_pairs: 300            # per room
images:
  train: {width: 96, height: 72, resize_mode: shorter_side, resize: 72, crop: center,
          brightness: 0.2, contrast: 0.2, saturation: 0.2, hue: 0.02}
  eval: {width: 96, height: 72, resize_mode: shorter_side, resize: 72, crop: center}
loader:
  batch_size: 32
  workers: 1
  cache: true
  swap_probability: 0.5
model:
  backbone: {depth: 18, width: 16, stem: light}
  descriptor_dim: 256
  pool_grid: [3, 4]         # the layout of the feature map, not only its average (see README)
  decoder_hidden: [512, 256]
loss:
  form: squared
  init_alpha: 1.0
  init_beta: 1.0
