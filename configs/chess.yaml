# 7-Scenes chess, real ground-truth poses (pose list, RGB camera, DSAC* calibration).
dataset:
  format: pose_list
  root: data/real_poses/7scenes/chess/pgt_dslam
  name: chess
  train_file: chess_train.txt
  test_file: chess_test.txt
pairs:
  anchor_split: train
  query_split: train
