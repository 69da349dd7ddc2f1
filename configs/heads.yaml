# 7-Scenes heads in its native layout, real ground-truth poses only (no images), from
# data/real_poses/7scenes/heads/native (TrainSplit.txt = sequence2, TestSplit.txt = sequence1).
dataset:
  format: 7scenes
  root: data/real_poses/7scenes/heads/native
  name: heads
# Indoor overlap defaults, written out for reference.
overlap:
  near: 0.1
  far: 3.0
  grid_u: 16
  grid_v: 12
  grid_depth: 16
  max_rotation_deg: 60
  symmetric: none
pairs:
  anchor_split: train
  query_split: train
