#pragma once
// Rigid transforms, named b_from_a: x_in_b = R * x_in_a + t (SPEC section 2).
// Rotations are unit Hamilton quaternions; wherever a quaternion crosses the API as numbers
// its order is (w, x, y, z). A camera pose is world_from_cam (camera-to-world).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>

#include "geometry/rotation.h"

namespace rpr {

struct Rigid3 {
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();  // unit quaternion
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();

  Rigid3() = default;
  Rigid3(const Eigen::Quaterniond& rotation, const Eigen::Vector3d& translation);

  // From a (w, x, y, z) quaternion (normalised here; a zero quaternion throws) and translation.
  static Rigid3 from_wxyz(double w, double x, double y, double z, const Eigen::Vector3d& t);

  // From a 4x4 homogeneous matrix. The 3x3 block is re-orthonormalised by SVD (the nearest
  // rotation in the Frobenius norm). Throws InputError when the block is not close to a
  // rotation: max |M^T M - I| > tolerance, det <= 0, the last row is not (0 0 0 1), or any
  // entry is NaN/Inf. The message gives the deviation. `where` prefixes the message.
  static Rigid3 from_matrix(const Eigen::Matrix4d& matrix, double tolerance = 0.02,
                            const std::string& where = "");

  Eigen::Matrix3d rotation_matrix() const { return rotation.toRotationMatrix(); }
  Eigen::Matrix4d matrix() const;

  // Quaternion as (w, x, y, z) with the canonical sign w >= 0.
  Eigen::Vector4d quaternion_wxyz() const;

  Rigid3 inverse() const;
  // Composition: (c_from_b * b_from_a) = c_from_a.
  Rigid3 operator*(const Rigid3& b_from_a) const;
  // Applies the transform to a point: x_in_b = R x_in_a + t.
  Eigen::Vector3d operator*(const Eigen::Vector3d& point_in_a) const;
};

// rotation_distance_deg (geometry/rotation.h) of the two transforms' rotations: the angle of
// R_a^T R_b in degrees, [0, 180].
double angular_distance_deg(const Rigid3& a, const Rigid3& b);

// The pair label of SPEC section 2: anchor_from_query = inverse(world_from_anchor) *
// world_from_query.
Rigid3 relative_pose(const Rigid3& world_from_anchor, const Rigid3& world_from_query);

}  // namespace rpr
