# Frustum-overlap settings fitted by `rpr pairs calibrate` to the subspace diameters of
# data/paper/subspace_diameter.csv (Shalev et al., ECCV-W 2020), dataset 7scenes: the best of the
# 58 indoor settings searched (near, near_plane, far, depth_spacing, max_rotation_deg; see
# docs/paper_diameters.md for the search and the command).
# Fitted scenes (train x train pairs): chess, fire, office, redkitchen.
# Worst factor max(r, 1/r) over those scenes and thresholds tau 0.2 ... 0.9: 1.823 (at chess
# tau 0.90) with 200 anchor frames per scene; mean |log r| 0.278.
# On all train frames: 1.88 (at redkitchen tau 0.80).
# The other three 7-Scenes scenes (heads, pumpkin, stairs) are not in the published rows.
# Use: rpr pairs --config configs/overlap/paper_7scenes.yaml --set dataset.root=... (other keys as usual)
overlap:
  method: frustum
  near: 3
  near_plane: distance
  far: 8
  grid_u: 16
  grid_v: 12
  grid_depth: 16
  depth_spacing: depth
  max_rotation_deg: 60
  symmetric: none
