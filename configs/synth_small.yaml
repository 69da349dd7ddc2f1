# A tiny synthetic scene for tests and quick checks: 2 sequences x 20 frames at 64x48.
seed: 1
synth:
  width: 64
  height: 48
  sequences: 2
  frames_per_sequence: 20
  test_sequences: [2]
  furniture: 5
  small_objects: 4
  posters: 4
