#pragma once
// Mathematical constants, one home each (M_PI is POSIX, not C++17, and was spelt four ways).

namespace rpr {

// pi to double precision (std::numbers::pi in C++20).
inline constexpr double kPi = 3.14159265358979323846;
// Degrees per radian and radians per degree: angle_deg = angle_rad * kDegreesPerRadian.
inline constexpr double kDegreesPerRadian = 180.0 / kPi;
inline constexpr double kRadiansPerDegree = kPi / 180.0;

}  // namespace rpr
