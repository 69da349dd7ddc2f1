// Cambridge Landmarks (PoseNet) dataset_{train,test}.txt: three header lines, then
// "seqN/frameXXXXX.png X Y Z W P Q R" with XYZ the camera centre in world and WPQR the (w,x,y,z)
// quaternion of the world-to-camera rotation (SPEC section 3).
#include <algorithm>
#include <cmath>

#include "data/dataset.h"
#include "util/error.h"
#include "util/files.h"
#include "util/text.h"

namespace rpr {

namespace {

constexpr size_t kHeaderLines = 3;
constexpr size_t kColumns = 8;           // image X Y Z W P Q R
constexpr double kUnitTolerance = 1e-3;  // |‖q‖ - 1| above this is reported

// True when a header line would read as a pose row: a name and 7 numbers.
bool looks_like_pose_row(std::string_view line) {
  const auto fields = split_whitespace(line);
  if (fields.size() != kColumns) return false;
  double value = 0.0;
  return std::all_of(fields.begin() + 1, fields.end(),
                     [&](std::string_view field) { return parse_double(field, &value); });
}

}  // namespace

SplitFrames read_cambridge_split(const DatasetOptions& options, const std::string& split) {
  SplitFrames result;
  result.split = split;
  const std::string path = join_path(options.root, options.split_file(split));
  result.source = path;
  if (!is_file(path)) {
    throw InputError(str_cat(path, ": split file not found (expected ", options.split_file(split),
                             " in the dataset root)"));
  }
  const Camera camera = options.default_camera();
  const std::vector<std::string> lines = read_lines(path);
  for (size_t i = 0; i < std::min(kHeaderLines, lines.size()); ++i) {
    if (looks_like_pose_row(lines[i])) {
      throw InputError(str_cat(file_line(path, static_cast<long>(i + 1)),
                               ": found a pose row where header line ", i + 1,
                               " was expected: the 3 header lines appear to be missing (expected "
                               "3 lines of text, then 'image X Y Z W P Q R' rows)"));
    }
  }
  ListedNames listed(path, "image");
  std::vector<std::string> missing_images;
  for (size_t i = kHeaderLines; i < lines.size(); ++i) {
    const std::string where = file_line(path, static_cast<long>(i + 1));
    const ListRow row = split_list_row(lines[i], where);
    if (row.name.empty()) continue;
    const std::vector<std::string>& fields = row.values;
    if (fields.size() + 1 != kColumns) {
      throw InputError(
          str_cat(where, ": expected 8 columns 'image X Y Z W P Q R', found ", fields.size() + 1));
    }
    listed.add(row.name, static_cast<long>(i + 1));
    double v[7];
    for (int k = 0; k < 7; ++k) {
      v[k] = parse_double_or_throw(fields[k], where, "value");
      if (!std::isfinite(v[k])) {
        throw InputError(str_cat(where, ": value '", fields[k], "' is not finite (NaN/Inf)"));
      }
    }
    const Eigen::Vector3d centre(v[0], v[1], v[2]);
    if (centre.cwiseAbs().maxCoeff() > options.max_abs_translation) {
      result.warnings.push_back(
          str_cat(where, ": dropped ", row.name, ": absurd camera position (", v[0], ", ", v[1],
                  ", ", v[2], "), beyond max_abs_translation ", options.max_abs_translation));
      continue;
    }
    const double norm = std::sqrt(v[3] * v[3] + v[4] * v[4] + v[5] * v[5] + v[6] * v[6]);
    if (!(norm > 1e-9)) throw InputError(str_cat(where, ": quaternion is zero"));
    if (std::abs(norm - 1.0) > kUnitTolerance) {
      result.warnings.push_back(
          str_cat(where, ": quaternion of ", row.name, " has norm ", norm, "; normalised"));
    }
    // world-to-camera rotation R; camera-to-world = (R^T, centre).
    const Rigid3 cam_from_world_rotation = Rigid3::from_wxyz(v[3], v[4], v[5], v[6], {0, 0, 0});
    Frame frame;
    frame.name = row.name;
    const size_t slash = frame.name.find('/');
    frame.sequence = slash == std::string::npos ? "" : frame.name.substr(0, slash);
    frame.world_from_cam = Rigid3(cam_from_world_rotation.rotation.conjugate(), centre);
    frame.camera = camera;
    const std::string image = join_path(options.root, frame.name);
    if (is_file(image)) {
      frame.image_path = image;
      fit_camera_to_images(options, where, &frame);
    } else {
      missing_images.push_back(str_cat(where, " ", frame.name));
    }
    result.frames.push_back(std::move(frame));
  }
  warn_missing_images(path, options.root, missing_images, result.frames.size(), &result.warnings);
  return result;
}

}  // namespace rpr
