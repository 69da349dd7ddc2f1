#include "data/depth_overlap.h"

#include <algorithm>
#include <cmath>

#include "data/image.h"
#include "util/error.h"
#include "util/parallel.h"

namespace rpr {

namespace {

inline bool valid_depth(uint16_t mm) { return mm != 0 && mm != kDepthInvalidFar; }

// Full-resolution pixel (column or row) of cached sample `index`, clamped into the image.
inline int sample_pixel(int index, int downsample, int size) {
  return std::min(index * downsample + downsample / 2, size - 1);
}

}  // namespace

void DepthOverlapOptions::check() const {
  if (downsample < 1) throw ConfigError(str_cat("downsample must be >= 1 (got ", downsample, ")"));
  if (stride < 1) throw ConfigError(str_cat("stride must be >= 1 (got ", stride, ")"));
  if (!(abs_tolerance >= 0 && std::isfinite(abs_tolerance))) {
    throw ConfigError(str_cat("abs_tolerance must be >= 0 metres (got ", abs_tolerance, ")"));
  }
  if (!(rel_tolerance >= 0 && std::isfinite(rel_tolerance))) {
    throw ConfigError(str_cat("rel_tolerance must be >= 0 (got ", rel_tolerance, ")"));
  }
  if (abs_tolerance == 0 && rel_tolerance == 0) {
    throw ConfigError("abs_tolerance and rel_tolerance are both 0: no depth would ever agree");
  }
  if (!(focal >= 0 && std::isfinite(focal))) {
    throw ConfigError(
        str_cat("focal must be >= 0 pixels (got ", focal, "; 0 = colour intrinsics)"));
  }
}

DepthFrame make_depth_frame(const uint16_t* depth_mm, int width, int height, Camera camera,
                            const Rigid3& world_from_cam, int downsample) {
  DepthFrame frame;
  frame.world_from_cam = world_from_cam;
  camera.width = width;
  camera.height = height;
  frame.camera = camera;
  frame.downsample = downsample;
  frame.grid_width = (width + downsample - 1) / downsample;
  frame.grid_height = (height + downsample - 1) / downsample;
  frame.depth_mm.resize(size_t(frame.grid_width) * frame.grid_height);
  for (int j = 0; j < frame.grid_height; ++j) {
    const uint16_t* row = depth_mm + size_t(sample_pixel(j, downsample, height)) * width;
    for (int i = 0; i < frame.grid_width; ++i) {
      frame.depth_mm[size_t(j) * frame.grid_width + i] = row[sample_pixel(i, downsample, width)];
    }
  }
  return frame;
}

DepthFrame load_depth_frame(const Frame& frame, const DepthOverlapOptions& options) {
  if (frame.depth_path.empty()) {
    throw InputError(str_cat("frame ", frame.name,
                             " has no depth map (overlap.method depth needs "
                             "frame-XXXXXX.depth.png beside every pose)"));
  }
  int width = 0, height = 0;
  std::vector<uint16_t> depth;
  try {
    depth = read_depth_png(frame.depth_path, &width, &height);
  } catch (const InputError& e) {
    throw InputError(str_cat("frame ", frame.name, ": ", e.what()));
  }
  Camera camera = frame.camera;
  if (options.focal > 0) {
    camera.fx = camera.fy = options.focal;
    camera.cx = 0.5 * width;
    camera.cy = 0.5 * height;
  } else if (width != camera.width || height != camera.height) {
    // read_split lets a depth map of another size through only with dataset.scale_intrinsics.
    const double sx = static_cast<double>(width) / camera.width;
    const double sy = static_cast<double>(height) / camera.height;
    camera.fx *= sx;
    camera.cx *= sx;
    camera.fy *= sy;
    camera.cy *= sy;
  }
  return make_depth_frame(depth.data(), width, height, camera, frame.world_from_cam,
                          options.downsample);
}

std::vector<DepthFrame> load_depth_frames(const std::vector<Frame>& frames,
                                          const DepthOverlapOptions& options, int threads,
                                          const std::function<void(uint64_t)>& on_loaded) {
  options.check();
  std::vector<DepthFrame> result(frames.size());
  parallel_for(frames.size(), threads, 16, [&](size_t begin, size_t end, int) {
    for (size_t i = begin; i < end; ++i) result[i] = load_depth_frame(frames[i], options);
    if (on_loaded) on_loaded(end - begin);
  });
  return result;
}

DepthOverlap::DepthOverlap(const DepthOverlapOptions& options, OverlapSymmetry symmetry)
    : options_(options), symmetry_(symmetry) {
  options_.check();
}

double DepthOverlap::directed(const DepthFrame& s, const DepthFrame& t) const {
  const Rigid3 t_from_s = t.world_from_cam.inverse() * s.world_from_cam;
  const Eigen::Matrix3f rotation = t_from_s.rotation_matrix().cast<float>();
  const Eigen::Vector3f translation = t_from_s.translation.cast<float>();
  const Eigen::Vector3f col0 = rotation.col(0);
  const float fx = static_cast<float>(t.camera.fx), fy = static_cast<float>(t.camera.fy);
  const float cx = static_cast<float>(t.camera.cx), cy = static_cast<float>(t.camera.cy);
  const float width = static_cast<float>(t.camera.width);
  const float height = static_cast<float>(t.camera.height);
  const float inv_block = 1.0f / static_cast<float>(t.downsample);
  const float abs_tol = static_cast<float>(options_.abs_tolerance);
  const float rel_tol = static_cast<float>(options_.rel_tolerance);
  const int step = options_.stride;
  const double sfx = s.camera.fx, sfy = s.camera.fy, scx = s.camera.cx, scy = s.camera.cy;

  int valid = 0;
  int seen = 0;
  for (int j = 0; j < s.grid_height; j += step) {
    const float yn =
        static_cast<float>((sample_pixel(j, s.downsample, s.camera.height) + 0.5 - scy) / sfy);
    // A sample at depth d on the ray (xn, yn, 1) lands at d (xn R_0 + yn R_1 + R_2) + t in t.
    const Eigen::Vector3f row_ray = yn * rotation.col(1) + rotation.col(2);
    const uint16_t* row = s.depth_mm.data() + size_t(j) * s.grid_width;
    for (int i = 0; i < s.grid_width; i += step) {
      const uint16_t mm = row[i];
      if (!valid_depth(mm)) continue;
      ++valid;
      const float d = static_cast<float>(mm) * 0.001f;
      const float xn =
          static_cast<float>((sample_pixel(i, s.downsample, s.camera.width) + 0.5 - scx) / sfx);
      const Eigen::Vector3f p = d * (xn * col0 + row_ray) + translation;
      if (!(p.z() > 0)) continue;
      const float inv_z = 1.0f / p.z();
      const float u = fx * p.x() * inv_z + cx;
      const float v = fy * p.y() * inv_z + cy;
      if (!(u >= 0 && u < width && v >= 0 && v < height)) continue;
      const int bi = std::min(static_cast<int>(u * inv_block), t.grid_width - 1);
      const int bj = std::min(static_cast<int>(v * inv_block), t.grid_height - 1);
      const uint16_t target_mm = t.at(bi, bj);
      if (!valid_depth(target_mm)) continue;
      const float dt = static_cast<float>(target_mm) * 0.001f;
      if (std::abs(p.z() - dt) <= abs_tol + rel_tol * dt) ++seen;
    }
  }
  return valid > 0 ? static_cast<double>(seen) / valid : 0.0;
}

double DepthOverlap::score(const DepthFrame& anchor, const DepthFrame& query) const {
  const double qa = directed(query, anchor);
  switch (symmetry_) {
    case OverlapSymmetry::kNone:
      return qa;
    case OverlapSymmetry::kMean:
      return 0.5 * (qa + directed(anchor, query));
    case OverlapSymmetry::kMin:
      return qa > 0 ? std::min(qa, directed(anchor, query)) : 0.0;
  }
  return qa;
}

}  // namespace rpr
