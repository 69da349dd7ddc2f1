// Pose lists: "name qw qx qy qz tx ty tz [f]" per line, (q, t) world-to-camera
// (x_cam = R(q) x_world + t), as COLMAP and the visual-localization benchmarks write them.
#include <cmath>

#include "data/dataset.h"
#include "util/error.h"
#include "util/files.h"
#include "util/text.h"

namespace rpr {

SplitFrames read_pose_list_split(const DatasetOptions& options, const std::string& split) {
  SplitFrames result;
  result.split = split;
  const std::string path = join_path(options.root, options.split_file(split));
  result.source = path;
  if (!is_file(path)) throw InputError(str_cat(path, ": pose list not found"));
  const Camera camera = options.default_camera();
  const std::string image_root = options.image_root.empty() ? options.root : options.image_root;
  const std::vector<std::string> lines = read_lines(path);
  size_t present_images = 0;
  for (size_t i = 0; i < lines.size(); ++i) {
    const std::string_view line = trim(lines[i]);
    if (line.empty() || line.front() == '#') continue;
    const auto fields = split_whitespace(line);
    const std::string where = file_line(path, static_cast<long>(i + 1));
    if (fields.size() != 8 && fields.size() != 9) {
      throw InputError(str_cat(where,
                               ": expected 8 or 9 columns 'name qw qx qy qz tx ty tz [f]', found ",
                               fields.size()));
    }
    double v[8];
    for (size_t k = 1; k < fields.size(); ++k) {
      v[k - 1] = parse_double_or_throw(fields[k], where, "value");
      if (!std::isfinite(v[k - 1])) {
        throw InputError(str_cat(where, ": value '", fields[k], "' is not finite (NaN/Inf)"));
      }
    }
    const Rigid3 cam_from_world =
        Rigid3::from_wxyz(v[0], v[1], v[2], v[3], Eigen::Vector3d(v[4], v[5], v[6]));
    Frame frame;
    frame.name = std::string(fields[0]);
    const size_t slash = frame.name.find('/');
    frame.sequence = slash == std::string::npos ? "" : frame.name.substr(0, slash);
    frame.world_from_cam = cam_from_world.inverse();
    frame.camera = camera;
    if (fields.size() == 9) {
      if (!(v[7] > 0))
        throw InputError(str_cat(where, ": focal length must be > 0 (got ", v[7], ")"));
      frame.camera.fx = frame.camera.fy = v[7];
    }
    const std::string image = join_path(image_root, frame.name);
    if (is_file(image)) {
      frame.image_path = image;
      ++present_images;
    }
    result.frames.push_back(std::move(frame));
  }
  return result;
}

}  // namespace rpr
