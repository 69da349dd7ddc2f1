#pragma once
// Camera frusta and the frustum-overlap score of SPEC section 4.
//
// Type a (planes): the truncated pyramid between z = near and z = far bounded by the image
// borders u = 0, u = width, v = 0, v = height. A point is inside when it lies on the inner side
// of all six planes, boundaries included, with a tolerance of kPlaneEpsilon metres (so that
// overlap(x, x) = 1 survives rounding).
//
// Type b (grid), exact placement:
//   u_i = (i + 0.5) * width  / grid_u,  i = 0 .. grid_u - 1   (pixel-cell centres)
//   v_j = (j + 0.5) * height / grid_v,  j = 0 .. grid_v - 1
//   d_k, k = 0 .. grid_depth - 1, from n = near_depth() to f = far, both ends included:
//     depth spacing (uniform in depth):   d_k = n + k (f - n) / (grid_depth - 1)
//     volume spacing (uniform in volume): d_k = cbrt(n^3 + k (f^3 - n^3) / (grid_depth - 1))
//   point_in_cam(i, j, k) = d_k * ((u_i - cx) / fx, (v_j - cy) / fy, 1)
// i.e. d_k is the z coordinate (depth along the optical axis), not the distance along the ray.
// The frustum's volume between n and z is (z^3 - n^3) W H / (3 fx fy), so volume spacing puts
// the same frustum volume between consecutive depths: the grid's points are spread evenly over
// the frustum's volume (more of them far away) instead of evenly over its depth.
//
// The near plane is z = near (near_plane distance), or the focal plane (near_plane focal): the
// plane z = 1 of the normalised camera coordinates K^-1 (u, v, 1), where the paper's type-b grid
// starts ("from the focal plane up to the maximum viewable distance"). Poses are in metres, so
// the focal plane is z = kFocalPlaneDepth = 1 m for every camera, whatever its focal length in
// pixels; `near` is not used then.
//
// overlap(a, b) = (number of b's grid points, mapped to world by world_from_b, inside a's
// type-a frustum) / (grid_u * grid_v * grid_depth), and 0 when the relative rotation angle of
// the two cameras exceeds max_rotation_deg. For the pair (anchor, query) the score is
// overlap(anchor, query): the fraction of the query's frustum that the anchor sees.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "geometry/camera.h"
#include "geometry/rigid3.h"

namespace rpr {

inline constexpr double kPlaneEpsilon = 1e-9;
// The focal plane z = 1 of normalised camera coordinates, in metres (near_plane focal).
inline constexpr double kFocalPlaneDepth = 1.0;

// How the grid's depths are spaced between the near and the far plane (see above).
enum class DepthSpacing { kDepth, kVolume };
// Where the near plane is: z = near, or the focal plane z = kFocalPlaneDepth.
enum class NearPlane { kDistance, kFocal };

// "depth" / "volume", "distance" / "focal"; throw ConfigError otherwise.
DepthSpacing parse_depth_spacing(const std::string& text);
std::string to_string(DepthSpacing spacing);
NearPlane parse_near_plane(const std::string& text);
std::string to_string(NearPlane near_plane);

struct FrustumOptions {
  double near = 0.1;    // near distance n in metres (z in the camera frame), > 0
  double far = 3.0;     // far distance f in metres, > the near plane's depth
  int grid_u = 16;      // grid cells across the image width (nu), >= 1
  int grid_v = 12;      // grid cells across the image height (nv), >= 1
  int grid_depth = 16;  // depths in [near, far], both ends included (nd), >= 2
  DepthSpacing depth_spacing = DepthSpacing::kDepth;  // depths uniform in depth or in volume
  NearPlane near_plane = NearPlane::kDistance;        // near plane at z = near or z = 1 m

  // The near plane's depth: `near`, or kFocalPlaneDepth for near_plane focal.
  double near_depth() const { return near_plane == NearPlane::kFocal ? kFocalPlaneDepth : near; }

  // Throws ConfigError naming the field (e.g. "far must be > near (got far=1, near=2)").
  void check() const;
  bool operator==(const FrustumOptions& o) const {
    return near == o.near && far == o.far && grid_u == o.grid_u && grid_v == o.grid_v &&
           grid_depth == o.grid_depth && depth_spacing == o.depth_spacing &&
           near_plane == o.near_plane;
  }
};

// The grid's depths d_0 < ... < d_{grid_depth - 1} (d_0 = near_depth(), the last = far).
std::vector<double> grid_depths(const FrustumOptions& options);

enum class OverlapSymmetry { kNone, kMean, kMin };

// Parses "none" / "mean" / "min"; throws ConfigError otherwise.
OverlapSymmetry parse_overlap_symmetry(const std::string& text);
std::string to_string(OverlapSymmetry symmetry);

struct OverlapOptions {
  FrustumOptions frustum;
  double max_rotation_deg = 60.0;  // pairs with a larger relative rotation score 0; (0, 180]
  OverlapSymmetry symmetry = OverlapSymmetry::kNone;  // none: overlap(a, b); mean/min of both

