#include "geometry/rotation.h"

#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <cmath>

#include "test_util.h"
#include "util/error.h"

namespace rpr {
namespace {

Eigen::Quaterniond axis_angle_deg(double degrees, const Eigen::Vector3d& axis) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(degrees * M_PI / 180.0, axis.normalized()));
}

// Independent formula: acos((trace(R) - 1) / 2) in long double, good away from 0 and 180 deg.
double angle_from_trace_deg(const Eigen::Quaterniond& q) {
  const Eigen::Matrix3d r = q.normalized().toRotationMatrix();
  const long double c = (static_cast<long double>(r.trace()) - 1.0L) / 2.0L;
  return static_cast<double>(std::acos(std::clamp(c, -1.0L, 1.0L)) * 180.0L / M_PI);
}

TEST(Rotation, AngleHandWorked) {
  EXPECT_DOUBLE_EQ(rotation_angle_deg(Eigen::Quaterniond::Identity()), 0.0);
  // (cos 45, sin 45, 0, 0) is 90 deg about x; the scale of the quaternion does not matter.
  EXPECT_NEAR(rotation_angle_deg(Eigen::Quaterniond(1, 1, 0, 0)), 90.0, 1e-12);
  EXPECT_NEAR(rotation_angle_deg(Eigen::Quaterniond(3, 3, 0, 0)), 90.0, 1e-12);
  // (0, 0, 0, 1) is 180 deg about z; q and -q give the same angle.
  EXPECT_NEAR(rotation_angle_deg(Eigen::Quaterniond(0, 0, 0, 1)), 180.0, 1e-12);
  EXPECT_NEAR(rotation_angle_deg(Eigen::Quaterniond(-0.5, 0.5, 0.5, 0.5)), 120.0, 1e-12);
  EXPECT_NEAR(rotation_angle_deg(Eigen::Quaterniond(0.5, 0.5, 0.5, 0.5)), 120.0, 1e-12);
}

TEST(Rotation, AngleAgreesWithTraceFormula) {
  for (int i = 0; i < 200; ++i) {
    const Eigen::Quaterniond q = test::random_pose().rotation;
    const double angle = rotation_angle_deg(q);
    if (angle < 1.0 || angle > 179.0) continue;  // where the trace form is accurate
    EXPECT_NEAR(angle, angle_from_trace_deg(q), 1e-9);
  }
}

TEST(Rotation, AngleIsAccurateNearZeroAndNear180) {
  // 2 acos(w) in double returns 0 for anything below ~1e-6 deg (w rounds to 1) and loses
  // half its digits near 180; the atan2 form keeps them.
  for (const double degrees : {1e-9, 1e-7, 1e-5, 1e-3}) {
    const Eigen::Quaterniond q = axis_angle_deg(degrees, Eigen::Vector3d(1, -2, 0.5));
    EXPECT_NEAR(rotation_angle_deg(q), degrees, degrees * 1e-9) << degrees;
  }
  for (const double gap : {1e-7, 1e-5, 1e-3}) {
    const Eigen::Quaterniond q = axis_angle_deg(180.0 - gap, Eigen::Vector3d(0.3, 1, -1));
    EXPECT_NEAR(rotation_angle_deg(q), 180.0 - gap, 1e-9) << gap;
  }
}

TEST(Rotation, DistanceIsGeodesicAndSymmetric) {
  for (int i = 0; i < 100; ++i) {
    const Eigen::Quaterniond a = test::random_pose().rotation;
    const Eigen::Vector3d axis = Eigen::Vector3d::Random();
    const double degrees = 0.5 + 179.0 * (i / 100.0);
    const Eigen::Quaterniond b = a * axis_angle_deg(degrees, axis);
    EXPECT_NEAR(rotation_distance_deg(a, b), degrees, 1e-8);
    EXPECT_NEAR(rotation_distance_deg(b, a), degrees, 1e-8);
    // Sign of either quaternion is irrelevant.
    const Eigen::Quaterniond minus_b(-b.w(), -b.x(), -b.y(), -b.z());
    EXPECT_NEAR(rotation_distance_deg(a, minus_b), degrees, 1e-8);
  }
  const Eigen::Quaterniond q = axis_angle_deg(33, Eigen::Vector3d::UnitY());
  EXPECT_NEAR(rotation_distance_deg(q, q), 0.0, 1e-12);
}

// Independent chordal L2 mean: the rotation nearest (Frobenius) to the mean rotation matrix.
Eigen::Quaterniond mean_by_svd(const std::vector<Eigen::Quaterniond>& rotations) {
  Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
  for (const Eigen::Quaterniond& q : rotations) sum += q.normalized().toRotationMatrix();
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(sum, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  d(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1 : 1;
  return Eigen::Quaterniond(svd.matrixU() * d * svd.matrixV().transpose());
}

TEST(Rotation, ChordalMeanHandWorked) {
  // +-30 deg about z average to the identity; +10 and +50 deg to +30 deg.
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  EXPECT_NEAR(rotation_angle_deg(chordal_mean({axis_angle_deg(30, z), axis_angle_deg(-30, z)})),
              0.0, 1e-9);
  EXPECT_NEAR(rotation_distance_deg(chordal_mean({axis_angle_deg(10, z), axis_angle_deg(50, z)}),
                                    axis_angle_deg(30, z)),
              0.0, 1e-9);
  // One rotation is its own mean, returned with w >= 0 whatever sign it came with.
  const Eigen::Quaterniond q(-0.5, 0.5, -0.5, 0.5);
  const Eigen::Quaterniond m = chordal_mean({q});
  EXPECT_GE(m.w(), 0.0);
  EXPECT_NEAR(rotation_distance_deg(m, q), 0.0, 1e-9);
  EXPECT_THROW(chordal_mean({}), InputError);
}

TEST(Rotation, ChordalMeanEqualsFrobeniusProjectionAndIgnoresSigns) {
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Quaterniond centre = test::random_pose().rotation;
    std::vector<Eigen::Quaterniond> rotations;
    std::vector<Eigen::Quaterniond> flipped;
    for (int i = 0; i < 30; ++i) {
      const Eigen::Quaterniond q =
          centre * axis_angle_deg(40.0 * (i % 7) / 7.0, Eigen::Vector3d::Random());
      rotations.push_back(q);
      flipped.push_back(i % 2 ? Eigen::Quaterniond(-q.w(), -q.x(), -q.y(), -q.z()) : q);
    }
    const Eigen::Quaterniond mean = chordal_mean(rotations);
    EXPECT_NEAR(rotation_distance_deg(mean, mean_by_svd(rotations)), 0.0, 1e-7);
    EXPECT_NEAR(rotation_distance_deg(mean, chordal_mean(flipped)), 0.0, 1e-9);
    EXPECT_GE(mean.w(), 0.0);
  }
}

}  // namespace
}  // namespace rpr
