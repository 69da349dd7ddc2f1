#include "geometry/frustum.h"

#include <gtest/gtest.h>

#include <cmath>

#include "test_util.h"
#include "util/error.h"

namespace rpr {
namespace {

using test::random_pose;

// An independent implementation of SPEC section 4, written from the text and not from
// frustum.cpp: grid points at pixel-cell centres and evenly spaced depths, and "inside a" decided
// by projecting into a's image (0 <= u <= W, 0 <= v <= H) and checking near <= z <= far.
int independent_count(const Camera& ca, const Rigid3& world_from_a, const Camera& cb,
                      const Rigid3& world_from_b, double near, double far, int nu, int nv, int nd) {
  const Eigen::Matrix3d ra = world_from_a.rotation_matrix();
  const Eigen::Matrix3d rb = world_from_b.rotation_matrix();
  int count = 0;
  for (int k = 0; k < nd; ++k) {
    const double d = near + (far - near) * k / (nd - 1);
    for (int j = 0; j < nv; ++j) {
      for (int i = 0; i < nu; ++i) {
        const double u = (i + 0.5) * cb.width / nu;
        const double v = (j + 0.5) * cb.height / nv;
        const Eigen::Vector3d in_b((u - cb.cx) / cb.fx * d, (v - cb.cy) / cb.fy * d, d);
        const Eigen::Vector3d in_world = rb * in_b + world_from_b.translation;
        const Eigen::Vector3d in_a = ra.transpose() * (in_world - world_from_a.translation);
        const double z = in_a.z();
        if (z < near - 1e-9 || z > far + 1e-9) continue;
        const double pu = ca.fx * in_a.x() / z + ca.cx;
        const double pv = ca.fy * in_a.y() / z + ca.cy;
        if (pu >= -1e-7 && pu <= ca.width + 1e-7 && pv >= -1e-7 && pv <= ca.height + 1e-7) ++count;
      }
    }
  }
  return count;
}

double fast_overlap(const OverlapOptions& options, const Camera& ca, const Rigid3& wa,
                    const Camera& cb, const Rigid3& wb) {
  const FrustumOverlap overlap(options);
  return overlap.score(overlap.prepare(ca, wa), overlap.prepare(cb, wb));
}

TEST(FrustumOptions, RejectsOutOfRange) {
  FrustumOptions f;
  f.near = 0;
  EXPECT_THROW(f.check(), ConfigError);
  f = FrustumOptions();
  f.far = f.near;
  EXPECT_THROW(f.check(), ConfigError);
  f = FrustumOptions();
  f.grid_u = 0;
  EXPECT_THROW(f.check(), ConfigError);
  f = FrustumOptions();
  f.grid_depth = 1;
  EXPECT_THROW(f.check(), ConfigError);
  OverlapOptions o;
  o.max_rotation_deg = 0;
  EXPECT_THROW(o.check(), ConfigError);
  o.max_rotation_deg = 180.5;
  EXPECT_THROW(o.check(), ConfigError);
  o.max_rotation_deg = 180;
  EXPECT_NO_THROW(o.check());
}

TEST(FrustumPlanes, ContainsMatchesProjection) {
  const Camera camera = Camera::seven_scenes_color();
  const FrustumPlanes planes = frustum_planes(camera, 0.5, 4.0);
  std::uniform_real_distribution<double> uniform(-5, 5);
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector3d p(uniform(test::rng()), uniform(test::rng()), uniform(test::rng()));
    bool inside = p.z() >= 0.5 && p.z() <= 4.0;
    if (inside) {
      const Eigen::Vector2d uv = camera.project(p);
      inside = uv.x() >= 0 && uv.x() <= 640 && uv.y() >= 0 && uv.y() <= 480;
    }
    EXPECT_EQ(planes.contains(p), inside) << p.transpose();
  }
}

TEST(FrustumGrid, PlacementIsCellCentresAndInclusiveDepths) {
  Camera camera{100, 100, 50, 40, 100, 80};
  FrustumOptions f;
  f.near = 1;
  f.far = 2;
  f.grid_u = 2;
  f.grid_v = 2;
  f.grid_depth = 3;
  const auto grid = frustum_grid(camera, f);
  ASSERT_EQ(grid.size(), 12u);
  // First point: u = 25, v = 20 at depth 1 -> ((25 - 50) / 100, (20 - 40) / 100, 1).
  EXPECT_NEAR(grid[0].x(), -0.25, 1e-15);
  EXPECT_NEAR(grid[0].y(), -0.2, 1e-15);
  EXPECT_NEAR(grid[0].z(), 1.0, 1e-15);
  EXPECT_NEAR(grid[4].z(), 1.5, 1e-15);
  EXPECT_NEAR(grid[11].z(), 2.0, 1e-15);
  // Last point: u = 75, v = 60 at depth 2.
  EXPECT_NEAR(grid[11].x(), 0.5, 1e-15);
  EXPECT_NEAR(grid[11].y(), 0.4, 1e-15);
}

TEST(FrustumOverlap, HandWorkedTranslatedCamera) {
  // 90 deg field of view (W = H = 2, f = 1, c = 1), near 1, far 3, grid 2 x 2 x 3. b is a moved
  // 1 m along +x. b's points x = (-0.5 d or 0.5 d), d in {1, 2, 3}; in a they sit at x + 1 and
  // are inside when |x + 1| <= d: for -0.5 d always, for +0.5 d when d >= 2. So 2 rows x (3 + 2)
  // = 10 of 12 points.
  const Camera camera{1, 1, 1, 1, 2, 2};
  OverlapOptions options;
  options.frustum = FrustumOptions{1.0, 3.0, 2, 2, 3};
  const Rigid3 a;
  const Rigid3 b(Eigen::Quaterniond::Identity(), Eigen::Vector3d(1, 0, 0));
  EXPECT_DOUBLE_EQ(fast_overlap(options, camera, a, camera, b), 10.0 / 12.0);
  EXPECT_DOUBLE_EQ(overlap_pointwise(camera, a, camera, b, options), 10.0 / 12.0);
  // Moved 1 m forward along z: b's depths 1, 2, 3 become 2, 3, 4; d = 3 leaves a's far plane,
  // and at each remaining depth all four rays are inside (|0.5 d| <= d + 1). 8 of 12.
  const Rigid3 forward(Eigen::Quaterniond::Identity(), Eigen::Vector3d(0, 0, 1));
  EXPECT_DOUBLE_EQ(fast_overlap(options, camera, a, camera, forward), 8.0 / 12.0);
}

TEST(FrustumOverlap, SelfOverlapIsOne) {
  const OverlapOptions options = OverlapOptions::indoor();
  for (int i = 0; i < 50; ++i) {
    const Rigid3 pose = random_pose(10.0);
    EXPECT_DOUBLE_EQ(fast_overlap(options, Camera::seven_scenes_color(), pose,
                                  Camera::seven_scenes_color(), pose),
                     1.0);
  }
}

TEST(FrustumOverlap, MatchesIndependentImplementationValueForValue) {
  OverlapOptions options = OverlapOptions::indoor();
  options.max_rotation_deg = 180;
  const FrustumOverlap overlap(options);
  const Camera camera = Camera::seven_scenes_color();
  const Camera other{600, 580, 300, 250, 620, 500};
  int nonzero = 0;
  for (int i = 0; i < 400; ++i) {
    // Nearby cameras looking roughly the same way, so that most pairs overlap partially.
    const Rigid3 a = random_pose(1.0);
    const Eigen::Vector3d axis = Eigen::Vector3d::Random().normalized();
    const double angle = std::uniform_real_distribution<double>(0, 0.8)(test::rng());
    const Rigid3 b =
        a * Rigid3(Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis)), Eigen::Vector3d::Random());
    const Camera& cb = i % 2 ? camera : other;
    const int expected = independent_count(camera, a, cb, b, options.frustum.near,
                                           options.frustum.far, options.frustum.grid_u,
                                           options.frustum.grid_v, options.frustum.grid_depth);
    const int fast = overlap.count_inside(overlap.prepare(camera, a), overlap.prepare(cb, b));
    ASSERT_EQ(fast, expected) << "pair " << i;
    EXPECT_DOUBLE_EQ(overlap_pointwise(camera, a, cb, b, options),
                     static_cast<double>(expected) / overlap.grid_size());
    nonzero += expected > 0 && expected < overlap.grid_size();
  }
  EXPECT_GT(nonzero, 200);  // the comparison covered partial overlaps, not only 0 and 1
}

