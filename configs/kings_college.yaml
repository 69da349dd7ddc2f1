# Cambridge Landmarks KingsCollege, real poses in the PoseNet dataset_{train,test}.txt layout.
dataset:
  format: cambridge
  root: data/real_poses/cambridge/KingsCollege
  name: KingsCollege
pairs:
  anchor_split: train
  query_split: train
