#pragma once
// Dataset readers (SPEC section 3): 7-Scenes native layout, Cambridge Landmarks
// dataset_{train,test}.txt, and pose lists (name qw qx qy qz tx ty tz [f], world-to-camera).
// Every reader yields frames with world_from_cam poses (camera-to-world) in one convention.

#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>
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
  // Intrinsics; default: <root>/intrinsics.txt when present (any format; rpr synth writes
  // one), else per format: 7-Scenes colour camera (7scenes, pose_list), Cambridge 852x480
  // (cambridge). A pose list's f column overrides fx = fy per frame.
  std::optional<Camera> camera;
  double max_abs_translation = 1e5;  // Cambridge rows with a larger |coordinate| are dropped
  double rotation_tolerance = 0.02;  // 7-Scenes: max |R^T R - I| accepted before SVD cleanup
  bool scale_intrinsics = false;     // images of another size than the camera: scale the
                                     // intrinsics to them (else an error; fit_camera_to_images)

  // Split file defaults: 7scenes TrainSplit.txt / TestSplit.txt; cambridge dataset_train.txt /
  // dataset_test.txt; pose_list has none (train_file / test_file must be set).
  std::string split_file(const std::string& split) const;
  std::string scene_name() const;
  Camera default_camera() const;
  void check() const;  // throws ConfigError naming the key (e.g. "root", "train_file")
};

// Reads one split ("train" or "test"). Throws InputError naming the file (and line) for a
// missing root, a missing split file, a split naming a missing sequence, a malformed pose,
// NaN/Inf, a matrix that is not a rotation, a wrong column count, an empty split, a name (an
// image, a sequence) listed twice, a Cambridge list without its 3 header lines, or an image or
// depth map whose pixel size differs from the frame's camera (fit_camera_to_images). Frames
// listed without an image on disk are kept, with a warning listing them.
SplitFrames read_split(const DatasetOptions& options, const std::string& split);

// Individual readers (read_split dispatches on options.format).
SplitFrames read_seven_scenes_split(const DatasetOptions& options, const std::string& split);
SplitFrames read_cambridge_split(const DatasetOptions& options, const std::string& split);
SplitFrames read_pose_list_split(const DatasetOptions& options, const std::string& split);

// Parses one 7-Scenes frame-XXXXXX.pose.txt (16 numbers, camera-to-world, re-orthonormalised).
Rigid3 read_seven_scenes_pose(const std::string& path, double rotation_tolerance = 0.02);

// Reads "fx fy cx cy width height" from an intrinsics.txt ('#' starts a comment): exactly one
// such line, width and height whole numbers.
Camera read_intrinsics_file(const std::string& path);
inline constexpr const char* kIntrinsicsFileName = "intrinsics.txt";

// ---- Shared by the readers (cambridge.cpp, pose_list.cpp, seven_scenes.cpp) ----

// Checks the pixel sizes of frame->image_path and frame->depth_path (where set; the headers
// only, read_image_size) against frame->camera. One of another size throws InputError naming
// the file, its size, the camera's size and `listed_at` (the "file:line" that named the frame),
// unless options.scale_intrinsics: then the camera is scaled to the colour image (fx, cx by
// the width ratio; fy, cy by the height ratio), and a depth map of yet another size is left to
// the depth loader, which scales the intrinsics to it (data/depth_overlap.h).
void fit_camera_to_images(const DatasetOptions& options, const std::string& listed_at,
                          Frame* frame);

// The names one list file gives, to refuse duplicates: add() throws InputError
// "<file>:<line>: <what> '<name>' already listed at line <first>".
class ListedNames {
 public:
  ListedNames(std::string file, std::string what)
      : file_(std::move(file)), what_(std::move(what)) {}
  void add(const std::string& name, long line);

 private:
  std::string file_;
  std::string what_;  // "image", "sequence"
  std::unordered_map<std::string, long> first_line_;
};

// A list row "name value value ...", split by the pose-line tokenizer (data/pose_line.h): the
// name is the first field, double-quoted to hold spaces ("my scène/img 1.png" 1 0 0 0 0 0 0).
// Throws InputError at `where` for an unterminated or empty quote or text right after it.
struct ListRow {
  std::string name;
  std::vector<std::string> values;  // the fields after the name
};
ListRow split_list_row(std::string_view line, const std::string& where);

// Appends to `warnings` the frames listed without an image on disk: "<source>: no image files
// found under <image_root> (poses only)" when none has one, else "<source>: N image files
// named in the list are missing on disk: <first 5 of missing>; ...". `missing` holds one
// "file:line name" (or name) per frame without image.
void warn_missing_images(const std::string& source, const std::string& image_root,
                         const std::vector<std::string>& missing, size_t frames,
                         std::vector<std::string>* warnings);

}  // namespace rpr
