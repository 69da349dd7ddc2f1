#include "geometry/camera.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "util/error.h"

namespace rpr {
namespace {

// The message of the ConfigError that check() throws, "" when it does not throw.
std::string problem(const Camera& camera) {
  try {
    camera.check();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(Camera, CheckThrowsNamingTheFieldAndValue) {
  EXPECT_EQ(problem(Camera::seven_scenes_color()), "");
  EXPECT_EQ(problem(Camera::cambridge_default()), "");
  Camera c;
  c.fx = -1;
  EXPECT_NE(problem(c).find("fx must be > 0 (got -1)"), std::string::npos) << problem(c);
  c = Camera();
  c.fy = NAN;
  EXPECT_NE(problem(c).find("fy must be > 0"), std::string::npos) << problem(c);
  c = Camera();
  c.cx = INFINITY;
  EXPECT_NE(problem(c).find("cx must be finite"), std::string::npos) << problem(c);
  c = Camera();
  c.height = 0;
  EXPECT_NE(problem(c).find("height must be > 0 (got 0)"), std::string::npos) << problem(c);
}

TEST(Camera, ScaledToMovesEveryIntrinsicWithTheImage) {
  const Camera full = Camera::seven_scenes_color();  // 525, 525, 320, 240 at 640 x 480
  const Camera small = full.scaled_to(96, 72);       // 0.15 in both directions
  EXPECT_DOUBLE_EQ(small.fx, 78.75);
  EXPECT_DOUBLE_EQ(small.fy, 78.75);
  EXPECT_DOUBLE_EQ(small.cx, 48.0);
  EXPECT_DOUBLE_EQ(small.cy, 36.0);
  EXPECT_EQ(small.width, 96);
  EXPECT_EQ(small.height, 72);
  // A point projects to the same relative image position at both sizes.
  const Eigen::Vector3d point(0.3, -0.2, 2.0);
  const Eigen::Vector2d a = full.project(point);
  const Eigen::Vector2d b = small.project(point);
  EXPECT_NEAR(a.x() / 640, b.x() / 96, 1e-12);
  EXPECT_NEAR(a.y() / 480, b.y() / 72, 1e-12);
  // Anisotropic: only u-quantities follow the width.
  const Camera wide = full.scaled_to(1280, 480);
  EXPECT_DOUBLE_EQ(wide.fx, 1050.0);
  EXPECT_DOUBLE_EQ(wide.fy, 525.0);
  EXPECT_DOUBLE_EQ(wide.cx, 640.0);
  EXPECT_DOUBLE_EQ(wide.cy, 240.0);
}

TEST(Camera, ProjectInvertsBackproject) {
  const Camera c = Camera::seven_scenes_color();
  const Eigen::Vector3d p = c.backproject(100.5, 400.25, 2.5);
  const Eigen::Vector2d uv = c.project(p);
  EXPECT_NEAR(uv.x(), 100.5, 1e-12);
  EXPECT_NEAR(uv.y(), 400.25, 1e-12);
  EXPECT_DOUBLE_EQ(p.z(), 2.5);
}

}  // namespace
}  // namespace rpr