TEST(FrustumOverlap, InRangeAndInvariantUnderRigidMotionOfBoth) {
  const OverlapOptions options = OverlapOptions::indoor();
  const Camera camera = Camera::seven_scenes_color();
  for (int i = 0; i < 200; ++i) {
    const Rigid3 a = random_pose(1.0);
    const Rigid3 b =
        a *
        Rigid3(Eigen::Quaterniond(Eigen::AngleAxisd(0.4, Eigen::Vector3d::Random().normalized())),
               0.7 * Eigen::Vector3d::Random());
    const Rigid3 motion = random_pose(20.0);
    const double before = fast_overlap(options, camera, a, camera, b);
    const double after = fast_overlap(options, camera, motion * a, camera, motion * b);
    EXPECT_GE(before, 0.0);
    EXPECT_LE(before, 1.0);
    EXPECT_DOUBLE_EQ(before, after);
  }
}

TEST(FrustumOverlap, DecreasesAsCameraMovesAwayAlongViewingAxis) {
  const OverlapOptions options = OverlapOptions::indoor();
  const Camera camera = Camera::seven_scenes_color();
  for (int trial = 0; trial < 20; ++trial) {
    const Rigid3 a = random_pose(1.0);
    double previous = 1.0;
    double previous_forward = 1.0;
    for (double step = 0.0; step <= 4.0; step += 0.25) {
      // b is a moved along a's viewing axis; the share of b's frustum that a sees shrinks.
      const Rigid3 b = a * Rigid3(Eigen::Quaterniond::Identity(), Eigen::Vector3d(0, 0, step));
      const double score = fast_overlap(options, camera, a, camera, b);
      EXPECT_LE(score, previous) << "step " << step;
      previous = score;
      // And a moved backwards: b's frustum sees less of a's.
      const double backwards = fast_overlap(options, camera, b, camera, a);
      EXPECT_LE(backwards, previous_forward) << "step " << step;
      previous_forward = backwards;
    }
    EXPECT_EQ(previous, 0.0);  // 4 m ahead, beyond far = 3 m
  }
}