  // Per-dataset defaults (documented in docs/pairs.md):
  // indoor (7-Scenes, synthetic): near 0.1 m, far 3 m, grid 16x12x16, rotation limit 60 deg.
  static OverlapOptions indoor();
  // outdoor (Cambridge): near 1 m, far 50 m, grid 16x12x16, rotation limit 60 deg.
  static OverlapOptions outdoor();

  void check() const;
};

// Type a: the six planes of a camera's frustum in the camera frame, as unit normals n and
// offsets o with n . x + o >= 0 inside. Rows: near, far, left, right, top, bottom. `near` is
// the near plane's depth (FrustumOptions::near_depth()).
struct FrustumPlanes {
  Eigen::Matrix<double, 6, 3> normals;
  Eigen::Matrix<double, 6, 1> offsets;

  bool contains(const Eigen::Vector3d& point, double epsilon = kPlaneEpsilon) const {
    return ((normals * point + offsets).array() >= -epsilon).all();
  }
};

FrustumPlanes frustum_planes(const Camera& camera, double near, double far);

// Type b: the grid points in the camera frame, ordered k-major, then j, then i.
std::vector<Eigen::Vector3d> frustum_grid(const Camera& camera, const FrustumOptions& options);

// The eight corners of the type-a frustum in the camera frame.
std::vector<Eigen::Vector3d> frustum_corners(const Camera& camera, double near, double far);

// A camera prepared for repeated overlap scoring: world-frame planes, its grid's rays and a
// bounding sphere of the frustum (for culling).
struct PreparedCamera {
  Eigen::Matrix<double, 6, 3> world_normals;  // planes in the world frame
  Eigen::Matrix<double, 6, 1> world_offsets;
  Eigen::Matrix3d world_from_cam_rotation;
  Eigen::Vector3d centre;         // camera centre in world
  Eigen::Quaterniond rotation;    // world_from_cam rotation
  Eigen::Vector3d sphere_centre;  // bounding sphere of the frustum, in world
  double sphere_radius = 0.0;
  double ray_x0 = 0.0;  // (u_0 - cx) / fx: the first grid column; x_i = ray_x0 + i ray_dx
  double ray_dx = 0.0;
  double ray_y0 = 0.0;  // (v_0 - cy) / fy: the first grid row; y_j = ray_y0 + j ray_dy
  double ray_dy = 0.0;
};

// Frustum overlap with the vectorised grid test: each grid line (fixed depth k and row j) is
// clipped against a's six planes to an interval of columns, whose points are counted at once.
// Equal, point for point, to testing every grid point (see overlap_pointwise).
class FrustumOverlap {
 public:
  explicit FrustumOverlap(const OverlapOptions& options);

  const OverlapOptions& options() const { return options_; }

  PreparedCamera prepare(const Camera& camera, const Rigid3& world_from_cam) const;

  // True unless the pair certainly scores 0: rotation beyond the limit, or bounding spheres
  // apart. Cheap; mining calls it before score().
  bool may_overlap(const PreparedCamera& a, const PreparedCamera& b) const;

  // The directed score overlap(a, b) (fraction of b's grid inside a), rotation limit included.
  // With at_least > 0 the count may stop early (count_inside): a score below
  // at_least / grid_size() then says only that.
  double directed(const PreparedCamera& a, const PreparedCamera& b, int at_least = 0) const;
  // The configured score: directed, or the mean / min of both directions.
  double score(const PreparedCamera& a, const PreparedCamera& b) const;

  // Number of b's grid points inside a (no rotation limit); the integer behind directed().
  // With at_least > 0 the count stops early (after a depth of the grid) once it can no longer
  // reach at_least: a result below at_least then says only that (it is not the exact count).
  int count_inside(const PreparedCamera& a, const PreparedCamera& b, int at_least = 0) const;

  int grid_size() const {
    return options_.frustum.grid_u * options_.frustum.grid_v * options_.frustum.grid_depth;
  }

 private:
  OverlapOptions options_;
  double cos_half_limit_;
  std::vector<double> inverse_depths_;  // 1 / d_k of grid_depths(options_.frustum)
};

// Reference implementation: every grid point of b tested against a's planes one by one
// (slow; for tests and for checking the vectorised path).
double overlap_pointwise(const Camera& camera_a, const Rigid3& world_from_a, const Camera& camera_b,
                         const Rigid3& world_from_b, const OverlapOptions& options);

}  // namespace rpr
