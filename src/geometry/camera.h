#pragma once
// Pinhole camera intrinsics with image size, OpenCV convention (SPEC section 2): x right,
// y down, z forward; pixel (u, v) = (fx x / z + cx, fy y / z + cy). The image spans
// u in [0, width], v in [0, height] (pixel edges; pixel centres are at integer + 0.5).

#include <Eigen/Core>
#include <string>

namespace rpr {

struct Camera {
  double fx = 525.0;  // focal length in pixels along u
  double fy = 525.0;  // focal length in pixels along v
  double cx = 320.0;  // principal point u
  double cy = 240.0;  // principal point v
  int width = 640;    // image width in pixels
  int height = 480;   // image height in pixels

  // 7-Scenes colour camera: fx = fy = 525, cx = 320, cy = 240, 640x480 (SPEC section 3).
  static Camera seven_scenes_color();
  // Cambridge Landmarks as commonly used at 852x480: f = 744.375, cx = 426, cy = 240. The
  // datasets ship no ground-truth intrinsics; this is the community default.
  static Camera cambridge_default();

  // The same camera for the image resized to width x height: fx, cx scaled by width /
  // this->width, fy, cy by height / this->height.
  Camera scaled_to(int width, int height) const;

  // Throws ConfigError naming the violated constraint and the value (e.g. "fx must be > 0
  // (got -1)"), like every options check().
  void check() const;

  Eigen::Vector2d project(const Eigen::Vector3d& point_in_cam) const {
    return {fx * point_in_cam.x() / point_in_cam.z() + cx,
            fy * point_in_cam.y() / point_in_cam.z() + cy};
  }
  // The point at pixel (u, v) with z = depth.
  Eigen::Vector3d backproject(double u, double v, double depth) const {
    return {(u - cx) / fx * depth, (v - cy) / fy * depth, depth};
  }

  bool operator==(const Camera& o) const {
    return fx == o.fx && fy == o.fy && cx == o.cx && cy == o.cy && width == o.width &&
           height == o.height;
  }
};

}  // namespace rpr
