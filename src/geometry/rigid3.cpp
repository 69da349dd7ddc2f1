#include "geometry/rigid3.h"

#include <Eigen/SVD>
#include <cmath>

#include "util/error.h"

namespace rpr {

Rigid3::Rigid3(const Eigen::Quaterniond& rotation, const Eigen::Vector3d& translation)
    : rotation(rotation.normalized()), translation(translation) {}

Rigid3 Rigid3::from_wxyz(double w, double x, double y, double z, const Eigen::Vector3d& t) {
  const double norm = std::sqrt(w * w + x * x + y * y + z * z);
  if (!(norm > 1e-12) || !std::isfinite(norm)) {
    throw InputError(str_cat("quaternion (", w, ", ", x, ", ", y, ", ", z,
                             ") cannot be normalised (expected a finite non-zero quaternion)"));
  }
  return Rigid3(Eigen::Quaterniond(w / norm, x / norm, y / norm, z / norm), t);
}

Rigid3 Rigid3::from_matrix(const Eigen::Matrix4d& matrix, double tolerance,
                           const std::string& where) {
  const std::string prefix = where.empty() ? "" : where + ": ";
  if (!matrix.allFinite()) {
    throw InputError(prefix + "pose matrix contains NaN or Inf (expected finite values)");
  }
  const Eigen::RowVector4d last_row = matrix.row(3);
  const double row_deviation = (last_row - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff();
  if (row_deviation > tolerance) {
    throw InputError(
        str_cat(prefix, "pose matrix last row is (", last_row, "), expected (0 0 0 1)"));
  }
  const Eigen::Matrix3d m = matrix.block<3, 3>(0, 0);
  const double orthogonality =
      (m.transpose() * m - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  const double det = m.determinant();
  if (orthogonality > tolerance || det <= 0) {
    throw InputError(
        str_cat(prefix, "pose matrix is not close to a rotation: max |R^T R - I| = ", orthogonality,
                ", det = ", det, " (expected deviation <= ", tolerance, " and det > 0)"));
  }
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d r = svd.matrixU() * svd.matrixV().transpose();
  if (r.determinant() < 0) {
    Eigen::Matrix3d u = svd.matrixU();
    u.col(2) *= -1;
    r = u * svd.matrixV().transpose();
  }
  return Rigid3(Eigen::Quaterniond(r), matrix.block<3, 1>(0, 3));
}

Eigen::Matrix4d Rigid3::matrix() const {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<3, 3>(0, 0) = rotation_matrix();
  m.block<3, 1>(0, 3) = translation;
  return m;
}

Eigen::Vector4d Rigid3::quaternion_wxyz() const {
  Eigen::Vector4d q(rotation.w(), rotation.x(), rotation.y(), rotation.z());
  if (q[0] < 0) q = -q;
  return q;
}

Rigid3 Rigid3::inverse() const {
  const Eigen::Quaterniond inv = rotation.conjugate();
  return Rigid3(inv, -(inv * translation));
}

Rigid3 Rigid3::operator*(const Rigid3& b_from_a) const {
  return Rigid3(rotation * b_from_a.rotation, rotation * b_from_a.translation + translation);
}

Eigen::Vector3d Rigid3::operator*(const Eigen::Vector3d& point_in_a) const {
  return rotation * point_in_a + translation;
}

double angular_distance_deg(const Rigid3& a, const Rigid3& b) {
  return rotation_distance_deg(a.rotation, b.rotation);
}

Rigid3 relative_pose(const Rigid3& world_from_anchor, const Rigid3& world_from_query) {
  return world_from_anchor.inverse() * world_from_query;
}

}  // namespace rpr
