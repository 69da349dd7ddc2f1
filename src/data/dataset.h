#pragma once
// Dataset readers (SPEC section 3): 7-Scenes native layout, Cambridge Landmarks
// dataset_{train,test}.txt, and pose lists (name qw qx qy qz tx ty tz [f], world-to-camera).
// Every reader yields frames with world_from_cam poses (camera-to-world) in one convention.

#include <optional>
#include <string>
#include <vector>

#include "geometry/camera.h"
#include "geometry/rigid3.h"

namespace rpr {

enum class DatasetFormat { kSevenScenes, kCambridge, kPoseList };

// "7scenes" / "cambridge" / "pose_list"; throws ConfigError for anything else.
DatasetFormat parse_dataset_format(const std::string& text);
std::string to_string(DatasetFormat format);

struct Frame {
  std::string name;  // the dataset's own name, e.g. "seq-01/frame-000000", "seq2/frame00001.png"
  std::string sequence;    // "seq-01", "seq2", ... (empty when the format has none)
  Rigid3 world_from_cam;   // camera-to-world
  std::string image_path;  // colour image on disk; empty when the dataset has no image for it
  std::string depth_path;  // depth map on disk; empty when none
  Camera camera;           // intrinsics of this frame
};

struct SplitFrames {
  std::string split;   // "train" / "test"
  std::string source;  // the file the split was read from
  std::vector<Frame> frames;
  std::vector<std::string> warnings;  // recoverable quirks, each naming file and line
};

struct DatasetOptions {
  DatasetFormat format = DatasetFormat::kSevenScenes;
  std::string root;        // dataset (scene) directory; must exist
  std::string name;        // scene label for tables; default: the last component of root
  std::string train_file;  // split file of "train"; default per format (below)
  std::string test_file;   // split file of "test"; default per format (below)
  std::string image_root;  // pose_list: where image names are resolved; default: root
  // Intrinsics; default per format: 7-Scenes colour camera (7scenes, pose_list; a 7scenes root
  // with an intrinsics.txt uses that), Cambridge 852x480 (cambridge). A pose list's f column
  // overrides fx = fy per frame.
  std::optional<Camera> camera;
  double max_abs_translation = 1e5;  // Cambridge rows with a larger |coordinate| are dropped
  double rotation_tolerance = 0.02;  // 7-Scenes: max |R^T R - I| accepted before SVD cleanup

  // Split file defaults: 7scenes TrainSplit.txt / TestSplit.txt; cambridge dataset_train.txt /
  // dataset_test.txt; pose_list has none (train_file / test_file must be set).
  std::string split_file(const std::string& split) const;
  std::string scene_name() const;
  Camera default_camera() const;
  void check() const;  // throws ConfigError naming the key (e.g. "root", "train_file")
};

// Reads one split ("train" or "test"). Throws InputError naming the file (and line) for a
// missing root, a missing split file, a split naming a missing sequence, a malformed pose,
// NaN/Inf, a matrix that is not a rotation, a wrong column count, or an empty split.
SplitFrames read_split(const DatasetOptions& options, const std::string& split);

// Individual readers (read_split dispatches on options.format).
SplitFrames read_seven_scenes_split(const DatasetOptions& options, const std::string& split);
SplitFrames read_cambridge_split(const DatasetOptions& options, const std::string& split);
SplitFrames read_pose_list_split(const DatasetOptions& options, const std::string& split);

// Parses one 7-Scenes frame-XXXXXX.pose.txt (16 numbers, camera-to-world, re-orthonormalised).
Rigid3 read_seven_scenes_pose(const std::string& path, double rotation_tolerance = 0.02);

// Reads "fx fy cx cy width height" from an intrinsics.txt ('#' starts a comment).
Camera read_intrinsics_file(const std::string& path);
inline constexpr const char* kIntrinsicsFileName = "intrinsics.txt";

}  // namespace rpr
