// Cambridge Landmarks (PoseNet) dataset_{train,test}.txt: three header lines, then
// "seqN/frameXXXXX.png X Y Z W P Q R" with XYZ the camera centre in world and WPQR the (w,x,y,z)
// quaternion of the world-to-camera rotation (SPEC section 3).
#include <cmath>

#include "data/dataset.h"
#include "util/error.h"
#include "util/files.h"
#include "util/text.h"

namespace rpr {

namespace {
constexpr int kHeaderLines = 3;
constexpr double kUnitTolerance = 1e-3;  // |‖q‖ - 1| above this is reported
constexpr size_t kMaxListedMissing = 5;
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
  std::vector<std::string> missing_images;
  size_t present_images = 0;
  for (size_t i = kHeaderLines; i < lines.size(); ++i) {
    const auto fields = split_whitespace(lines[i]);
    if (fields.empty()) continue;
    const std::string where = file_line(path, static_cast<long>(i + 1));
    if (fields.size() != 8) {
      throw InputError(
          str_cat(where, ": expected 8 columns 'image X Y Z W P Q R', found ", fields.size()));
    }
    double v[7];
    for (int k = 0; k < 7; ++k) {
      v[k] = parse_double_or_throw(fields[k + 1], where, "value");
      if (!std::isfinite(v[k])) {
        throw InputError(str_cat(where, ": value '", fields[k + 1], "' is not finite (NaN/Inf)"));
      }
    }
    const Eigen::Vector3d centre(v[0], v[1], v[2]);
    if (centre.cwiseAbs().maxCoeff() > options.max_abs_translation) {
      result.warnings.push_back(
          str_cat(where, ": dropped ", fields[0], ": absurd camera position (", v[0], ", ", v[1],
                  ", ", v[2], "), beyond max_abs_translation ", options.max_abs_translation));
      continue;
    }
    const double norm = std::sqrt(v[3] * v[3] + v[4] * v[4] + v[5] * v[5] + v[6] * v[6]);
    if (!(norm > 1e-9)) throw InputError(str_cat(where, ": quaternion is zero"));
    if (std::abs(norm - 1.0) > kUnitTolerance) {
      result.warnings.push_back(
          str_cat(where, ": quaternion of ", fields[0], " has norm ", norm, "; normalised"));
    }
    // world-to-camera rotation R; camera-to-world = (R^T, centre).
    const Rigid3 cam_from_world_rotation = Rigid3::from_wxyz(v[3], v[4], v[5], v[6], {0, 0, 0});
    Frame frame;
    frame.name = std::string(fields[0]);
    const size_t slash = frame.name.find('/');
    frame.sequence = slash == std::string::npos ? "" : frame.name.substr(0, slash);
    frame.world_from_cam = Rigid3(cam_from_world_rotation.rotation.conjugate(), centre);
    frame.camera = camera;
    const std::string image = join_path(options.root, frame.name);
    if (is_file(image)) {
      frame.image_path = image;
      ++present_images;
    } else {
      missing_images.push_back(str_cat(where, " ", frame.name));
    }
    result.frames.push_back(std::move(frame));
  }
  if (present_images == 0 && !result.frames.empty()) {
    result.warnings.push_back(
        str_cat(path, ": no image files found under ", options.root, " (poses only)"));
  } else if (!missing_images.empty()) {
    std::string listed;
    for (size_t k = 0; k < std::min(kMaxListedMissing, missing_images.size()); ++k) {
      listed += (k ? "; " : "") + missing_images[k];
    }
    result.warnings.push_back(str_cat(
        path, ": ", missing_images.size(), " image files named in the list are missing on disk: ",
        listed, missing_images.size() > kMaxListedMissing ? "; ..." : ""));
  }
  return result;
}

}  // namespace rpr
