# Frustum-overlap settings fitted by `rpr pairs calibrate` to the subspace diameters of
# data/paper/subspace_diameter.csv (Shalev et al., ECCV-W 2020), dataset cambridge: the best of
# the 104 outdoor settings searched (near, far, depth_spacing, max_rotation_deg, symmetric; see
# docs/paper_diameters.md for the search and the command).
# Fitted scenes (train x train pairs): KingsCollege, OldHospital, StMarysChurch.
# Worst factor max(r, 1/r) over those scenes and thresholds tau 0.2 ... 0.9: 1.538 (at
# OldHospital tau 0.80) with 300 anchor frames per scene; mean |log r| 0.203.
# On all train frames: 1.48 (at OldHospital tau 0.80).
# The other three Cambridge scenes (GreatCourt, ShopFacade, Street) are not in the published rows.
# Use: rpr pairs --config configs/overlap/paper_cambridge.yaml --set dataset.format=cambridge --set dataset.root=...
overlap:
  method: frustum
  near: 2
  near_plane: distance
  far: 10
  grid_u: 16
  grid_v: 12
  grid_depth: 16
  depth_spacing: depth
  max_rotation_deg: 60
  symmetric: none
