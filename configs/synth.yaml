# The default synthetic scene (rpr synth --config configs/synth.yaml --out DIR). These values are
# also the built-in defaults. Each key is documented in src/data/synth.h (SynthOptions).
# 40 sequences x 75 frames at 320x240: 3000 frames, about 45 s on 2 cores. Many short paths
# give the viewpoint variety a regressor needs (see src/data/synth.h).
# Another room: --set seed=2 (the seed drives layout, textures, trajectories and noise).
seed: 1
threads: 0                  # rendering threads (0 = all cores); the output does not depend on it
synth:
  format: 7scenes           # 7scenes | cambridge
  # Camera: 0 derives the intrinsics from the width like the 7-Scenes colour camera
  # (fx = fy = 525 * width / 640, principal point at the image centre).
  width: 320
  height: 240
  fx: 0
  fy: 0
  cx: 0
  cy: 0
  near: 0.1                 # m: nearer surfaces get depth 65535 (invalid)
  far: 15.0                 # m: farther surfaces get depth 65535 (invalid)
  # Sequences and splits: test_sequences lists 1-based sequence numbers, the others are train;
  # empty means every third sequence (here 3, 6, ..., 39).
  sequences: 40
  frames_per_sequence: 75
  test_sequences: []
  # Room and content.
  room_min_side: 4.5
  room_max_side: 7.5
  room_min_height: 2.5
  room_max_height: 3.1
  furniture: 9
  small_objects: 10
  posters: 7
  windows: 1
  lights: 2
  # Camera motion (walks, orbits, pure rotations and close-ups, hand-held shake).
  speed: 0.03               # m per frame while walking
  keyframe_interval: 10     # frames between trajectory control points
  shake_translation: 0.004  # m
  shake_rotation_deg: 0.4
  min_camera_height: 0.8
  max_camera_height: 1.8
  # Appearance.
  ambient: 0.35
  shadows: true
  texture_samples: 4        # 1 or 4 (texture anti-aliasing on the hit surface)
  noise: 1.5                # sensor noise std in grey levels
  exposure_jitter: 0.08
  vignetting: 0.2
