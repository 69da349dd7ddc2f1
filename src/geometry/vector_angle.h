#pragma once
// The angle between two vectors, in one place (the rotation formulas are in geometry/rotation.h).
//
//   vector_angle(a, b) = atan2(|a x b|, a . b)  in radians, in [0, pi]
//
// Equal to acos(a . b / (|a| |b|)), but stable at both ends: near 0 and near pi the acos form
// loses half its digits (acos(1 - e) ~ sqrt(2 e)), and it needs the clamp to [-1, 1] that
// rounding makes necessary. Neither vector needs to be normalised; the result scales with
// neither. For a zero vector the result is 0 (atan2(0, 0)): callers that must tell "no
// direction" apart check the norms first.

#include <Eigen/Core>

namespace rpr {

// Radians in [0, pi].
double vector_angle(const Eigen::Vector3d& a, const Eigen::Vector3d& b);
// Degrees in [0, 180].
double vector_angle_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b);

}  // namespace rpr
