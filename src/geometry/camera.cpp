#include "geometry/camera.h"

#include <cmath>

#include "util/error.h"

namespace rpr {

Camera Camera::seven_scenes_color() { return Camera{525.0, 525.0, 320.0, 240.0, 640, 480}; }

Camera Camera::cambridge_default() { return Camera{744.375, 744.375, 426.0, 240.0, 852, 480}; }

Camera Camera::scaled_to(int new_width, int new_height) const {
  Camera out = *this;
  const double sx = static_cast<double>(new_width) / width;
  const double sy = static_cast<double>(new_height) / height;
  out.fx *= sx;
  out.cx *= sx;
  out.fy *= sy;
  out.cy *= sy;
  out.width = new_width;
  out.height = new_height;
  return out;
}

void Camera::check() const {
  if (!(std::isfinite(fx) && fx > 0)) throw ConfigError(str_cat("fx must be > 0 (got ", fx, ")"));
  if (!(std::isfinite(fy) && fy > 0)) throw ConfigError(str_cat("fy must be > 0 (got ", fy, ")"));
  if (!std::isfinite(cx)) throw ConfigError(str_cat("cx must be finite (got ", cx, ")"));
  if (!std::isfinite(cy)) throw ConfigError(str_cat("cy must be finite (got ", cy, ")"));
  if (width <= 0) throw ConfigError(str_cat("width must be > 0 (got ", width, ")"));
  if (height <= 0) throw ConfigError(str_cat("height must be > 0 (got ", height, ")"));
}

}  // namespace rpr
