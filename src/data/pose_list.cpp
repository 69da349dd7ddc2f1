// Pose lists: "name qw qx qy qz tx ty tz [f]" per line, (q, t) world-to-camera
// (x_cam = R(q) x_world + t), as COLMAP and the visual-localization benchmarks write them.
#include <cmath>

#include "data/dataset.h"
#include "data/pose_line.h"
#include "util/error.h"
#include "util/files.h"
#include "util/text.h"

namespace rpr {

namespace {
constexpr double kUnitTolerance = 1e-3;  // |‖q‖ - 1| above this is reported
constexpr const char* kQuoteHint = "write a name with spaces in double quotes";
}  // namespace

SplitFrames read_pose_list_split(const DatasetOptions& options, const std::string& split) {
  SplitFrames result;
  result.split = split;
  const std::string path = join_path(options.root, options.split_file(split));
  result.source = path;
  if (!is_file(path)) throw InputError(str_cat(path, ": pose list not found"));
  const Camera camera = options.default_camera();
  const std::string image_root = options.image_root.empty() ? options.root : options.image_root;
  std::vector<std::string> lines = read_lines(path);
  if (!lines.empty()) lines.front() = std::string(strip_utf8_bom(lines.front()));
  ListedNames listed(path, "image");
  std::vector<std::string> missing_images;
  for (size_t i = 0; i < lines.size(); ++i) {
    if (is_blank_or_comment(lines[i])) continue;
    const std::string where = file_line(path, static_cast<long>(i + 1));
    const ListRow row = split_list_row(lines[i], where);
    const std::vector<std::string>& fields = row.values;
    if (fields.size() != 7 && fields.size() != 8) {
      throw InputError(str_cat(where,
                               ": expected 8 or 9 columns 'name qw qx qy qz tx ty tz [f]', found ",
                               fields.size() + 1, " (", kQuoteHint, ")"));
    }
    double first_value = 0.0;
    if (!parse_double(fields[0], &first_value)) {
      throw InputError(str_cat(where, ": value '", fields[0], "' after the name '", row.name,
                               "' is not a number (", kQuoteHint, ")"));
    }
    listed.add(row.name, static_cast<long>(i + 1));
    double v[8];
    for (size_t k = 0; k < fields.size(); ++k) {
      v[k] = parse_double_or_throw(fields[k], where, "value");
      if (!std::isfinite(v[k])) {
        throw InputError(str_cat(where, ": value '", fields[k], "' is not finite (NaN/Inf)"));
      }
    }
    if (is_zero_quaternion(v[0], v[1], v[2], v[3])) {
      throw InputError(str_cat(where, ": quaternion is zero"));
    }
    const double norm = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2] + v[3] * v[3]);
    if (std::abs(norm - 1.0) > kUnitTolerance) {
      result.warnings.push_back(
          str_cat(where, ": quaternion of ", row.name, " has norm ", norm, "; normalised"));
    }
    const Rigid3 cam_from_world =
        Rigid3::from_wxyz(v[0], v[1], v[2], v[3], Eigen::Vector3d(v[4], v[5], v[6]));
    Frame frame;
    frame.name = row.name;
    const size_t slash = frame.name.find('/');
    frame.sequence = slash == std::string::npos ? "" : frame.name.substr(0, slash);
    frame.world_from_cam = cam_from_world.inverse();
    frame.camera = camera;
    if (fields.size() == 8) {
      if (!(v[7] > 0)) {
        throw InputError(str_cat(where, ": focal length must be > 0 (got ", v[7], ")"));
      }
      frame.camera.fx = frame.camera.fy = v[7];
    }
    const std::string image = join_path(image_root, frame.name);
    if (is_file(image)) {
      frame.image_path = image;
      fit_camera_to_images(options, where, &frame);
    } else {
      missing_images.push_back(str_cat(where, " ", frame.name));
    }
    result.frames.push_back(std::move(frame));
  }
  warn_missing_images(path, image_root, missing_images, result.frames.size(), &result.warnings);
  return result;
}

}  // namespace rpr
