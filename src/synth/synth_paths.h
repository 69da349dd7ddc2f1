#pragma once
// Synthetic rooms around given camera paths (SPEC section 4, "Real camera paths"; issue 30 item
// 4): `rpr synth --trajectory POSES` renders a room around the poses of a real scene, so that
// pairs, overlaps and subspace diameters are exactly those of the real scene while the images
// are rendered.
//
// Sources (read with the dataset readers of data/dataset.h, so every pose has the same
// world_from_cam convention as everywhere else):
//   - a 7-Scenes scene directory (it holds TrainSplit.txt) or one of its split files;
//   - a Cambridge scene directory (it holds dataset_train.txt) or one of its dataset_*.txt;
//   - a pose list or an rpr absolute pose file ("name qw qx qy qz tx ty tz [f]",
//     world-to-camera) for the train split, with the test split's file given beside it (or found
//     by replacing "train" with "test" in its file name).
// The frame names must be those of the layout written (synth.format): 7scenes
// "seq-XX/frame-XXXXXX" (any extension after it, e.g. the pseudo-ground-truth lists'
// ".color.png"), cambridge "seqN/frameXXXXX.png"; every sequence lies in one split.
//
// The room frame: z up along the cameras' mean "up" (minus the mean camera y axis, which points
// down in the OpenCV camera frame: hand-held and robot cameras are held about level), x along the
// principal horizontal direction of the camera centres; the room is the drawn room grown to the
// centres' extent plus kSynthPathMargin on every horizontal side, with the lowest centre at
// min_camera_height above the floor and the ceiling at least kSynthPathHeadroom above the highest.
// Furniture and floor objects keep RoomConstraints::clearance (0.4 m) horizontally from every
// camera centre (they are placed between and around the cameras, never under or over one).
// The images are rendered from room_from_source * world_from_cam; the poses written are the
// source's world_from_cam, unchanged (printed with 17 significant digits), so the written scene
// reads back the source poses to rounding (1e-15).

#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include "geometry/rigid3.h"
#include "synth/synth.h"

namespace rpr {

inline constexpr double kSynthPathMargin = 1.5;    // m: room wall to the nearest camera centre
inline constexpr double kSynthPathHeadroom = 0.4;  // m: ceiling above the highest camera centre

struct SynthPathsOptions {
  std::string path;       // the source (see the list above)
  std::string test_path;  // pose lists: the test split's file (default: "train" -> "test")
  int step = 1;           // keep frames whose frame index is a multiple of step (every Nth)
  void check() const;     // throws ConfigError naming the flag
};

// Camera paths read from a source: sequences in the source's world frame, each frame with its
// number in the source's file names (SynthFrame::number), sorted by sequence and frame number.
struct SynthPaths {
  std::string train_source;  // the files read
  std::string test_source;
  std::vector<SynthSequence> sequences;
  std::vector<std::string> warnings;  // the readers' recoverable quirks
  int train_frames() const;
  int test_frames() const;
};

// Reads the source in the naming of `format`. Throws InputError naming the file (and line) for
// an unreadable source, a name that is not of the layout's form, a sequence in both splits, a
// split left empty by the step; ConfigError for bad options.
SynthPaths read_synth_paths(const SynthPathsOptions& options, SynthFormat format);

// The scene around the paths (see the top): the room of options.seed grown to the paths'
// extent, furniture clear of the cameras, shadow maps; and the transform from the source's world
// frame into the room. Every camera centre, mapped by room_from_source, is free space
// (SynthScene::is_free with a 0.15 m margin). Throws ConfigError for bad options.
struct SynthSceneAround {
  SynthScene scene;
  Rigid3 room_from_source;  // x_in_room = R x_in_source + t
};
SynthSceneAround make_synth_scene_around(const SynthOptions& options,
                                         const std::vector<SynthSequence>& sequences);

// Renders and writes the scene around `paths` in options.format's layout (synth.h), with the
// source's splits, sequence numbers, frame names and poses; options.sequences,
// frames_per_sequence, test_sequences and the motion knobs do not apply (the paths are given),
// and every frame has exposure gain 1. Same staging, atomic commit and errors as
// write_synth_scene.
SynthSummary write_synth_scene_along(const SynthOptions& options, const SynthPaths& paths,
                                     const SynthOutputOptions& output,
                                     const std::function<void()>& on_frame = {});

}  // namespace rpr
