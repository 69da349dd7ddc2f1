#pragma once
// Rotation formulas, in one place (SPEC sections 2 and 6). Quaternions are unit Hamilton
// quaternions; where one crosses the API as numbers its order is (w, x, y, z), and q and -q are
// the same rotation.
//
//   rotation_angle_deg(q)        = 2 atan2(|v|, |w|) for q = (w, v): the angle of the rotation,
//                                  in [0, 180]. Equal to acos((trace(R) - 1) / 2) and to
//                                  2 acos(|w|), but stable near 0 and near 180 degrees, where
//                                  both acos forms lose half their digits.
//   rotation_distance_deg(a, b)  = rotation_angle_deg(a^-1 b): the geodesic distance, i.e. the
//                                  angle of R_a^T R_b (symmetric; in [0, 180]), computed as
//                                  4 atan2(|a - b|, |a + b|) with b in a's hemisphere: stable
//                                  at both ends and exactly 0 for equal rotations.
//   chordal_mean(q_1 .. q_n)     = argmin_R sum_i ||R - R_i||_F^2: the eigenvector of
//                                  M = sum_i q_i q_i^T with the largest eigenvalue (Markley et
//                                  al. 2007, "Averaging Quaternions"); independent of the sign
//                                  and order of the q_i; the result has w >= 0.
//   euler_angles_deg(R)          = (roll, pitch, yaw) with R = Rz(yaw) Ry(pitch) Rx(roll)
//                                  (extrinsic x-y-z, scipy's as_euler("xyz")).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

namespace rpr {

// Angle of a rotation in degrees, in [0, 180]; `rotation` need not be normalised (not zero).
double rotation_angle_deg(const Eigen::Quaterniond& rotation);

// Geodesic distance between two rotations in degrees, in [0, 180].
double rotation_distance_deg(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b);

// Chordal L2 mean of rotations (each normalised first; signs irrelevant), w >= 0. Throws
// InputError for an empty set.
Eigen::Quaterniond chordal_mean(const std::vector<Eigen::Quaterniond>& rotations);

// Euler angles in degrees (roll, pitch, yaw) with R = Rz(yaw) * Ry(pitch) * Rx(roll).
// roll, yaw in (-180, 180], pitch in [-90, 90]; at gimbal lock the whole angle goes to roll.
Eigen::Vector3d euler_angles_deg(const Eigen::Matrix3d& rotation);
// Inverse of euler_angles_deg.
Eigen::Matrix3d rotation_from_euler_deg(const Eigen::Vector3d& roll_pitch_yaw_deg);

}  // namespace rpr
