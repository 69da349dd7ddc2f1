#include "geometry/frustum.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "util/constants.h"
#include "util/error.h"

namespace rpr {

DepthSpacing parse_depth_spacing(const std::string& text) {
  if (text == "depth") return DepthSpacing::kDepth;
  if (text == "volume") return DepthSpacing::kVolume;
  throw ConfigError(str_cat("depth_spacing must be depth or volume (got '", text, "')"));
}

std::string to_string(DepthSpacing spacing) {
  return spacing == DepthSpacing::kVolume ? "volume" : "depth";
}

NearPlane parse_near_plane(const std::string& text) {
  if (text == "distance") return NearPlane::kDistance;
  if (text == "focal") return NearPlane::kFocal;
  throw ConfigError(str_cat("near_plane must be distance or focal (got '", text, "')"));
}

std::string to_string(NearPlane near_plane) {
  return near_plane == NearPlane::kFocal ? "focal" : "distance";
}

void FrustumOptions::check() const {
  if (!(std::isfinite(near) && near > 0)) {
    throw ConfigError(str_cat("near must be > 0 (got ", near, ")"));
  }
  if (near_plane == NearPlane::kFocal) {
    if (!(std::isfinite(far) && far > kFocalPlaneDepth)) {
      throw ConfigError(str_cat("far must be > ", kFocalPlaneDepth,
                                " m, the focal plane of near_plane focal (got far=", far, ")"));
    }
  } else if (!(std::isfinite(far) && far > near)) {
    throw ConfigError(str_cat("far must be > near (got far=", far, ", near=", near, ")"));
  }
  if (grid_u < 1) throw ConfigError(str_cat("grid_u must be >= 1 (got ", grid_u, ")"));
  if (grid_v < 1) throw ConfigError(str_cat("grid_v must be >= 1 (got ", grid_v, ")"));
  if (grid_depth < 2) {
    throw ConfigError(str_cat("grid_depth must be >= 2 (got ", grid_depth,
                              "; the depths include both near and far)"));
  }
}

OverlapSymmetry parse_overlap_symmetry(const std::string& text) {
  if (text == "none") return OverlapSymmetry::kNone;
  if (text == "mean") return OverlapSymmetry::kMean;
  if (text == "min") return OverlapSymmetry::kMin;
  throw ConfigError(str_cat("symmetric must be one of none, mean, min (got '", text, "')"));
}

std::string to_string(OverlapSymmetry symmetry) {
  switch (symmetry) {
    case OverlapSymmetry::kNone:
      return "none";
    case OverlapSymmetry::kMean:
      return "mean";
    case OverlapSymmetry::kMin:
      return "min";
  }
  return "none";
}

OverlapOptions OverlapOptions::indoor() { return OverlapOptions{}; }

OverlapOptions OverlapOptions::outdoor() {
  OverlapOptions options;
  options.frustum.near = 1.0;
  options.frustum.far = 50.0;
  return options;
}

void OverlapOptions::check() const {
  frustum.check();
  if (frustum.grid_v > 256) {
    throw ConfigError(str_cat("grid_v must be <= 256 (got ", frustum.grid_v, ")"));
  }
  if (!(max_rotation_deg > 0 && max_rotation_deg <= 180)) {
    throw ConfigError(str_cat("max_rotation_deg must be in (0, 180] (got ", max_rotation_deg, ")"));
  }
}

FrustumPlanes frustum_planes(const Camera& c, double near, double far) {
  FrustumPlanes planes;
  // u >= 0  <=>  fx x + cx z >= 0;  u <= W  <=>  (W - cx) z - fx x >= 0; same for v.
  Eigen::Matrix<double, 6, 3> n;
  n << 0, 0, 1,                   // near: z - near >= 0
      0, 0, -1,                   // far: far - z >= 0
      c.fx, 0, c.cx,              // left
      -c.fx, 0, c.width - c.cx,   // right
      0, c.fy, c.cy,              // top
      0, -c.fy, c.height - c.cy;  // bottom
  Eigen::Matrix<double, 6, 1> o;
  o << -near, far, 0, 0, 0, 0;
  for (int p = 0; p < 6; ++p) {
    const double length = n.row(p).norm();
    planes.normals.row(p) = n.row(p) / length;
    planes.offsets[p] = o[p] / length;
  }
  return planes;
}

namespace {

typedef double Vec4 __attribute__((vector_size(32)));
typedef long long Vec4i __attribute__((vector_size(32)));

inline Vec4 splat(double x) { return Vec4{x, x, x, x}; }
inline Vec4 clamp(Vec4 x, Vec4 low, Vec4 high) {
  x = x > low ? x : low;
  return x < high ? x : high;
}
// ceil / floor by truncation, exact for |x| < 2^52 (callers clamp first); plain arithmetic,
// where std::ceil would be a library call without SSE4.1.
inline Vec4 vec_ceil(Vec4 x) {
  const Vec4 t = __builtin_convertvector(__builtin_convertvector(x, Vec4i), Vec4);
  return t < x ? t + 1.0 : t;
}
inline Vec4 vec_floor(Vec4 x) {
  const Vec4 t = __builtin_convertvector(__builtin_convertvector(x, Vec4i), Vec4);
  return t > x ? t - 1.0 : t;
}

}  // namespace

std::vector<double> grid_depths(const FrustumOptions& options) {
  std::vector<double> depths(options.grid_depth);
  const double near = options.near_depth();
  const double far = options.far;
  const int last = options.grid_depth - 1;
  if (options.depth_spacing == DepthSpacing::kVolume) {
    const double near_cubed = near * near * near;
    const double step = (far * far * far - near_cubed) / last;
    for (int k = 0; k < last; ++k) depths[k] = std::cbrt(near_cubed + k * step);
  } else {
    const double step = (far - near) / last;
    for (int k = 0; k < last; ++k) depths[k] = near + k * step;
  }
  depths.front() = near;
  depths.back() = far;
  return depths;
}

std::vector<Eigen::Vector3d> frustum_grid(const Camera& camera, const FrustumOptions& options) {
  std::vector<Eigen::Vector3d> points;
  points.reserve(static_cast<size_t>(options.grid_u) * options.grid_v * options.grid_depth);
  for (double depth : grid_depths(options)) {
    for (int j = 0; j < options.grid_v; ++j) {
      const double v = (j + 0.5) * camera.height / options.grid_v;
      for (int i = 0; i < options.grid_u; ++i) {
        const double u = (i + 0.5) * camera.width / options.grid_u;
        points.push_back(camera.backproject(u, v, depth));
      }
    }
  }
  return points;
}

std::vector<Eigen::Vector3d> frustum_corners(const Camera& camera, double near, double far) {
  std::vector<Eigen::Vector3d> corners;
  for (double depth : {near, far}) {
    for (double v : {0.0, static_cast<double>(camera.height)}) {
      for (double u : {0.0, static_cast<double>(camera.width)}) {
        corners.push_back(camera.backproject(u, v, depth));
      }
    }
  }
  return corners;
}

FrustumOverlap::FrustumOverlap(const OverlapOptions& options)
    : options_(options), cos_half_limit_(std::cos(options.max_rotation_deg * kPi / 360.0)) {
  options_.check();
  for (double depth : grid_depths(options_.frustum)) inverse_depths_.push_back(1.0 / depth);
}

PreparedCamera FrustumOverlap::prepare(const Camera& camera, const Rigid3& world_from_cam) const {
  const FrustumOptions& f = options_.frustum;
  PreparedCamera p;
  const double near = f.near_depth();
  const FrustumPlanes planes = frustum_planes(camera, near, f.far);
  p.world_from_cam_rotation = world_from_cam.rotation_matrix();
  p.centre = world_from_cam.translation;
  p.rotation = world_from_cam.rotation;
  // Plane n . x_cam + o >= 0 with x_cam = R^T (x_world - c):  (R n) . x_world + (o - (R n) . c).
  p.world_normals = planes.normals * p.world_from_cam_rotation.transpose();
  p.world_offsets = planes.offsets - p.world_normals * p.centre;
  const Eigen::Vector3d centre_in_cam(0, 0, 0.5 * (near + f.far));
  double radius = 0.0;
  for (const Eigen::Vector3d& corner : frustum_corners(camera, near, f.far)) {
    radius = std::max(radius, (corner - centre_in_cam).norm());
  }
  p.sphere_centre = world_from_cam * centre_in_cam;
  p.sphere_radius = radius;
  p.ray_x0 = (0.5 * camera.width / f.grid_u - camera.cx) / camera.fx;
  p.ray_dx = camera.width / (static_cast<double>(f.grid_u) * camera.fx);
  p.ray_y0 = (0.5 * camera.height / f.grid_v - camera.cy) / camera.fy;
  p.ray_dy = camera.height / (static_cast<double>(f.grid_v) * camera.fy);
  return p;
}

bool FrustumOverlap::may_overlap(const PreparedCamera& a, const PreparedCamera& b) const {
  if (std::abs(a.rotation.dot(b.rotation)) < cos_half_limit_) return false;
  const double reach = a.sphere_radius + b.sphere_radius;
  return (a.sphere_centre - b.sphere_centre).squaredNorm() <= reach * reach;
}

int FrustumOverlap::count_inside(const PreparedCamera& a, const PreparedCamera& b,
                                 int at_least) const {
  // b's grid point (i, j, k) in world is c_b + d_k R_b (x_i, y_j, 1) with x_i = x0 + i dx,
  // y_j = y0 + j dy. a's plane p (world normal N_p, offset O_p) keeps it when
  //   d_k (m_p0 x_i + m_p1 y_j + m_p2) + beta_p >= -eps,  m_p = R_b^T N_p, beta_p = N_p.c_b + O_p.
  // For a fixed depth k and row j this is a bound on the column index i:
  //   i * (m_p0 dx) >= r_p / d_k - m_p2 - m_p1 y0 - m_p0 x0 - m_p1 dy j,  r_p = -eps - beta_p,
  // a lower bound when m_p0 > 0, an upper bound when m_p0 < 0, and a pass/fail test of the
  // whole row when m_p0 = 0. So every (k, j) row of the grid is clipped against the six planes
  // at once and its inside points counted, with no division in the inner loops.
  const Eigen::Matrix<double, 6, 3> m = a.world_normals * b.world_from_cam_rotation;
  const Eigen::Matrix<double, 6, 1> beta = a.world_normals * b.centre + a.world_offsets;
  const FrustumOptions& f = options_.frustum;
  const int nu = f.grid_u;
  const int nv = f.grid_v;
  constexpr double kIndexSlack = 1e-9;  // against rounding at exact boundary points
  constexpr double kParallel = 1e-12;   // |m_p0 dx| below this: the plane ignores i

  double r[6], e[6], inv_s[6], v[6], row_m1[6], row_m2[6];
  int lower[6], upper[6], level[6];
  int n_lower = 0, n_upper = 0, n_level = 0;
  for (int p = 0; p < 6; ++p) {
    r[p] = -kPlaneEpsilon - beta[p];
    const double s = m(p, 0) * b.ray_dx;
    if (std::abs(s) > kParallel) {
      inv_s[p] = 1.0 / s;
      e[p] = -(m(p, 2) + m(p, 1) * b.ray_y0 + m(p, 0) * b.ray_x0);
      v[p] = -m(p, 1) * b.ray_dy * inv_s[p];
      (s > 0 ? lower[n_lower++] : upper[n_upper++]) = p;
    } else {
      // m_p0 x_i is below kParallel * max|x| / dx: negligible against eps; test at x = x0.
      row_m1[p] = m(p, 1);
      row_m2[p] = m(p, 2) + m(p, 0) * b.ray_x0;
      level[n_level++] = p;
    }
  }

  // The rows j run in lanes of a 4-wide vector (GCC/Clang vector extensions: SSE2, AVX or
  // NEON code from the same source); lanes beyond nv are masked out when counting.
  const Vec4 lane_j = {0.0, 1.0, 2.0, 3.0};
  const int blocks = (nv + 3) / 4;
  const Vec4 zero = splat(0.0);
  const Vec4 last_column = splat(nu - 1.0);
  const Vec4 minus_one = splat(-1.0);
  const Vec4 columns = splat(static_cast<double>(nu));
  int count = 0;
  int remaining = grid_size();  // points not yet decided
  for (const double inv_depth : inverse_depths_) {
    if (count + remaining < at_least) return count;
    remaining -= nu * nv;
    double u[6];
    for (int p = 0; p < 6; ++p) u[p] = (r[p] * inv_depth + e[p]) * inv_s[p];
    for (int block = 0; block < blocks; ++block) {
      const Vec4 j = lane_j + static_cast<double>(4 * block);
      Vec4 lo = zero;
      Vec4 hi = last_column;
      for (int q = 0; q < n_lower; ++q) {
        const int p = lower[q];
        const Vec4 bound = u[p] + v[p] * j;
        lo = lo > bound ? lo : bound;
      }
      for (int q = 0; q < n_upper; ++q) {
        const int p = upper[q];
        const Vec4 bound = u[p] + v[p] * j;
        hi = hi < bound ? hi : bound;
      }
      for (int q = 0; q < n_level; ++q) {
        const int p = level[q];
        const Vec4 y = b.ray_y0 + b.ray_dy * j;
        const Vec4 value = row_m1[p] * y + row_m2[p];
        hi = value < r[p] * inv_depth ? minus_one : hi;
      }
      // Columns i with lo <= i <= hi; lo >= 0 and hi <= nu - 1 from the initial values.
      const Vec4 first = vec_ceil(clamp(lo - kIndexSlack, minus_one, columns));
      const Vec4 last = vec_floor(clamp(hi + kIndexSlack, minus_one, columns));
      const Vec4 valid = j < static_cast<double>(nv) ? last - first + 1.0 : zero;
      const Vec4 n = valid > zero ? valid : zero;
      count += static_cast<int>(n[0] + n[1] + n[2] + n[3]);
    }
  }
  return count;
}

double FrustumOverlap::directed(const PreparedCamera& a, const PreparedCamera& b,
                                int at_least) const {
  if (std::abs(a.rotation.dot(b.rotation)) < cos_half_limit_) return 0.0;
  return static_cast<double>(count_inside(a, b, at_least)) / grid_size();
}

double FrustumOverlap::score(const PreparedCamera& a, const PreparedCamera& b) const {
  const double ab = directed(a, b);
  switch (options_.symmetry) {
    case OverlapSymmetry::kNone:
      return ab;
    case OverlapSymmetry::kMean:
      return 0.5 * (ab + directed(b, a));
    case OverlapSymmetry::kMin:
      return ab > 0 ? std::min(ab, directed(b, a)) : 0.0;
  }
  return ab;
}

double overlap_pointwise(const Camera& camera_a, const Rigid3& world_from_a, const Camera& camera_b,
                         const Rigid3& world_from_b, const OverlapOptions& options) {
  auto directed = [&](const Camera& ca, const Rigid3& wa, const Camera& cb, const Rigid3& wb) {
    if (angular_distance_deg(wa, wb) > options.max_rotation_deg) return 0.0;
    const FrustumPlanes planes =
        frustum_planes(ca, options.frustum.near_depth(), options.frustum.far);
    const Rigid3 a_from_b = wa.inverse() * wb;
    const std::vector<Eigen::Vector3d> grid = frustum_grid(cb, options.frustum);
    int inside = 0;
    for (const Eigen::Vector3d& point_in_b : grid) inside += planes.contains(a_from_b * point_in_b);
    return static_cast<double>(inside) / grid.size();
  };
  const double ab = directed(camera_a, world_from_a, camera_b, world_from_b);
  switch (options.symmetry) {
    case OverlapSymmetry::kNone:
      return ab;
    case OverlapSymmetry::kMean:
      return 0.5 * (ab + directed(camera_b, world_from_b, camera_a, world_from_a));
    case OverlapSymmetry::kMin:
      return std::min(ab, directed(camera_b, world_from_b, camera_a, world_from_a));
  }
  return ab;
}

}  // namespace rpr
