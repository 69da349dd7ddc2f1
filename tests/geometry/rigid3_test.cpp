#include "geometry/rigid3.h"

#include <gtest/gtest.h>

#include <cmath>

#include "test_util.h"
#include "util/error.h"

namespace rpr {
namespace {

using test::PoseNear;
using test::random_pose;

TEST(Rigid3, InverseComposesToIdentity) {
  for (int i = 0; i < 100; ++i) {
    const Rigid3 t = random_pose();
    EXPECT_THAT(t * t.inverse(), PoseNear(Rigid3(), 1e-9, 1e-12));
    EXPECT_THAT(t.inverse() * t, PoseNear(Rigid3(), 1e-9, 1e-12));
  }
}

TEST(Rigid3, CompositionMatchesMatrixProduct) {
  for (int i = 0; i < 100; ++i) {
    const Rigid3 c_from_b = random_pose();
    const Rigid3 b_from_a = random_pose();
    const Eigen::Matrix4d product = c_from_b.matrix() * b_from_a.matrix();
    EXPECT_LT(((c_from_b * b_from_a).matrix() - product).cwiseAbs().maxCoeff(), 1e-12);
    const Eigen::Vector3d x = Eigen::Vector3d::Random();
    const Eigen::Vector4d xh = product * x.homogeneous();
    EXPECT_LT(((c_from_b * (b_from_a * x)) - xh.head<3>()).norm(), 1e-12);
  }
}

TEST(Rigid3, ActsAsBFromA) {
  // x_in_b = R x_in_a + t with R a 90 deg rotation about z.
  const Rigid3 b_from_a = Rigid3::from_wxyz(std::sqrt(0.5), 0, 0, std::sqrt(0.5), {1, 2, 3});
  const Eigen::Vector3d x_in_b = b_from_a * Eigen::Vector3d(1, 0, 0);
  EXPECT_NEAR(x_in_b.x(), 1.0, 1e-12);
  EXPECT_NEAR(x_in_b.y(), 3.0, 1e-12);
  EXPECT_NEAR(x_in_b.z(), 3.0, 1e-12);
}

TEST(Rigid3, QuaternionSignIsCanonicalAndIrrelevant) {
  const Rigid3 positive = Rigid3::from_wxyz(0.5, 0.5, 0.5, 0.5, {0, 0, 0});
  const Rigid3 negative = Rigid3::from_wxyz(-0.5, -0.5, -0.5, -0.5, {0, 0, 0});
  EXPECT_LT((positive.rotation_matrix() - negative.rotation_matrix()).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_GE(negative.quaternion_wxyz()[0], 0.0);
  EXPECT_LT((negative.quaternion_wxyz() - positive.quaternion_wxyz()).norm(), 1e-15);
  EXPECT_NEAR(angular_distance_deg(positive, negative), 0.0, 1e-6);
}

TEST(Rigid3, FromWxyzNormalises) {
  const Rigid3 t = Rigid3::from_wxyz(2, 0, 0, 0, {0, 0, 0});
  EXPECT_NEAR(t.rotation.norm(), 1.0, 1e-15);
  EXPECT_THROW(Rigid3::from_wxyz(0, 0, 0, 0, {0, 0, 0}), InputError);
}

TEST(Rigid3, MatrixRoundTripAndReorthonormalisation) {
  for (int i = 0; i < 20; ++i) {
    const Rigid3 t = random_pose();
    EXPECT_THAT(Rigid3::from_matrix(t.matrix()), PoseNear(t, 1e-9, 1e-12));
    // A slightly non-orthonormal matrix (as in the 7-Scenes files) is cleaned up by SVD.
    Eigen::Matrix4d noisy = t.matrix();
    noisy.block<3, 3>(0, 0) += 1e-3 * Eigen::Matrix3d::Random();
    const Rigid3 cleaned = Rigid3::from_matrix(noisy);
    const Eigen::Matrix3d r = cleaned.rotation_matrix();
    EXPECT_LT((r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_THAT(cleaned, PoseNear(t, 0.5, 1e-12));
  }
}

TEST(Rigid3, RejectsMatrixFarFromRotationWithDeviation) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m(0, 0) = 1.5;
  try {
    Rigid3::from_matrix(m, 0.02, "pose.txt");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("pose.txt"), std::string::npos) << message;
    EXPECT_NE(message.find("1.25"), std::string::npos) << message;  // max |R^T R - I|
  }
  Eigen::Matrix4d reflection = Eigen::Matrix4d::Identity();
  reflection(2, 2) = -1;
  EXPECT_THROW(Rigid3::from_matrix(reflection), InputError);
  Eigen::Matrix4d bad_row = Eigen::Matrix4d::Identity();
  bad_row(3, 0) = 1;
  EXPECT_THROW(Rigid3::from_matrix(bad_row), InputError);
  Eigen::Matrix4d nan = Eigen::Matrix4d::Identity();
  nan(1, 3) = NAN;
  EXPECT_THROW(Rigid3::from_matrix(nan), InputError);
}

TEST(Rigid3, AngularDistanceOfKnownRotation) {
  const double angle = 37.0 * M_PI / 180.0;
  const Rigid3 a = random_pose();
  const Rigid3 delta(
      Eigen::Quaterniond(Eigen::AngleAxisd(angle, Eigen::Vector3d(1, 2, 3).normalized())),
      Eigen::Vector3d::Zero());
  EXPECT_NEAR(angular_distance_deg(a, a * delta), 37.0, 1e-9);
  EXPECT_NEAR(
      rotation_angle_deg(Eigen::Quaterniond(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()))),
      180.0, 1e-9);
}

TEST(Rigid3, EulerAnglesHandWorked) {
  // A pure 30 deg rotation about z is yaw 30.
  const Eigen::Matrix3d rz =
      Eigen::AngleAxisd(M_PI / 6, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d e = euler_angles_deg(rz);
  EXPECT_NEAR(e[0], 0.0, 1e-9);
  EXPECT_NEAR(e[1], 0.0, 1e-9);
  EXPECT_NEAR(e[2], 30.0, 1e-9);
  // Rx(10) then Ry(20) then Rz(30), composed by hand from elementary matrices.
  const double r = 10 * M_PI / 180, p = 20 * M_PI / 180, y = 30 * M_PI / 180;
  Eigen::Matrix3d rx, ry, rzz;
  rx << 1, 0, 0, 0, std::cos(r), -std::sin(r), 0, std::sin(r), std::cos(r);
  ry << std::cos(p), 0, std::sin(p), 0, 1, 0, -std::sin(p), 0, std::cos(p);
  rzz << std::cos(y), -std::sin(y), 0, std::sin(y), std::cos(y), 0, 0, 0, 1;
  const Eigen::Vector3d rpy = euler_angles_deg(rzz * ry * rx);
  EXPECT_NEAR(rpy[0], 10.0, 1e-9);
  EXPECT_NEAR(rpy[1], 20.0, 1e-9);
  EXPECT_NEAR(rpy[2], 30.0, 1e-9);
}

TEST(Rigid3, EulerRoundTrip) {
  for (int i = 0; i < 100; ++i) {
    const Eigen::Matrix3d rot = random_pose().rotation_matrix();
    const Eigen::Matrix3d back = rotation_from_euler_deg(euler_angles_deg(rot));
    EXPECT_LT((back - rot).cwiseAbs().maxCoeff(), 1e-9);
  }
}

TEST(Rigid3, RelativePoseLabelConvention) {
  // SPEC 2: anchor_from_query has rotation R_a^T R_q and translation R_a^T (c_q - c_a).
  for (int i = 0; i < 50; ++i) {
    const Rigid3 world_from_anchor = random_pose();
    const Rigid3 world_from_query = random_pose();
    const Rigid3 label = relative_pose(world_from_anchor, world_from_query);
    const Eigen::Matrix3d ra = world_from_anchor.rotation_matrix();
    const Eigen::Matrix3d rq = world_from_query.rotation_matrix();
    EXPECT_LT((label.rotation_matrix() - ra.transpose() * rq).cwiseAbs().maxCoeff(), 1e-12);
    const Eigen::Vector3d expected =
        ra.transpose() * (world_from_query.translation - world_from_anchor.translation);
    EXPECT_LT((label.translation - expected).norm(), 1e-12);
    EXPECT_NEAR(label.translation.norm(),
                (world_from_query.translation - world_from_anchor.translation).norm(), 1e-12);
    // Relocalization composes back the query pose.
    EXPECT_THAT(world_from_anchor * label, PoseNear(world_from_query, 1e-9, 1e-12));
  }
}

}  // namespace
}  // namespace rpr
