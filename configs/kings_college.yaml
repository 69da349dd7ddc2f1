# Cambridge Landmarks KingsCollege, real poses in the PoseNet dataset_{train,test}.txt layout.
dataset:
  format: cambridge
  root: data/real_poses/cambridge/KingsCollege
  # The default camera is 852x480; original 1920x1080 images scale it (f 744.375 -> 1677).
  scale_intrinsics: true
  name: KingsCollege
pairs:
  anchor_split: train
  query_split: train
