#include "geometry/rotation.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "geometry/vector_angle.h"
#include "util/constants.h"
#include "util/error.h"

namespace rpr {

double rotation_angle_deg(const Eigen::Quaterniond& rotation) {
  // atan2 is scale-free, so no normalisation is needed.
  return 2.0 * std::atan2(rotation.vec().norm(), std::abs(rotation.w())) * kDegreesPerRadian;
}

double rotation_distance_deg(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  // Unit quaternions at angle phi on the 3-sphere (cos phi = |<a, b>|) are rotations theta =
  // 2 phi apart; |a - b| = 2 sin(phi / 2) and |a + b| = 2 cos(phi / 2) once b is flipped into
  // a's hemisphere. No product is formed, so identical rotations give exactly 0.
  const Eigen::Vector4d u = a.coeffs().normalized();
  Eigen::Vector4d v = b.coeffs().normalized();
  if (u.dot(v) < 0) v = -v;
  return 4.0 * std::atan2((u - v).norm(), (u + v).norm()) * kDegreesPerRadian;
}

Eigen::Quaterniond chordal_mean(const std::vector<Eigen::Quaterniond>& rotations) {
  if (rotations.empty()) throw InputError("chordal mean of an empty set of rotations");
  Eigen::Matrix4d scatter = Eigen::Matrix4d::Zero();
  for (const Eigen::Quaterniond& r : rotations) {
    const Eigen::Quaterniond q = r.normalized();
    const Eigen::Vector4d v(q.w(), q.x(), q.y(), q.z());
    scatter += v * v.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> solver(scatter);
  Eigen::Vector4d top = solver.eigenvectors().col(3);  // eigenvalues ascending
  if (top[0] < 0) top = -top;
  return Eigen::Quaterniond(top[0], top[1], top[2], top[3]).normalized();
}

Eigen::Vector3d euler_angles_deg(const Eigen::Matrix3d& r) {
  // R = Rz(yaw) Ry(pitch) Rx(roll): r20 = -sin(pitch), r21 = cos(pitch) sin(roll), ...
  const double pitch = std::asin(std::clamp(-r(2, 0), -1.0, 1.0));
  double roll = 0.0;
  double yaw = 0.0;
  if (std::abs(r(2, 0)) < 1.0 - 1e-12) {
    roll = std::atan2(r(2, 1), r(2, 2));
    yaw = std::atan2(r(1, 0), r(0, 0));
  } else {
    // Gimbal lock: only roll - yaw (or roll + yaw) is defined; put it all in roll.
    roll = std::atan2(-r(1, 2), r(1, 1));
  }
  return Eigen::Vector3d(roll, pitch, yaw) * kDegreesPerRadian;
}

Eigen::Matrix3d rotation_from_euler_deg(const Eigen::Vector3d& rpy) {
  const Eigen::Vector3d rad = rpy * kRadiansPerDegree;
  return (Eigen::AngleAxisd(rad[2], Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(rad[1], Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rad[0], Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

double vector_angle(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

double vector_angle_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return vector_angle(a, b) * 180.0 / kPi;  // as rpr score computed it before (same bits)
}

}  // namespace rpr
