#include "data/dataset.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "util/error.h"
#include "util/files.h"
#include "util/text.h"

namespace rpr {

namespace fs = std::filesystem;

DatasetFormat parse_dataset_format(const std::string& text) {
  if (text == "7scenes") return DatasetFormat::kSevenScenes;
  if (text == "cambridge") return DatasetFormat::kCambridge;
  if (text == "pose_list") return DatasetFormat::kPoseList;
  throw ConfigError(
      str_cat("format must be one of 7scenes, cambridge, pose_list (got '", text, "')"));
}

std::string to_string(DatasetFormat format) {
  switch (format) {
    case DatasetFormat::kSevenScenes:
      return "7scenes";
    case DatasetFormat::kCambridge:
      return "cambridge";
    case DatasetFormat::kPoseList:
      return "pose_list";
  }
  return "?";
}

std::string DatasetOptions::split_file(const std::string& split) const {
  const std::string& configured = split == "train" ? train_file : test_file;
  if (!configured.empty()) return configured;
  switch (format) {
    case DatasetFormat::kSevenScenes:
      return split == "train" ? "TrainSplit.txt" : "TestSplit.txt";
    case DatasetFormat::kCambridge:
      return "dataset_" + split + ".txt";
    case DatasetFormat::kPoseList:
      return "";
  }
  return "";
}

std::string DatasetOptions::scene_name() const {
  if (!name.empty()) return name;
  fs::path path = fs::path(root).lexically_normal();
  if (path.filename().empty()) path = path.parent_path();
  return path.filename().string();
}

Camera DatasetOptions::default_camera() const {
  if (camera) return *camera;
  if (format == DatasetFormat::kCambridge) return Camera::cambridge_default();
  if (format == DatasetFormat::kSevenScenes) {
    const std::string intrinsics = join_path(root, kIntrinsicsFileName);
    if (is_file(intrinsics)) return read_intrinsics_file(intrinsics);
  }
  return Camera::seven_scenes_color();
}

void DatasetOptions::check() const {
  if (root.empty()) throw ConfigError("root must be set (the dataset's scene directory)");
  if (camera) {
    const std::string problem = camera->check();
    if (!problem.empty()) throw ConfigError("camera." + problem);
  }
  if (format == DatasetFormat::kPoseList && (train_file.empty() || test_file.empty())) {
    throw ConfigError(
        "train_file and test_file must be set for format pose_list (the pose-list files)");
  }
  if (!(max_abs_translation > 0)) throw ConfigError("max_abs_translation must be > 0");
  if (!(rotation_tolerance > 0)) throw ConfigError("rotation_tolerance must be > 0");
}

Camera read_intrinsics_file(const std::string& path) {
  const std::vector<std::string> lines = read_lines(path);
  for (size_t i = 0; i < lines.size(); ++i) {
    std::string_view line = trim(lines[i]);
    if (line.empty() || line.front() == '#') continue;
    const auto fields = split_whitespace(line);
    const std::string where = file_line(path, static_cast<long>(i + 1));
    if (fields.size() != 6) {
      throw InputError(
          str_cat(where, ": expected 6 values 'fx fy cx cy width height', found ", fields.size()));
    }
    double v[6];
    for (int k = 0; k < 6; ++k) v[k] = parse_double_or_throw(fields[k], where, "value");
    Camera camera{v[0], v[1], v[2], v[3], static_cast<int>(v[4]), static_cast<int>(v[5])};
    const std::string problem = camera.check();
    if (!problem.empty()) throw InputError(str_cat(where, ": ", problem));
    return camera;
  }
  throw InputError(str_cat(path, ": no intrinsics line 'fx fy cx cy width height' found"));
}

SplitFrames read_split(const DatasetOptions& options, const std::string& split) {
  options.check();
  if (split != "train" && split != "test") {
    throw ConfigError(str_cat("split must be 'train' or 'test' (got '", split, "')"));
  }
  if (!is_directory(options.root)) {
    throw InputError(str_cat("dataset.root: directory '", options.root, "' does not exist"));
  }
  SplitFrames frames;
  switch (options.format) {
    case DatasetFormat::kSevenScenes:
      frames = read_seven_scenes_split(options, split);
      break;
    case DatasetFormat::kCambridge:
      frames = read_cambridge_split(options, split);
      break;
    case DatasetFormat::kPoseList:
      frames = read_pose_list_split(options, split);
      break;
  }
  if (frames.frames.empty()) {
    throw InputError(str_cat(frames.source, ": split '", split, "' has no frames"));
  }
  return frames;
}

}  // namespace rpr