TEST(FrustumOverlap, RotationLimit) {
  OverlapOptions options = OverlapOptions::indoor();
  options.max_rotation_deg = 30;
  const Camera camera = Camera::seven_scenes_color();
  const Rigid3 a;
  auto rotated = [](double deg) {
    return Rigid3(Eigen::Quaterniond(Eigen::AngleAxisd(deg * M_PI / 180, Eigen::Vector3d::UnitY())),
                  Eigen::Vector3d::Zero());
  };
  EXPECT_GT(fast_overlap(options, camera, a, camera, rotated(29)), 0.0);
  EXPECT_EQ(fast_overlap(options, camera, a, camera, rotated(31)), 0.0);
  EXPECT_EQ(overlap_pointwise(camera, a, camera, rotated(31), options), 0.0);
  const FrustumOverlap overlap(options);
  EXPECT_FALSE(
      overlap.may_overlap(overlap.prepare(camera, a), overlap.prepare(camera, rotated(31))));
}

TEST(FrustumOverlap, SymmetricVariants) {
  OverlapOptions options = OverlapOptions::indoor();
  const Camera camera = Camera::seven_scenes_color();
  const Rigid3 a;
  const Rigid3 b(Eigen::Quaterniond::Identity(), Eigen::Vector3d(0, 0, 1.0));
  const double ab = fast_overlap(options, camera, a, camera, b);
  const double ba = fast_overlap(options, camera, b, camera, a);
  ASSERT_NE(ab, ba);  // not symmetric
  options.symmetry = OverlapSymmetry::kMean;
  EXPECT_DOUBLE_EQ(fast_overlap(options, camera, a, camera, b), 0.5 * (ab + ba));
  EXPECT_DOUBLE_EQ(overlap_pointwise(camera, a, camera, b, options), 0.5 * (ab + ba));
  options.symmetry = OverlapSymmetry::kMin;
  EXPECT_DOUBLE_EQ(fast_overlap(options, camera, a, camera, b), std::min(ab, ba));
  EXPECT_THROW(parse_overlap_symmetry("max"), ConfigError);
}

TEST(FrustumOverlap, CullingNeverDropsOverlappingPairs) {
  const OverlapOptions options = OverlapOptions::indoor();
  const FrustumOverlap overlap(options);
  const Camera camera = Camera::seven_scenes_color();
  for (int i = 0; i < 2000; ++i) {
    const PreparedCamera a = overlap.prepare(camera, random_pose(4.0));
    const PreparedCamera b = overlap.prepare(camera, random_pose(4.0));
    if (!overlap.may_overlap(a, b)) {
      EXPECT_EQ(overlap.directed(a, b), 0.0);
    }
  }
}

}  // namespace
}  // namespace rpr
