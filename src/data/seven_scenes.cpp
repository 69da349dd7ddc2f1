// 7-Scenes native layout: <root>/seq-XX/frame-XXXXXX.{pose.txt,color.png,depth.png},
// TrainSplit.txt / TestSplit.txt naming "sequence1" ... for seq-01 ...
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include "data/dataset.h"
#include "util/error.h"
#include "util/files.h"
#include "util/text.h"

namespace rpr {

namespace fs = std::filesystem;

Rigid3 read_seven_scenes_pose(const std::string& path, double rotation_tolerance) {
  const std::vector<std::string> lines = read_lines(path);
  double values[16];
  int count = 0;
  for (size_t i = 0; i < lines.size(); ++i) {
    for (std::string_view field : split_whitespace(lines[i])) {
      const std::string where = file_line(path, static_cast<long>(i + 1));
      const double value = parse_double_or_throw(field, where, "pose value");
      if (!std::isfinite(value)) {
        throw InputError(str_cat(where, ": pose value '", field, "' is not finite (NaN/Inf)"));
      }
      if (count < 16) values[count] = value;
      ++count;
    }
  }
  if (count != 16) {
    throw InputError(
        str_cat(path, ": expected 16 numbers (a 4x4 camera-to-world matrix), found ", count));
  }
  Eigen::Matrix4d matrix;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) matrix(r, c) = values[4 * r + c];
  }
  return Rigid3::from_matrix(matrix, rotation_tolerance, path);
}

namespace {

constexpr const char* kPoseSuffix = ".pose.txt";
constexpr const char* kColourSuffix = ".color.png";

// The name before `suffix` ("frame-000000" of "frame-000000.pose.txt"); empty when the name does
// not end with it or is nothing but the suffix.
std::string stem(const std::string& name, std::string_view suffix) {
  if (name.size() <= suffix.size() || !ends_with(name, suffix)) return "";
  return name.substr(0, name.size() - suffix.size());
}

// "sequence1" -> "seq-01"; also accepts "seq-01" and a bare number.
std::string sequence_directory(std::string_view entry, const std::string& where) {
  std::string_view digits = entry;
  if (digits.substr(0, 8) == "sequence") {
    digits.remove_prefix(8);
  } else if (digits.substr(0, 4) == "seq-") {
    digits.remove_prefix(4);
  }
  if (digits.empty() || digits.size() > 6 || !std::all_of(digits.begin(), digits.end(), [](char c) {
        return std::isdigit(static_cast<unsigned char>(c));
      })) {
    throw InputError(
        str_cat(where, ": expected a sequence name like 'sequence1', found '", entry, "'"));
  }
  const int number = std::stoi(std::string(digits));
  char buffer[16];
  std::snprintf(buffer, sizeof(buffer), "seq-%02d", number);
  return buffer;
}

}  // namespace

SplitFrames read_seven_scenes_split(const DatasetOptions& options, const std::string& split) {
  SplitFrames result;
  result.split = split;
  const std::string split_path = join_path(options.root, options.split_file(split));
  result.source = split_path;
  if (!is_file(split_path)) {
    throw InputError(str_cat(split_path, ": split file not found (expected ",
                             options.split_file(split), " in the dataset root)"));
  }
  const Camera camera = options.default_camera();
  const std::vector<std::string> lines = read_lines(split_path);
  ListedNames listed(split_path, "sequence");
  std::vector<std::string> missing_images;
  for (size_t line_index = 0; line_index < lines.size(); ++line_index) {
    const std::string_view entry = trim(lines[line_index]);
    if (entry.empty()) continue;
    const std::string where = file_line(split_path, static_cast<long>(line_index + 1));
    const std::string sequence = sequence_directory(entry, where);
    listed.add(sequence, static_cast<long>(line_index + 1));
    const std::string sequence_path = join_path(options.root, sequence);
    if (!is_directory(sequence_path)) {
      throw InputError(str_cat(where, ": sequence '", entry, "' names directory ", sequence_path,
                               ", which does not exist"));
    }
    std::vector<std::string> stems;
    std::vector<std::string> colour_stems;
    for (const auto& item : fs::directory_iterator(sequence_path)) {
      const std::string file = item.path().filename().string();
      if (const std::string pose = stem(file, kPoseSuffix); !pose.empty()) stems.push_back(pose);
      if (const std::string colour = stem(file, kColourSuffix); !colour.empty()) {
        colour_stems.push_back(colour);
      }
    }
    if (stems.empty()) {
      throw InputError(str_cat(where, ": sequence directory ", sequence_path,
                               " has no frame-XXXXXX.pose.txt files"));
    }
    std::sort(stems.begin(), stems.end());
    std::sort(colour_stems.begin(), colour_stems.end());
    std::vector<std::string> without_pose;
    std::set_difference(colour_stems.begin(), colour_stems.end(), stems.begin(), stems.end(),
                        std::back_inserter(without_pose));
    if (!without_pose.empty()) {
      result.warnings.push_back(
          str_cat(where, ": skipped ", without_pose.size(), " colour images in ", sequence_path,
                  " without a pose file, e.g. ", without_pose.front(), kColourSuffix, " (expected ",
                  without_pose.front(), kPoseSuffix, ")"));
    }
    for (const std::string& stem : stems) {
      Frame frame;
      frame.sequence = sequence;
      frame.name = sequence + "/" + stem;
      const std::string base = join_path(sequence_path, stem);
      frame.world_from_cam = read_seven_scenes_pose(base + kPoseSuffix, options.rotation_tolerance);
      if (is_file(base + kColourSuffix)) {
        frame.image_path = base + kColourSuffix;
      } else {
        missing_images.push_back(frame.name);
      }
      if (is_file(base + ".depth.png")) frame.depth_path = base + ".depth.png";
      frame.camera = camera;
      fit_camera_to_images(options, where, &frame);
      result.frames.push_back(std::move(frame));
    }
  }
  warn_missing_images(split_path, options.root, missing_images, result.frames.size(),
                      &result.warnings);
  return result;
}

}  // namespace rpr
