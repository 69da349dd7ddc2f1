# A scene-agnostic model (issue 10): the quick config's backbone trained on a corpus of 72
# synthetic rooms, each room one scene (pairs mined within it), with the correlation decoder
# (model.decoder_input: correlation, README): it reads where each cell of one view went in the
# other, not what the rooms look like. models/synth_multiroom.pt was trained with this file
# (in float: --set train.precision=fp32 reproduces that; see train.precision below):
#   rpr synth --config configs/synth.yaml --rooms 24 --set seed=1001 --set synth.sequences=12 \
#     --out runs/corpus
#   rpr synth --config configs/synth.yaml --rooms 24 --set seed=1025 --set synth.sequences=6 \
#     --out runs/corpus2
#   rpr synth --config configs/synth.yaml --rooms 24 --set seed=1049 --set synth.sequences=6 \
#     --out runs/corpus3
#   tools/launch_local.sh 2 build/tools/rpr train --config configs/multiroom.yaml --out runs/multiroom
#   rpr export --checkpoint runs/multiroom/checkpoints/best.pt --out models/synth_multiroom.pt
# Two data-parallel processes of one thread each (a batch of 2 x 32 pairs per step), each with
# its own loader thread, on 2 cores (one process of two threads is slower here: its one loader
# thread decodes every image of the corpus in the first epoch). One process works too:
# rpr train --config configs/multiroom.yaml --set threads=0.
# The corpus's seeds (1001 .. 1072) leave the default room (seed 1), the main job's extra rooms
# (2, 3) and any other seed free for held-out evaluation. The README gives the held-out numbers.
seed: 1
threads: 1                  # per process: trained as 2 data-parallel processes (see top)
datasets:
  - corpus: runs/corpus     # every room of the corpus (rpr synth --rooms): 24 rooms, 12 paths
  - corpus: runs/corpus2    # 24 more rooms of 6 paths each (seeds 1025 .. 1048)
  - corpus: runs/corpus3    # 24 more rooms of 6 paths each (seeds 1049 .. 1072)
train:
  min_overlap: 0.2
  max_pairs: 0
  scene_weighting: balanced
  epochs: 13                # 14300 steps: 55.4 min on 2 cores of an AMD EPYC in float (12
                            # epochs: 47.4; 14 would pass 60); 58.7 min on a 2.6 GHz Xeon in bf16
  steps_per_epoch: 1100     # per process (64 pairs a step with two)
  lr: 1.0e-3
  weight_decay: 1.0e-4
  schedule: cosine
  warmup_steps: 200
  min_lr_factor: 0.05
  log_every: 100
  # bfloat16 convolutions where the CPU has bfloat16 instructions (README, Training precision).
  # On the 2.6 GHz Xeon (AMX): 3521 s (58.7 min, 259.9 pairs/s) against 74.6-79.0 min in float,
  # validation 0.719 / 0.549 (best, epoch 12), held-out mean MASE t / R 0.695 / 0.474 (the
  # shipped model, trained in float: 0.693 / 0.466; a second float seed 0.747 / 0.509).
  # models/synth_multiroom.pt was trained in float (fp32, the default, before this key existed).
  precision: auto
validation:
  mode: sequences
  holdout: 1                # queries from each room's last train sequence
  max_pairs: 150            # per room
  every_epochs: 2           # 22 s each; the last epoch always validates (it is best.pt)
images:
  train: {width: 96, height: 72, resize_mode: shorter_side, resize: 72, crop: center,
          brightness: 0.2, contrast: 0.2, saturation: 0.2, hue: 0.02}
  eval: {width: 96, height: 72, resize_mode: shorter_side, resize: 72, crop: center}
loader:
  batch_size: 32
  workers: 1
  cache: true
  # 0: every pair as mined, anchor first. The overlap score is directional (it prefers queries
  # in front of their anchor: the pairs of a test query with its map images move forward by
  # 0.8-1.2 m on average), and swapping half the pairs taught the model a symmetric prior that
  # shrank its translations (it was 0.5; README, A scene-agnostic model: "Why no pair swap").
  swap_probability: 0
  rotate_deg: 20            # random camera turns (image and label), README: augmentation
  # false: each image its own zoom (scale 0.9-1), as models/synth_multiroom.pt was trained. One
  # window for both (true, the default) took the quick config's test MASE t from 0.400-0.509 to
  # 0.400-0.472, but it did not help transfer: on 24 rooms held-out mean MASE t 0.916 against
  # 0.875 and 0.933 for two seeds; this whole config with true, held-out mean t / R 0.725 / 0.507
  # against the shipped 0.693 / 0.466 (room_9003 0.98 against 0.91). So the shipped model's
  # setting stays (README).
  shared_window: false
model:
  backbone: {depth: 18, width: 16, stem: light}
  descriptor_dim: 256
  pool_grid: [3, 4]         # the retrieval descriptor's pooling grid
  decoder_input: correlation  # the decoder reads cell-to-cell cosines, not descriptors (README)
  correlation_stage: 3      # stage 3's map: 9 x 12 cells at 96 x 72
  correlation_grid: [9, 12]
  correlation_dim: 64
  correlation_context: 16   # each cell's own features beside the cosines (distances)
  decoder_hidden: [256, 256]
loss:
  form: squared
  init_alpha: 1.0
  init_beta: 1.0
