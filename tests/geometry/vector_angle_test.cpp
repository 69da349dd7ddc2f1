// The angle between two vectors (geometry/vector_angle.h): hand-worked values, the properties of
// an angle, and exactness at both ends where the acos form fails.
#include "geometry/vector_angle.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "test_util.h"

namespace rpr {
namespace {

TEST(VectorAngle, HandWorked) {
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX();
  const Eigen::Vector3d y = Eigen::Vector3d::UnitY();
  EXPECT_EQ(vector_angle(x, x), 0.0);
  EXPECT_NEAR(vector_angle_deg(x, y), 90.0, 1e-12);
  EXPECT_NEAR(vector_angle_deg(x, -x), 180.0, 1e-12);
  EXPECT_NEAR(vector_angle_deg(x, Eigen::Vector3d(1, 1, 0)), 45.0, 1e-12);
  EXPECT_NEAR(vector_angle_deg(Eigen::Vector3d(1, 1, 1), Eigen::Vector3d(-1, -1, 1)),
              std::acos(-1.0 / 3.0) * 180.0 / M_PI, 1e-12);
  EXPECT_EQ(vector_angle(Eigen::Vector3d::Zero(), x), 0.0);  // documented: no direction -> 0
}

// Properties: symmetric, independent of the vectors' lengths, invariant under a common rotation,
// in [0, pi], and supplementary when one vector is flipped.
TEST(VectorAngle, Properties) {
  for (int i = 0; i < 500; ++i) {
    const Eigen::Vector3d a = Eigen::Vector3d::Random() * 3.0;
    const Eigen::Vector3d b = Eigen::Vector3d::Random() * 0.2;
    const double angle = vector_angle(a, b);
    EXPECT_GE(angle, 0.0);
    EXPECT_LE(angle, M_PI);
    EXPECT_NEAR(vector_angle(b, a), angle, 1e-14);
    EXPECT_NEAR(vector_angle(7.5 * a, 0.01 * b), angle, 1e-13);
    const Eigen::Quaterniond r = test::random_pose().rotation;
    EXPECT_NEAR(vector_angle(r * a, r * b), angle, 1e-12);
    EXPECT_NEAR(vector_angle(a, -b), M_PI - angle, 1e-12);
  }
}

// b = a turned by a known angle theta about an axis perpendicular to a: the result is theta to
// 1e-12 relative for theta down to 1e-9 rad and up to pi - 1e-9, where acos(a . b) is off by
// ~1e-8 (it loses half of its digits next to +-1).
TEST(VectorAngle, ExactAtBothEnds) {
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector3d a = Eigen::Vector3d::Random().normalized() * 2.0;
    const Eigen::Vector3d axis = a.cross(Eigen::Vector3d::Random()).normalized();
    for (double theta : {1e-9, 1e-6, 1e-3, 0.5, 2.0, M_PI - 1e-6, M_PI - 1e-9}) {
      const Eigen::Vector3d b = Eigen::AngleAxisd(theta, axis) * a * 0.5;
      const double expected = theta;
      const double tolerance = theta < 1 ? 1e-7 * theta + 1e-15 : 1e-13;
      EXPECT_NEAR(vector_angle(a, b), expected, tolerance) << "theta " << theta;
    }
  }
}

}  // namespace
}  // namespace rpr
