#include "data/dataset.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iterator>
#include <limits>

#include "data/image.h"
#include "data/pose_line.h"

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
  const std::string intrinsics = join_path(root, kIntrinsicsFileName);
  if (is_file(intrinsics)) return read_intrinsics_file(intrinsics);
  if (format == DatasetFormat::kCambridge) return Camera::cambridge_default();
  return Camera::seven_scenes_color();
}

void DatasetOptions::check() const {
  if (root.empty()) throw ConfigError("root must be set (the dataset's scene directory)");
  if (camera) {
    try {
      camera->check();
    } catch (const ConfigError& e) {
      throw ConfigError(std::string("camera.") + e.what());
    }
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
  std::optional<Camera> camera;
  size_t camera_line = 0;
  for (size_t i = 0; i < lines.size(); ++i) {
    std::string_view line = trim(lines[i]);
    if (line.empty() || line.front() == '#') continue;
    const std::string where = file_line(path, static_cast<long>(i + 1));
    if (camera) {
      throw InputError(str_cat(where, ": a second intrinsics line (the first is line ", camera_line,
                               "); expected exactly one 'fx fy cx cy width height'"));
    }
    const auto fields = split_whitespace(line);
    if (fields.size() != 6) {
      throw InputError(
          str_cat(where, ": expected 6 values 'fx fy cx cy width height', found ", fields.size()));
    }
    double v[6];
    for (int k = 0; k < 6; ++k) v[k] = parse_double_or_throw(fields[k], where, "value");
    for (int k = 4; k < 6; ++k) {
      if (!(v[k] == std::floor(v[k]) && v[k] > 0 && v[k] <= std::numeric_limits<int>::max())) {
        throw InputError(str_cat(where, ": ", k == 4 ? "width" : "height", " '", fields[k],
                                 "' is not a whole number of pixels > 0"));
      }
    }
    camera = Camera{v[0], v[1], v[2], v[3], static_cast<int>(v[4]), static_cast<int>(v[5])};
    try {
      camera->check();
    } catch (const ConfigError& e) {
      throw InputError(str_cat(where, ": ", e.what()));
    }
    camera_line = i + 1;
  }
  if (!camera) {
    throw InputError(str_cat(path, ": no intrinsics line 'fx fy cx cy width height' found"));
  }
  return *camera;
}

namespace {

std::string size_text(int width, int height) { return str_cat(width, "x", height); }

}  // namespace

void fit_camera_to_images(const DatasetOptions& options, const std::string& listed_at,
                          Frame* frame) {
  Camera& camera = frame->camera;
  auto mismatch = [&](const std::string& path, const char* what, const ImageSize& size,
                      const std::string& fix) {
    return InputError(str_cat(path, ": ", what, " is ", size_text(size.width, size.height),
                              " pixels, expected ", size_text(camera.width, camera.height),
                              " (the camera of frame '", frame->name, "' listed at ", listed_at,
                              "); ", fix, " or set dataset.scale_intrinsics: true to scale the ",
                              "intrinsics to it"));
  };
  if (!frame->image_path.empty()) {
    const ImageSize size = read_image_size(frame->image_path);
    if (size.width != camera.width || size.height != camera.height) {
      if (!options.scale_intrinsics) {
        throw mismatch(frame->image_path, "image", size,
                       str_cat("give the intrinsics at this size (dataset.camera or ",
                               kIntrinsicsFileName, ")"));
      }
      camera = camera.scaled_to(size.width, size.height);
    }
  }
  if (!frame->depth_path.empty() && !options.scale_intrinsics) {
    const ImageSize size = read_image_size(frame->depth_path);
    if (size.width != camera.width || size.height != camera.height) {
      throw mismatch(frame->depth_path, "depth map", size,
                     "write the depth map at the camera's size (registered to the colour image)");
    }
  }
}

void ListedNames::add(const std::string& name, long line) {
  const auto [first, inserted] = first_line_.emplace(name, line);
  if (!inserted) {
    throw InputError(str_cat(file_line(file_, line), ": ", what_, " '", name,
                             "' already listed at line ", first->second));
  }
}

ListRow split_list_row(std::string_view line, const std::string& where) {
  std::vector<std::string> fields = split_pose_fields(line, where);
  ListRow row;
  if (fields.empty()) return row;
  row.name = std::move(fields.front());
  row.values.assign(std::make_move_iterator(fields.begin() + 1),
                    std::make_move_iterator(fields.end()));
  return row;
}

void warn_missing_images(const std::string& source, const std::string& image_root,
                         const std::vector<std::string>& missing, size_t frames,
                         std::vector<std::string>* warnings) {
  constexpr size_t kMaxListed = 5;
  if (frames == 0 || missing.empty()) return;
  if (missing.size() == frames) {
    warnings->push_back(
        str_cat(source, ": no image files found under ", image_root, " (poses only)"));
    return;
  }
  std::string listed;
  for (size_t k = 0; k < std::min(kMaxListed, missing.size()); ++k) {
    listed += (k ? "; " : "") + missing[k];
  }
  warnings->push_back(str_cat(source, ": ", missing.size(),
                              " image files named in the list are missing on disk: ", listed,
                              missing.size() > kMaxListed ? "; ..." : ""));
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
