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
