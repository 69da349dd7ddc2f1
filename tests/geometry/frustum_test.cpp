#include "geometry/frustum.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>

#include "test_util.h"
#include "util/error.h"

namespace rpr {
namespace {

using test::random_pose;

// An independent implementation of SPEC section 4, written from the text and not from
// frustum.cpp: grid points at pixel-cell centres and evenly spaced depths, and "inside a" decided
// by projecting into a's image (0 <= u <= W, 0 <= v <= H) and checking near <= z <= far.
int independent_count(const Camera& ca, const Rigid3& world_from_a, const Camera& cb,
                      const Rigid3& world_from_b, double near, double far, int nu, int nv,
                      const std::vector<double>& depths) {
  const Eigen::Matrix3d ra = world_from_a.rotation_matrix();
  const Eigen::Matrix3d rb = world_from_b.rotation_matrix();
  int count = 0;
  for (const double d : depths) {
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

std::vector<double> even_depths(double near, double far, int nd) {
  std::vector<double> depths;
  depths.reserve(static_cast<size_t>(nd));
  for (int k = 0; k < nd; ++k) depths.push_back(near + (far - near) * k / (nd - 1));
  return depths;
}

// The frustum's volume between z = near and z = depth by Simpson's rule on its cross-section
// area A(z) = (W z / fx) (H z / fy), exact for this quadratic (the prismatoid formula).
double slice_volume(const Camera& c, double near, double depth) {
  auto area = [&](double z) { return (c.width * z / c.fx) * (c.height * z / c.fy); };
  return (depth - near) / 6.0 * (area(near) + 4.0 * area(0.5 * (near + depth)) + area(depth));
}

// Volume spacing from its definition: d_k is where the frustum's volume from the near plane
// reaches k / (nd - 1) of the whole, found by bisection.
std::vector<double> equal_volume_depths(const Camera& c, double near, double far, int nd) {
  const double total = slice_volume(c, near, far);
  std::vector<double> depths;
  for (int k = 0; k < nd; ++k) {
    const double target = total * k / (nd - 1);
    double lo = near;
    double hi = far;
    for (int iteration = 0; iteration < 200; ++iteration) {
      const double mid = 0.5 * (lo + hi);
      (slice_volume(c, near, mid) < target ? lo : hi) = mid;
    }
    depths.push_back(0.5 * (lo + hi));
  }
  return depths;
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

TEST(FrustumGrid, VolumeSpacingPutsEqualFrustumVolumeBetweenDepths) {
  const Camera camera{600, 580, 300, 250, 620, 500};
  FrustumOptions f;
  f.near = 0.3;
  f.far = 7.5;
  f.grid_depth = 9;
  f.depth_spacing = DepthSpacing::kVolume;
  const std::vector<double> depths = grid_depths(f);
  const std::vector<double> expected = equal_volume_depths(camera, f.near, f.far, f.grid_depth);
  ASSERT_EQ(depths.size(), expected.size());
  for (size_t k = 0; k < depths.size(); ++k) EXPECT_NEAR(depths[k], expected[k], 1e-9) << k;
  EXPECT_EQ(depths.front(), 0.3);
  EXPECT_EQ(depths.back(), 7.5);
  // More points far away: the gaps between consecutive depths shrink.
  for (size_t k = 2; k < depths.size(); ++k) {
    EXPECT_LT(depths[k] - depths[k - 1], depths[k - 1] - depths[k - 2]) << k;
  }
  // The grid's points sit at those depths, slice by slice.
  f.grid_u = 3;
  f.grid_v = 2;
  const auto grid = frustum_grid(camera, f);
  ASSERT_EQ(grid.size(), 54u);
  for (int k = 0; k < 9; ++k) EXPECT_NEAR(grid[6 * k + 5].z(), expected[k], 1e-9) << k;
  // Depth spacing (the default) is even.
  f.depth_spacing = DepthSpacing::kDepth;
  const std::vector<double> even = grid_depths(f);
  for (int k = 0; k < 9; ++k) EXPECT_NEAR(even[k], 0.3 + 0.9 * k, 1e-12) << k;
}

TEST(FrustumGrid, FocalNearPlaneIsOneMetre) {
  const Camera camera = Camera::cambridge_default();
  FrustumOptions f;
  f.near = 0.1;  // unused with near_plane focal
  f.far = 10;
  f.grid_depth = 4;
  f.near_plane = NearPlane::kFocal;
  EXPECT_EQ(f.near_depth(), 1.0);
  const std::vector<double> depths = grid_depths(f);
  EXPECT_EQ(depths.front(), 1.0);
  EXPECT_NEAR(depths[1], 4.0, 1e-12);
  EXPECT_EQ(depths.back(), 10.0);
  // The grid's nearest points are K^-1 (u, v, 1): normalised image coordinates.
  const auto grid = frustum_grid(camera, f);
  EXPECT_NEAR(grid[0].x(), (0.5 * camera.width / f.grid_u - camera.cx) / camera.fx, 1e-15);
  EXPECT_EQ(grid[0].z(), 1.0);
  // Points between 0.1 m and 1 m are outside: the near plane moved to z = 1.
  OverlapOptions options;
  options.frustum = f;
  const FrustumOverlap overlap(options);
  const Rigid3 a;
  const Rigid3 b(Eigen::Quaterniond::Identity(), Eigen::Vector3d(0, 0, -0.5));
  // b sits 0.5 m behind a: b's slice at z_b = 1 is at z_a = 0.5, in front of a's near plane.
  const int inside = overlap.count_inside(overlap.prepare(camera, a), overlap.prepare(camera, b));
  EXPECT_EQ(inside, independent_count(camera, a, camera, b, 1.0, 10.0, f.grid_u, f.grid_v,
                                      even_depths(1.0, 10.0, 4)));
  EXPECT_LT(inside, overlap.grid_size());
  f.far = 1.0;  // not beyond the focal plane
  EXPECT_THROW(f.check(), ConfigError);
  EXPECT_THROW(parse_near_plane("lens"), ConfigError);
  EXPECT_THROW(parse_depth_spacing("log"), ConfigError);
  EXPECT_EQ(parse_near_plane(to_string(NearPlane::kFocal)), NearPlane::kFocal);
  EXPECT_EQ(parse_depth_spacing(to_string(DepthSpacing::kVolume)), DepthSpacing::kVolume);
}

TEST(FrustumOverlap, VariantsMatchIndependentImplementation) {
  const Camera camera = Camera::seven_scenes_color();
  const Camera other{600, 580, 300, 250, 620, 500};
  for (const DepthSpacing spacing : {DepthSpacing::kDepth, DepthSpacing::kVolume}) {
    for (const NearPlane near_plane : {NearPlane::kDistance, NearPlane::kFocal}) {
      OverlapOptions options = OverlapOptions::indoor();
      options.frustum.far = 4.0;
      options.frustum.depth_spacing = spacing;
      options.frustum.near_plane = near_plane;
      options.max_rotation_deg = 45;
      const FrustumOverlap overlap(options);
      const double near = near_plane == NearPlane::kFocal ? 1.0 : options.frustum.near;
      int partial = 0;
      for (int i = 0; i < 150; ++i) {
        const Rigid3 a = random_pose(1.0);
        const Eigen::Vector3d axis = Eigen::Vector3d::Random().normalized();
        const double angle = std::uniform_real_distribution<double>(0, 0.9)(test::rng());
        const Rigid3 b = a * Rigid3(Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis)),
                                    1.5 * Eigen::Vector3d::Random());
        const Camera& cb = i % 2 ? camera : other;
        const std::vector<double> depths =
            spacing == DepthSpacing::kVolume
                ? equal_volume_depths(cb, near, options.frustum.far, options.frustum.grid_depth)
                : even_depths(near, options.frustum.far, options.frustum.grid_depth);
        const int expected =
            independent_count(camera, a, cb, b, near, options.frustum.far, options.frustum.grid_u,
                              options.frustum.grid_v, depths);
        const int fast = overlap.count_inside(overlap.prepare(camera, a), overlap.prepare(cb, b));
        ASSERT_EQ(fast, expected) << to_string(spacing) << " " << to_string(near_plane) << " " << i;
        // The rotation limit and the symmetric variants hold with every grid.
        const bool within_limit = angular_distance_deg(a, b) <= options.max_rotation_deg;
        const double ab = within_limit ? static_cast<double>(expected) / overlap.grid_size() : 0;
        EXPECT_DOUBLE_EQ(overlap.score(overlap.prepare(camera, a), overlap.prepare(cb, b)), ab);
        EXPECT_DOUBLE_EQ(overlap_pointwise(camera, a, cb, b, options), ab);
        OverlapOptions mean = options;
        mean.symmetry = OverlapSymmetry::kMean;
        const std::vector<double> depths_a =
            spacing == DepthSpacing::kVolume
                ? equal_volume_depths(camera, near, options.frustum.far, options.frustum.grid_depth)
                : even_depths(near, options.frustum.far, options.frustum.grid_depth);
        const int expected_ba =
            independent_count(cb, b, camera, a, near, options.frustum.far, options.frustum.grid_u,
                              options.frustum.grid_v, depths_a);
        const double ba = within_limit ? static_cast<double>(expected_ba) / overlap.grid_size() : 0;
        const FrustumOverlap mean_overlap(mean);
        EXPECT_DOUBLE_EQ(
            mean_overlap.score(mean_overlap.prepare(camera, a), mean_overlap.prepare(cb, b)),
            0.5 * (ab + ba));
        // Culling never drops a pair that overlaps.
        if (expected > 0 && within_limit) {
          EXPECT_TRUE(overlap.may_overlap(overlap.prepare(camera, a), overlap.prepare(cb, b)));
        }
        partial += expected > 0 && expected < overlap.grid_size();
      }
      EXPECT_GT(partial, 40) << to_string(spacing) << " " << to_string(near_plane);
    }
  }
}

// numpy, from the definition, for the volume spacing and the focal near plane together: the grid
// of b at cube-root depths from z = 1 m, tested by projection into a's image.
TEST(FrustumOverlap, VolumeSpacingAndFocalPlaneMatchNumpy) {
  if (std::system("/usr/bin/python3 -c 'import numpy' 2>/dev/null") != 0) {
    GTEST_SKIP() << "python3-numpy not available";
  }
  OverlapOptions options = OverlapOptions::outdoor();
  options.frustum.far = 12.0;
  options.frustum.depth_spacing = DepthSpacing::kVolume;
  options.frustum.near_plane = NearPlane::kFocal;
  options.max_rotation_deg = 180;
  const FrustumOverlap overlap(options);
  const Camera camera = Camera::cambridge_default();
  test::TempDir dir;
  std::ofstream poses(dir.file("poses.txt"));
  poses.precision(17);
  std::vector<int> fast;
  for (int i = 0; i < 60; ++i) {
    const Rigid3 a = random_pose(3.0);
    const Eigen::Vector3d axis = Eigen::Vector3d::Random().normalized();
    const double angle = std::uniform_real_distribution<double>(0, 0.6)(test::rng());
    const Rigid3 b = a * Rigid3(Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis)),
                                4.0 * Eigen::Vector3d::Random());
    for (const Rigid3* pose : {&a, &b}) {
      const Eigen::Matrix3d r = pose->rotation_matrix();
      for (int e = 0; e < 9; ++e) poses << r(e / 3, e % 3) << ' ';
      poses << pose->translation.transpose() << '\n';
    }
    fast.push_back(overlap.count_inside(overlap.prepare(camera, a), overlap.prepare(camera, b)));
  }
  poses.close();
  test::write_file(dir.file("check.py"),
                   "import sys, numpy as np\n"
                   "W, H, f, cx, cy = 852, 480, 744.375, 426.0, 240.0\n"
                   "n, far, nu, nv, nd = 1.0, 12.0, 16, 12, 16\n"
                   "P = np.loadtxt(sys.argv[1]).reshape(-1, 2, 12)\n"
                   "d = np.cbrt(np.linspace(n**3, far**3, nd))\n"
                   "u = (np.arange(nu) + 0.5) * W / nu\n"
                   "v = (np.arange(nv) + 0.5) * H / nv\n"
                   "D, V, U = np.meshgrid(d, v, u, indexing='ij')\n"
                   "grid = np.stack([(U - cx) / f * D, (V - cy) / f * D, D], -1).reshape(-1, 3)\n"
                   "for pa, pb in P:\n"
                   "  Ra, ta, Rb, tb = pa[:9].reshape(3, 3), pa[9:], pb[:9].reshape(3, 3), pb[9:]\n"
                   "  x = (grid @ Rb.T + tb - ta) @ Ra\n"
                   "  z = x[:, 2]\n"
                   "  with np.errstate(divide='ignore', invalid='ignore'):\n"
                   "    pu, pv = f * x[:, 0] / z + cx, f * x[:, 1] / z + cy\n"
                   "  e = 1e-7\n"
                   "  ok = (z >= n - 1e-9) & (z <= far + 1e-9) & (pu >= -e) & (pu <= W + e) "
                   "& (pv >= -e) & (pv <= H + e)\n"
                   "  print(int(ok.sum()))\n");
  const std::string out = dir.file("out.txt");
  ASSERT_EQ(std::system(("/usr/bin/python3 " + dir.file("check.py") + " " + dir.file("poses.txt") +
                         " > " + out)
                            .c_str()),
            0);
  std::ifstream in(out);
  int partial = 0;
  for (size_t i = 0; i < fast.size(); ++i) {
    int expected = -1;
    in >> expected;
    EXPECT_EQ(fast[i], expected) << "pair " << i;
    partial += expected > 0 && expected < overlap.grid_size();
  }
  EXPECT_GT(partial, 10);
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
    const int expected = independent_count(
        camera, a, cb, b, options.frustum.near, options.frustum.far, options.frustum.grid_u,
        options.frustum.grid_v,
        even_depths(options.frustum.near, options.frustum.far, options.frustum.grid_depth));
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

TEST(FrustumOverlap, CountStopsEarlyOnlyBelowWhatIsAskedFor) {
  // count_inside(a, b, at_least): the exact count whenever it reaches at_least, and a number
  // below at_least (not necessarily the count) otherwise.
  const OverlapOptions options = OverlapOptions::indoor();
  const FrustumOverlap overlap(options);
  const Camera camera = Camera::seven_scenes_color();
  int stopped = 0;
  for (int i = 0; i < 500; ++i) {
    const PreparedCamera a = overlap.prepare(camera, random_pose(1.5));
    const PreparedCamera b = overlap.prepare(camera, random_pose(1.5));
    const int exact = overlap.count_inside(a, b);
    for (const int at_least : {1, exact, exact + 1, overlap.grid_size() / 2, overlap.grid_size()}) {
      const int count = overlap.count_inside(a, b, at_least);
      if (exact >= at_least) {
        EXPECT_EQ(count, exact) << "at_least " << at_least;
      } else {
        EXPECT_LT(count, at_least) << "exact " << exact;
        stopped += count < exact ? 1 : 0;
      }
    }
  }
  EXPECT_GT(stopped, 0);  // the early stop happened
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
