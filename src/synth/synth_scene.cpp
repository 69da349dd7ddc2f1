// Scene layout of the synthetic rooms: room size and surface materials, a door, windows,
// furniture against the walls and in the room, small objects on tables, cabinets and the floor,
// posters and paintings (procedural bitmaps), rugs, ceiling lamps and point lights. Every choice
// comes from one random stream of options.seed.
#include <algorithm>
#include <cmath>

#include "synth/synth_internal.h"

namespace rpr {

namespace synth {

namespace {

using Eigen::Vector2f;
using Eigen::Vector3f;
using Kind = SynthMaterial::Kind;

constexpr float kPi = 3.14159265f;
constexpr uint64_t kLayoutStream = 1;

// --- Poster bitmaps --------------------------------------------------------------------------

class Canvas {
 public:
  Canvas(int width, int height)
      : image_{width, height, std::vector<float>(3 * static_cast<size_t>(width) * height)} {}
  int width() const { return image_.width; }
  int height() const { return image_.height; }
  // Calls f(x, y) with x, y in [0, 1] (y down) for every pixel and stores its colour.
  template <typename F>
  void paint(F&& f) {
    for (int r = 0; r < image_.height; ++r) {
      for (int c = 0; c < image_.width; ++c) {
        const float x = (static_cast<float>(c) + 0.5f) / static_cast<float>(image_.width);
        const float y = (static_cast<float>(r) + 0.5f) / static_cast<float>(image_.height);
        set(c, r, f(x, y, get(c, r)));
      }
    }
  }
  SynthColor get(int c, int r) const {
    const float* p = &image_.rgb[3 * (static_cast<size_t>(r) * image_.width + c)];
    return {p[0], p[1], p[2]};
  }
  void set(int c, int r, const SynthColor& colour) {
    float* p = &image_.rgb[3 * (static_cast<size_t>(r) * image_.width + c)];
    p[0] = colour.x();
    p[1] = colour.y();
    p[2] = colour.z();
  }
  SynthImage take() { return std::move(image_); }

 private:
  SynthImage image_;
};

// A palette of `count` harmonious sRGB colours around a random hue.
std::vector<SynthColor> palette(Rng& rng, int count) {
  std::vector<SynthColor> colours;
  const float hue = static_cast<float>(rng.uniform());
  const float spread = static_cast<float>(rng.uniform(0.08, 0.5));
  for (int i = 0; i < count; ++i) {
    const float h = hue + spread * static_cast<float>(rng.uniform(-1.0, 1.0));
    colours.push_back(hsv(h, static_cast<float>(rng.uniform(0.3, 0.95)),
                          static_cast<float>(rng.uniform(0.25, 0.98))));
  }
  return colours;
}

void paint_abstract(Canvas& canvas, Rng& rng) {
  const std::vector<SynthColor> colours = palette(rng, 6);
  const SynthColor background = hsv(static_cast<float>(rng.uniform()), 0.1f, 0.9f);
  canvas.paint([&](float, float, const SynthColor&) -> SynthColor { return background; });
  const float aspect = static_cast<float>(canvas.width()) / static_cast<float>(canvas.height());
  const int shapes = rng.integer(10, 26);
  for (int s = 0; s < shapes; ++s) {
    const SynthColor& colour = colours[rng.integer(0, 5)];
    const int kind = rng.integer(0, 3);
    const float cx = static_cast<float>(rng.uniform());
    const float cy = static_cast<float>(rng.uniform());
    const float size = static_cast<float>(rng.uniform(0.04, 0.35));
    const float w = size * static_cast<float>(rng.uniform(0.3, 1.5));
    const float h = size * static_cast<float>(rng.uniform(0.3, 1.5));
    const float angle = static_cast<float>(rng.uniform(0, kPi));
    const float period = static_cast<float>(rng.uniform(0.01, 0.05));
    canvas.paint([&](float x, float y, const SynthColor& old) -> SynthColor {
      const float dx = (x - cx) * aspect;
      const float dy = y - cy;
      bool inside = false;
      switch (kind) {
        case 0:
          inside = std::abs(dx) < w && std::abs(dy) < h;
          break;
        case 1:
          inside = dx * dx + dy * dy < size * size;
          break;
        case 2: {  // triangle
          const float rx = std::cos(angle) * dx - std::sin(angle) * dy;
          const float ry = std::sin(angle) * dx + std::cos(angle) * dy;
          inside = ry < h && ry > -h && std::abs(rx) < (h - ry) * 0.6f;
          break;
        }
        default: {  // a band of stripes
          const float rx = std::cos(angle) * dx - std::sin(angle) * dy;
          const float ry = std::sin(angle) * dx + std::cos(angle) * dy;
          inside = std::abs(ry) < h && std::abs(rx) < w * 2 && fract(rx / period) < 0.5f;
        }
      }
      return inside ? colour : old;
    });
  }
}

void paint_landscape(Canvas& canvas, Rng& rng) {
  const SynthColor top = hsv(static_cast<float>(rng.uniform(0.5, 0.7)), 0.5f, 0.8f);
  const SynthColor horizon = hsv(static_cast<float>(rng.uniform(0.0, 0.15)), 0.35f, 0.95f);
  const float sun_x = static_cast<float>(rng.uniform(0.15, 0.85));
  const float sun_y = static_cast<float>(rng.uniform(0.1, 0.35));
  const uint32_t seed = rng.seed32();
  std::vector<SynthColor> layers;
  std::vector<float> bases;
  const int count = rng.integer(2, 4);
  for (int i = 0; i < count; ++i) {
    layers.push_back(hsv(static_cast<float>(rng.uniform(0.2, 0.45)), 0.45f,
                         0.65f - 0.15f * static_cast<float>(i)));
    bases.push_back(0.35f + 0.15f * static_cast<float>(i));
  }
  const SynthColor trees = hsv(0.3f, 0.7f, 0.2f);
  canvas.paint([&](float x, float y, const SynthColor&) -> SynthColor {
    SynthColor colour = horizon + (top - horizon) * (1.0f - y / 0.6f);
    if ((x - sun_x) * (x - sun_x) + (y - sun_y) * (y - sun_y) < 0.004f) {
      colour = SynthColor(1.0f, 0.93f, 0.7f);
    }
    for (int i = 0; i < count; ++i) {
      const float ridge =
          bases[i] + 0.18f * (fbm(x * (3.0f + 2.0f * i), 0.5f + i, seed + i, 5) - 0.5f);
      if (y > ridge) colour = layers[i] * (0.85f + 0.3f * value_noise(x * 90.0f, y * 90.0f, seed));
    }
    // A row of trees in front: triangles on a common ground line.
    const float cell = 0.045f;
    const float k = x / cell;
    const float local = fract(k) - 0.5f;
    const float height = 0.06f + 0.08f * hash_unit(floor_int(k), 3, seed);
    const float ground = 0.86f;
    if (y < ground && y > ground - height &&
        std::abs(local) < 0.5f * (y - (ground - height)) / height) {
      colour = trees;
    }
    if (y >= ground)
      colour = hsv(0.25f, 0.5f, 0.35f + 0.2f * value_noise(x * 50, y * 50, seed + 9u));
    return colour;
  });
}

void paint_mondrian(Canvas& canvas, Rng& rng) {
  struct Rect {
    float x0, y0, x1, y1;
    SynthColor colour;
  };
  std::vector<Rect> rects = {{0, 0, 1, 1, SynthColor(0.92f, 0.9f, 0.85f)}};
  const std::vector<SynthColor> accents = {hsv(0.0f, 0.85f, 0.8f), hsv(0.62f, 0.8f, 0.65f),
                                           hsv(0.14f, 0.85f, 0.95f), SynthColor(0.1f, 0.1f, 0.1f)};
  const int splits = rng.integer(6, 12);
  for (int s = 0; s < splits; ++s) {
    const size_t index = static_cast<size_t>(rng.integer(0, static_cast<int>(rects.size()) - 1));
    Rect r = rects[index];
    const bool vertical = (r.x1 - r.x0) > (r.y1 - r.y0) ? rng.chance(0.75) : rng.chance(0.25);
    const float t = static_cast<float>(rng.uniform(0.3, 0.7));
    Rect a = r, b = r;
    if (vertical) {
      a.x1 = b.x0 = r.x0 + t * (r.x1 - r.x0);
    } else {
      a.y1 = b.y0 = r.y0 + t * (r.y1 - r.y0);
    }
    b.colour = rng.chance(0.35) ? accents[rng.integer(0, 3)] : SynthColor(0.92f, 0.9f, 0.85f);
    rects[index] = a;
    rects.push_back(b);
  }
  canvas.paint([&](float x, float y, const SynthColor&) -> SynthColor {
    for (const Rect& r : rects) {
      if (x >= r.x0 && x <= r.x1 && y >= r.y0 && y <= r.y1) {
        const float edge = std::min(std::min(x - r.x0, r.x1 - x), std::min(y - r.y0, r.y1 - y));
        return edge < 0.01f ? SynthColor(0.05f, 0.05f, 0.05f) : r.colour;
      }
    }
    return SynthColor(0.05f, 0.05f, 0.05f);
  });
}

void paint_notice(Canvas& canvas, Rng& rng) {
  const SynthColor paper = hsv(static_cast<float>(rng.uniform(0.08, 0.16)), 0.08f, 0.95f);
  const SynthColor title = hsv(static_cast<float>(rng.uniform()), 0.7f, 0.6f);
  const SynthColor ink(0.08f, 0.08f, 0.1f);
  const uint32_t seed = rng.seed32();
  const float picture_x = static_cast<float>(rng.uniform(0.1, 0.5));
  const float picture_y = static_cast<float>(rng.uniform(0.3, 0.6));
  const SynthColor picture = hsv(static_cast<float>(rng.uniform()), 0.5f, 0.6f);
  canvas.paint([&](float x, float y, const SynthColor&) -> SynthColor {
    if (x < 0.05f || x > 0.95f) return paper;
    if (y > 0.05f && y < 0.16f) {
      const int letter = floor_int(x / 0.06f);
      return (fract(x / 0.06f) < 0.75f && hash_unit(letter, 1, seed) < 0.85f && y > 0.07f &&
              y < 0.14f)
                 ? paper
                 : title;
    }
    if (x > picture_x && x < picture_x + 0.4f && y > picture_y && y < picture_y + 0.25f) {
      return picture * (0.6f + 0.8f * fbm(x * 12.0f, y * 12.0f, seed + 3u, 3));
    }
    const float line = y / 0.035f;
    const int row = floor_int(line);
    if (y < 0.2f || y > 0.95f || fract(line) > 0.55f) return paper;
    const float cell = x / 0.018f;
    const int word = floor_int(cell / 5.0f + hash_unit(row, 0, seed) * 3.0f);
    const bool gap = hash_unit(word, row, seed + 1u) < 0.2f;
    const bool letter_gap = fract(cell) > 0.8f;
    return (gap || letter_gap) ? paper : ink;
  });
}

void paint_op_art(Canvas& canvas, Rng& rng) {
  const SynthColor a =
      hsv(static_cast<float>(rng.uniform()), static_cast<float>(rng.uniform(0.2, 0.9)), 0.9f);
  const SynthColor b = hsv(static_cast<float>(rng.uniform()), 0.8f, 0.2f);
  const float cx = static_cast<float>(rng.uniform(0.3, 0.7));
  const float cy = static_cast<float>(rng.uniform(0.3, 0.7));
  const float frequency = static_cast<float>(rng.uniform(25, 60));
  const float lobes = static_cast<float>(rng.integer(2, 7));
  const bool checker = rng.chance(0.5);
  canvas.paint([&](float x, float y, const SynthColor&) -> SynthColor {
    const float dx = x - cx;
    const float dy = y - cy;
    const float r = std::sqrt(dx * dx + dy * dy);
    const float theta = std::atan2(dy, dx);
    float s = std::sin(frequency * r + 2.0f * std::sin(lobes * theta));
    if (checker) s *= std::sin(theta * lobes * 4.0f);
    return s > 0 ? a : b;
  });
}

void paint_marble(Canvas& canvas, Rng& rng) {
  const SynthColor a = hsv(static_cast<float>(rng.uniform()), 0.3f, 0.9f);
  const SynthColor b = hsv(static_cast<float>(rng.uniform()), 0.7f, 0.35f);
  const uint32_t seed = rng.seed32();
  const float scale = static_cast<float>(rng.uniform(3, 8));
  canvas.paint([&](float x, float y, const SynthColor&) -> SynthColor {
    const float warp = fbm(x * scale, y * scale, seed, 5);
    const float vein = 0.5f + 0.5f * std::sin((x + y) * 14.0f + 12.0f * warp);
    return a + (b - a) * std::pow(vein, 3.0f);
  });
}

SynthImage make_poster_image(Rng& rng, float aspect) {
  constexpr int kLongSide = 256;
  const int width = aspect >= 1 ? kLongSide : std::max(16, static_cast<int>(kLongSide * aspect));
  const int height = aspect >= 1 ? std::max(16, static_cast<int>(kLongSide / aspect)) : kLongSide;
  Canvas canvas(width, height);
  switch (rng.integer(0, 5)) {
    case 0:
      paint_abstract(canvas, rng);
      break;
    case 1:
      paint_landscape(canvas, rng);
      break;
    case 2:
      paint_mondrian(canvas, rng);
      break;
    case 3:
      paint_notice(canvas, rng);
      break;
    case 4:
      paint_op_art(canvas, rng);
      break;
    default:
      paint_marble(canvas, rng);
      break;
  }
  SynthImage image = canvas.take();
  for (float& value : image.rgb) value = std::pow(clamp01(value), 2.2f);  // sRGB to linear
  return image;
}

// --- Layout ----------------------------------------------------------------------------------

// A floor rectangle taken by furniture (world axis-aligned bounds).
struct Footprint {
  Vector2f min, max;
  bool overlaps(const Footprint& o, float gap) const {
    return min.x() < o.max.x() + gap && o.min.x() < max.x() + gap && min.y() < o.max.y() + gap &&
           o.min.y() < max.y() + gap;
  }
};

// A range along a wall taken up to a height (furniture, a door, a window, a poster).
struct WallSpan {
  int face;
  float u0, u1, bottom, top;
};

// A horizontal surface that small objects can stand on.
struct Support {
  Vector2f centre;
  Vector2f half;  // in the support's own frame
  float yaw;
  float z;
  std::vector<Eigen::Vector3f> taken;  // (x, y, radius) of objects standing on it
};

// A local frame on the floor: origin and yaw (for furniture made of several parts).
struct Frame2 {
  Vector2f origin;
  float yaw;
  Vector2f to_world(float x, float y) const {
    return origin +
           Vector2f(std::cos(yaw) * x - std::sin(yaw) * y, std::sin(yaw) * x + std::cos(yaw) * y);
  }
};

class Builder {
 public:
  Builder(SynthScene* scene, uint64_t seed) : scene_(*scene), rng_(seed, kLayoutStream) {}

  void build() {
    const SynthOptions& o = scene_.options;
    Vector3f& size = scene_.room.size;
    size.x() = static_cast<float>(rng_.uniform(o.room_min_side, o.room_max_side));
    size.y() = static_cast<float>(rng_.uniform(o.room_min_side, o.room_max_side));
    size.z() = static_cast<float>(rng_.uniform(o.room_min_height, o.room_max_height));
    make_room_materials();
    make_sky();
    place_door();
    for (int i = 0; i < o.windows; ++i) place_window();
    place_furniture(o.furniture);
    for (int i = 0; i < o.small_objects; ++i) place_small_object();
    for (int i = 0; i < o.posters; ++i) place_poster();
    const int rugs = rng_.integer(0, 2);
    for (int i = 0; i < rugs; ++i) place_rug();
    place_lights(o.lights);
  }

 private:
  // --- Materials ---
  int add(SynthMaterial material) {
    material.seed = rng_.seed32();
    scene_.materials.push_back(material);
    return static_cast<int>(scene_.materials.size()) - 1;
  }
  SynthColor colour(double h0, double h1, double s0, double s1, double v0, double v1) {
    return to_linear(hsv(static_cast<float>(rng_.uniform(h0, h1)),
                         static_cast<float>(rng_.uniform(s0, s1)),
                         static_cast<float>(rng_.uniform(v0, v1))));
  }
  SynthColor any_colour(double s0, double s1, double v0, double v1) {
    return colour(0, 1, s0, s1, v0, v1);
  }

  int plaster(const SynthColor& a) {
    SynthMaterial m;
    m.kind = Kind::kPlaster;
    m.a = a;
    m.b = a * 0.8f;
    return add(m);
  }
  int wood_material(float length, float width) {
    SynthMaterial m;
    m.kind = Kind::kWood;
    m.a = colour(0.04, 0.11, 0.35, 0.75, 0.3, 0.75);
    m.b = m.a * static_cast<float>(rng_.uniform(0.45, 0.75));
    m.scale_u = length;
    m.scale_v = width;
    return add(m);
  }
  int fabric_material() {
    SynthMaterial m;
    m.kind = Kind::kFabric;
    m.a = any_colour(0.2, 0.75, 0.25, 0.8);
    m.b = any_colour(0.2, 0.75, 0.2, 0.8);
    m.scale_u = static_cast<float>(rng_.uniform(0.004, 0.012));
    m.param = rng_.chance(0.4) ? 1.0f : 0.0f;
    return add(m);
  }
  // A varied surface for furniture bodies and objects.
  int object_material() {
    SynthMaterial m;
    const int kind = rng_.integer(0, 5);
    m.a = any_colour(0.15, 0.85, 0.2, 0.9);
    m.b = any_colour(0.15, 0.85, 0.2, 0.9);
    m.c = any_colour(0.3, 0.9, 0.1, 0.9);
    switch (kind) {
      case 0:
        m.kind = Kind::kPlaster;
        m.b = m.a * 0.7f;
        break;
      case 1:
        m.kind = Kind::kChecker;
        m.scale_u = static_cast<float>(rng_.uniform(0.02, 0.1));
        break;
      case 2:
        m.kind = Kind::kStripes;
        m.scale_u = static_cast<float>(rng_.uniform(0.02, 0.12));
        break;
      case 3:
        return wood_material(static_cast<float>(rng_.uniform(0.4, 1.2)),
                             static_cast<float>(rng_.uniform(0.06, 0.15)));
      case 4:
        return fabric_material();
      default:
        m.kind = Kind::kTiles;
        m.scale_u = static_cast<float>(rng_.uniform(0.03, 0.12));
        m.scale_v = m.scale_u * static_cast<float>(rng_.uniform(0.5, 2.0));
        m.param2 = 0.003f;
        m.b = m.a * 0.4f;
        break;
    }
    return add(m);
  }

  void make_room_materials() {
    // Floor: wood planks, tiles or carpet.
    int floor;
    const double pick = rng_.uniform();
    if (pick < 0.45) {
      floor = wood_material(static_cast<float>(rng_.uniform(0.8, 2.0)),
                            static_cast<float>(rng_.uniform(0.1, 0.22)));
    } else if (pick < 0.75) {
      SynthMaterial m;
      m.kind = Kind::kTiles;
      m.scale_u = m.scale_v = static_cast<float>(rng_.uniform(0.25, 0.6));
      m.param = rng_.chance(0.3) ? 0.5f : 0.0f;
      m.param2 = static_cast<float>(rng_.uniform(0.004, 0.009));
      m.a = any_colour(0.05, 0.5, 0.3, 0.85);
      m.b = any_colour(0.0, 0.2, 0.2, 0.7);
      m.c = any_colour(0.1, 0.6, 0.2, 0.8);
      floor = add(m);
    } else {
      SynthMaterial m;
      m.kind = Kind::kCarpet;
      m.a = any_colour(0.2, 0.7, 0.2, 0.6);
      m.b = m.a * static_cast<float>(rng_.uniform(0.6, 0.9));
      m.c = any_colour(0.2, 0.7, 0.2, 0.7);
      m.param = rng_.chance(0.5) ? 1.0f : 0.0f;
      m.scale_u = static_cast<float>(rng_.uniform(0.3, 0.8));
      floor = add(m);
    }
    scene_.room.materials[4] = floor;
    // Ceiling: plaster or ceiling tiles.
    if (rng_.chance(0.5)) {
      scene_.room.materials[5] = plaster(colour(0, 1, 0, 0.08, 0.8, 0.95));
    } else {
      SynthMaterial m;
      m.kind = Kind::kTiles;
      m.scale_u = m.scale_v = 0.6f;
      m.param2 = 0.015f;
      m.a = colour(0, 1, 0, 0.06, 0.75, 0.92);
      m.b = colour(0, 1, 0, 0.1, 0.4, 0.6);
      m.c = m.a * 0.95f;
      scene_.room.materials[5] = add(m);
    }
    // Walls: one main material and accents.
    const int main_wall = plaster(colour(0, 1, 0.03, 0.4, 0.6, 0.92));
    for (int face = 0; face < 4; ++face) {
      scene_.room.materials[face] = rng_.chance(0.35) ? accent_wall() : main_wall;
    }
  }

  int accent_wall() {
    SynthMaterial m;
    const int kind = rng_.integer(0, 3);
    if (kind == 0) {
      m.kind = Kind::kStripes;
      m.scale_u = static_cast<float>(rng_.uniform(0.08, 0.3));
      m.a = any_colour(0.05, 0.4, 0.6, 0.9);
      m.b = any_colour(0.1, 0.5, 0.4, 0.85);
      m.c = any_colour(0.2, 0.6, 0.2, 0.7);
    } else if (kind == 1) {  // bricks
      m.kind = Kind::kTiles;
      m.scale_u = static_cast<float>(rng_.uniform(0.2, 0.26));
      m.scale_v = static_cast<float>(rng_.uniform(0.06, 0.085));
      m.param = 0.5f;
      m.param2 = 0.01f;
      m.a = colour(0.0, 0.08, 0.4, 0.75, 0.35, 0.7);
      m.b = colour(0, 1, 0, 0.1, 0.6, 0.85);
      m.c = m.a * 0.7f;
    } else if (kind == 2) {
      m.kind = Kind::kTiles;
      m.scale_u = m.scale_v = static_cast<float>(rng_.uniform(0.1, 0.3));
      m.param2 = 0.004f;
      m.a = any_colour(0.05, 0.5, 0.5, 0.9);
      m.b = any_colour(0.0, 0.1, 0.6, 0.9);
      m.c = any_colour(0.3, 0.8, 0.3, 0.8);
    } else {
      m.kind = Kind::kPlaster;
      m.a = any_colour(0.2, 0.6, 0.4, 0.85);
      m.b = m.a * 0.85f;
    }
    return add(m);
  }

  void make_sky() {
    scene_.sky_horizon = colour(0.52, 0.6, 0.05, 0.25, 0.85, 1.0) * 1.2f;
    scene_.sky_zenith = colour(0.55, 0.65, 0.35, 0.7, 0.6, 0.9) * 1.1f;
  }

  // --- Walls ---
  float wall_length(int face) const {
    return face < 2 ? scene_.room.size.y() : scene_.room.size.x();
  }
  // The point at along-wall coordinate u, height z, `inset` metres into the room.
  Vector3f wall_point(int face, float u, float z, float inset) const {
    const Vector3f& s = scene_.room.size;
    switch (face) {
      case 0:
        return {inset, u, z};
      case 1:
        return {s.x() - inset, u, z};
      case 2:
        return {u, inset, z};
      default:
        return {u, s.y() - inset, z};
    }
  }
  static Vector3f wall_normal(int face) {
    switch (face) {
      case 0:
        return {1, 0, 0};
      case 1:
        return {-1, 0, 0};
      case 2:
        return {0, 1, 0};
      default:
        return {0, -1, 0};
    }
  }
  // Yaw that turns a piece's local +y (its front) to face into the room from this wall.
  static float wall_yaw(int face) {
    switch (face) {
      case 0:
        return -0.5f * kPi;
      case 1:
        return 0.5f * kPi;
      case 2:
        return 0.0f;
      default:
        return kPi;
    }
  }
  bool span_free(const WallSpan& span, float gap) const {
    for (const WallSpan& s : spans_) {
      if (s.face == span.face && span.u0 < s.u1 + gap && s.u0 < span.u1 + gap &&
          span.bottom < s.top + gap && s.bottom < span.top + gap) {
        return false;
      }
    }
    return true;
  }
  bool floor_free(const Footprint& f, float gap) const {
    const Vector3f& s = scene_.room.size;
    if (f.min.x() < 0.0f || f.min.y() < 0.0f || f.max.x() > s.x() || f.max.y() > s.y())
      return false;
    for (const Footprint& other : footprints_) {
      if (f.overlaps(other, gap)) return false;
    }
    return true;
  }
  void add_decal(int face, const Vector2f& min, const Vector2f& max, int material, float border,
                 int border_material) {
    SynthDecal decal;
    decal.face = face;
    decal.min = min;
    decal.max = max;
    decal.material = material;
    decal.border = border;
    decal.border_material = border_material;
    scene_.decals.push_back(decal);
  }
  void add_poi(const Vector3f& position, const Vector3f& normal, float size, bool orbitable) {
    SynthPointOfInterest poi;
    poi.position = position.cast<double>();
    poi.normal = normal.cast<double>();
    poi.size = size;
    poi.orbitable = orbitable;
    scene_.points_of_interest.push_back(poi);
  }

  void place_door() {
    const float height = std::min(2.05f, scene_.room.size.z() - 0.2f);
    const float width = static_cast<float>(rng_.uniform(0.8, 0.95));
    for (int attempt = 0; attempt < 50; ++attempt) {
      const int face = rng_.integer(0, 3);
      const float length = wall_length(face);
      if (length < width + 0.6f) continue;
      const float u0 = static_cast<float>(rng_.uniform(0.3, length - width - 0.3));
      const WallSpan span{face, u0, u0 + width, 0.0f, scene_.room.size.z()};
      spans_.push_back(span);
      SynthMaterial door;
      door.kind = Kind::kPanels;
      door.a = colour(0.05, 0.12, 0.1, 0.6, 0.35, 0.9);
      door.b = door.a * 0.5f;
      door.c = SynthColor(0.6f, 0.55f, 0.4f);
      door.scale_u = width - 0.1f;
      door.scale_v = 0.5f * (height - 0.05f);
      const int frame = plaster(colour(0, 1, 0, 0.1, 0.75, 0.95));
      add_decal(face, Vector2f(u0, 0.0f), Vector2f(u0 + width, height), add(door), 0.05f, frame);
      // Keep the floor in front of the door free.
      const Vector3f a = wall_point(face, u0, 0, 0.0f);
      const Vector3f b = wall_point(face, u0 + width, 0, 0.9f);
      footprints_.push_back({a.head<2>().cwiseMin(b.head<2>()), a.head<2>().cwiseMax(b.head<2>())});
      add_poi(wall_point(face, u0 + 0.5f * width, 0.5f * height, 0.0f), wall_normal(face), height,
              false);
      return;
    }
  }

  void place_window() {
    SynthMaterial sky;
    sky.kind = Kind::kSky;
    const int sky_material = add(sky);
    const int frame = plaster(colour(0, 1, 0, 0.08, 0.8, 0.97));
    for (int attempt = 0; attempt < 50; ++attempt) {
      const int face = rng_.integer(0, 3);
      const float length = wall_length(face);
      const float width = static_cast<float>(rng_.uniform(0.8, 1.6));
      const float bottom = static_cast<float>(rng_.uniform(0.85, 1.0));
      const float top = std::min(bottom + static_cast<float>(rng_.uniform(1.0, 1.4)),
                                 scene_.room.size.z() - 0.25f);
      if (length < width + 0.6f || top - bottom < 0.6f) continue;
      const float u0 = static_cast<float>(rng_.uniform(0.3, length - width - 0.3));
      const WallSpan span{face, u0, u0 + width, bottom, top};
      if (!span_free(span, 0.2f)) continue;
      spans_.push_back(span);
      add_decal(face, Vector2f(u0, bottom), Vector2f(u0 + width, top), sky_material, 0.06f, frame);
      add_poi(wall_point(face, u0 + 0.5f * width, 0.5f * (bottom + top), 0.0f), wall_normal(face),
              width, false);
      return;
    }
  }

  // --- Furniture ---
  int add_box(const Frame2& frame, float x, float y, float z, float hx, float hy, float hz,
              int body, int front = -1, int top = -1, float extra_yaw = 0.0f) {
    SynthBox box;
    const Vector2f c = frame.to_world(x, y);
    box.centre = Vector3f(c.x(), c.y(), z);
    box.half = Vector3f(hx, hy, hz);
    box.yaw = frame.yaw + extra_yaw;
    for (int& m : box.materials) m = body;
    if (front >= 0) box.materials[3] = front;
    if (top >= 0) box.materials[5] = top;
    scene_.boxes.push_back(box);
    return static_cast<int>(scene_.boxes.size()) - 1;
  }
  void add_cylinder(const Vector2f& centre, float radius, float z0, float z1, int side, int cap) {
    SynthCylinder c;
    c.centre = centre;
    c.radius = radius;
    c.z_min = z0;
    c.z_max = z1;
    c.side_material = side;
    c.cap_material = cap;
    scene_.cylinders.push_back(c);
  }
  void add_sphere(const Vector3f& centre, float radius, int material) {
    SynthSphere s;
    s.centre = centre;
    s.radius = radius;
    s.material = material;
    scene_.spheres.push_back(s);
  }
  static Footprint footprint_of(const Frame2& frame, float hx, float hy) {
    const float c = std::abs(std::cos(frame.yaw));
    const float s = std::abs(std::sin(frame.yaw));
    const Vector2f extent(c * hx + s * hy, s * hx + c * hy);
    return {frame.origin - extent, frame.origin + extent};
  }

  // A frame for a piece of width x depth against a wall (its back to the wall, front +y), or
  // nothing when no free place was found.
  bool find_wall_place(float width, float depth, float height, Frame2* frame, int* face_out) {
    for (int attempt = 0; attempt < 60; ++attempt) {
      const int face = rng_.integer(0, 3);
      const float length = wall_length(face);
      if (length < width + 0.2f) continue;
      const float u =
          static_cast<float>(rng_.uniform(0.1 + 0.5 * width, length - 0.1 - 0.5 * width));
      const WallSpan span{face, u - 0.5f * width, u + 0.5f * width, 0.0f, height};
      if (!span_free(span, 0.05f)) continue;
      const Vector3f centre = wall_point(face, u, 0.0f, 0.5f * depth + 0.01f);
      Frame2 f{centre.head<2>(), wall_yaw(face)};
      const Footprint print = footprint_of(f, 0.5f * width, 0.5f * depth);
      if (!floor_free(print, 0.05f)) continue;
      spans_.push_back(span);
      footprints_.push_back(print);
      *frame = f;
      *face_out = face;
      return true;
    }
    return false;
  }
  bool find_floor_place(float hx, float hy, float gap, Frame2* frame) {
    const Vector3f& s = scene_.room.size;
    for (int attempt = 0; attempt < 60; ++attempt) {
      Frame2 f{Vector2f(static_cast<float>(rng_.uniform(0.5, s.x() - 0.5)),
                        static_cast<float>(rng_.uniform(0.5, s.y() - 0.5))),
               static_cast<float>(rng_.uniform(0, kPi))};
      if (rng_.chance(0.5)) f.yaw = rng_.chance(0.5) ? 0.0f : 0.5f * kPi;
      const Footprint print = footprint_of(f, hx, hy);
      if (!floor_free(print, gap)) continue;
      footprints_.push_back(print);
      *frame = f;
      return true;
    }
    return false;
  }

  void bookshelf() {
    const float width = static_cast<float>(rng_.uniform(0.7, 1.6));
    const float depth = static_cast<float>(rng_.uniform(0.3, 0.4));
    const float height =
        std::min(static_cast<float>(rng_.uniform(1.4, 2.1)), scene_.room.size.z() - 0.4f);
    Frame2 frame;
    int face;
    if (!find_wall_place(width, depth, height, &frame, &face)) return;
    const int body =
        rng_.chance(0.5) ? wood_material(1.0f, 0.15f) : plaster(any_colour(0.0, 0.4, 0.2, 0.9));
    SynthMaterial books;
    books.kind = Kind::kBooks;
    books.scale_u = static_cast<float>(rng_.uniform(0.04, 0.07));
    books.scale_v = static_cast<float>(rng_.uniform(0.3, 0.4));
    books.b = any_colour(0.0, 0.3, 0.3, 0.6);
    books.c = scene_.materials[body].a;
    add_box(frame, 0, 0, 0.5f * height, 0.5f * width, 0.5f * depth, 0.5f * height, body,
            add(books));
    add_poi(Vector3f(frame.origin.x(), frame.origin.y(), 0.5f * height) +
                0.5f * depth * wall_normal(face),
            wall_normal(face), std::max(width, height), false);
  }

  void cabinet(bool wardrobe) {
    const float width =
        static_cast<float>(wardrobe ? rng_.uniform(0.9, 1.6) : rng_.uniform(0.6, 1.5));
    const float depth =
        static_cast<float>(wardrobe ? rng_.uniform(0.55, 0.65) : rng_.uniform(0.4, 0.55));
    const float height =
        wardrobe ? std::min(static_cast<float>(rng_.uniform(1.9, 2.2)), scene_.room.size.z() - 0.4f)
                 : static_cast<float>(rng_.uniform(0.7, 1.1));
    Frame2 frame;
    int face;
    if (!find_wall_place(width, depth, height, &frame, &face)) return;
    const int body =
        rng_.chance(0.5) ? wood_material(1.2f, 0.2f) : plaster(any_colour(0.0, 0.5, 0.3, 0.9));
    SynthMaterial front;
    front.kind = Kind::kPanels;
    front.a = rng_.chance(0.5) ? scene_.materials[body].a : any_colour(0.0, 0.6, 0.3, 0.9);
    front.b = front.a * 0.35f;
    front.c = SynthColor(0.55f, 0.55f, 0.5f);
    const int columns = wardrobe ? 2 : rng_.integer(1, 3);
    const int rows = wardrobe ? 1 : rng_.integer(1, 4);
    front.scale_u = width / static_cast<float>(columns);
    front.scale_v = height / static_cast<float>(rows);
    const int top = rng_.chance(0.5) ? wood_material(1.0f, 0.12f) : body;
    add_box(frame, 0, 0, 0.5f * height, 0.5f * width, 0.5f * depth, 0.5f * height, body, add(front),
            top);
    if (!wardrobe)
      supports_.push_back(
          {frame.origin, Vector2f(0.5f * width, 0.5f * depth), frame.yaw, height, {}});
    add_poi(Vector3f(frame.origin.x(), frame.origin.y(), 0.6f * height), wall_normal(face),
            std::max(width, height), false);
    if (!wardrobe && rng_.chance(0.4)) television(frame, width, depth, height);
  }

  void television(const Frame2& frame, float width, float depth, float top) {
    const float w = std::min(width - 0.1f, static_cast<float>(rng_.uniform(0.7, 1.2)));
    const float h = w * 0.58f;
    Rng image_rng(rng_.next());
    scene_.images.push_back(make_poster_image(image_rng, w / h));
    SynthMaterial screen;
    screen.kind = Kind::kImage;
    screen.image = static_cast<int>(scene_.images.size()) - 1;
    const int body = plaster(SynthColor(0.02f, 0.02f, 0.025f));
    add_box(frame, 0, -0.25f * depth, top + 0.08f + 0.5f * h, 0.5f * w, 0.025f, 0.5f * h, body,
            add(screen));
    add_box(frame, 0, -0.25f * depth, top + 0.04f, 0.12f, 0.08f, 0.04f, body);
    supports_.pop_back();  // the top is taken by the television
  }

  void sofa(bool against_wall) {
    const float width = static_cast<float>(rng_.uniform(1.5, 2.2));
    const float depth = static_cast<float>(rng_.uniform(0.8, 0.95));
    Frame2 frame;
    int face = 0;
    if (against_wall) {
      if (!find_wall_place(width, depth, 0.85f, &frame, &face)) return;
    } else if (!find_floor_place(0.5f * width, 0.5f * depth, 0.6f, &frame)) {
      return;
    }
    const int cloth = fabric_material();
    const int cushion = rng_.chance(0.5) ? cloth : fabric_material();
    add_box(frame, 0, 0.05f, 0.22f, 0.5f * width, 0.5f * depth - 0.05f, 0.22f, cloth, -1, cushion);
    add_box(frame, 0, -0.5f * depth + 0.1f, 0.43f, 0.5f * width, 0.1f, 0.43f, cloth);
    for (float side : {-1.0f, 1.0f}) {
      add_box(frame, side * (0.5f * width - 0.09f), 0.0f, 0.31f, 0.09f, 0.5f * depth, 0.31f, cloth);
    }
    add_poi(Vector3f(frame.origin.x(), frame.origin.y(), 0.5f), Vector3f::Zero(), width,
            !against_wall);
  }

  void table(bool low) {
    const float width = static_cast<float>(low ? rng_.uniform(0.8, 1.3) : rng_.uniform(1.0, 1.8));
    const float depth = static_cast<float>(low ? rng_.uniform(0.5, 0.7) : rng_.uniform(0.6, 1.0));
    const float height =
        static_cast<float>(low ? rng_.uniform(0.4, 0.48) : rng_.uniform(0.72, 0.78));
    const bool chairs = !low && rng_.chance(0.7);
    const float reach = chairs ? 0.5f * depth + 0.6f : 0.5f * depth;
    Frame2 frame;
    if (!find_floor_place(0.5f * width, reach, 0.5f, &frame)) return;
    const int top = wood_material(static_cast<float>(rng_.uniform(0.8, 2.0)),
                                  static_cast<float>(rng_.uniform(0.08, 0.2)));
    const int legs = rng_.chance(0.5) ? top : plaster(any_colour(0.0, 0.5, 0.05, 0.6));
    constexpr float kTop = 0.04f;
    add_box(frame, 0, 0, height - 0.5f * kTop, 0.5f * width, 0.5f * depth, 0.5f * kTop, top);
    for (float sx : {-1.0f, 1.0f}) {
      for (float sy : {-1.0f, 1.0f}) {
        add_box(frame, sx * (0.5f * width - 0.06f), sy * (0.5f * depth - 0.06f),
                0.5f * (height - kTop), 0.025f, 0.025f, 0.5f * (height - kTop), legs);
      }
    }
    supports_.push_back(
        {frame.origin, Vector2f(0.5f * width, 0.5f * depth), frame.yaw, height, {}});
    if (chairs) {
      const int seat = rng_.chance(0.5) ? fabric_material() : object_material();
      const int count = rng_.integer(1, 2);
      for (int k = 0; k < count; ++k) {
        const float side = k == 0 ? 1.0f : -1.0f;
        const float along = static_cast<float>(rng_.uniform(-0.25, 0.25)) * width;
        Frame2 chair{frame.to_world(along, side * (0.5f * depth + 0.3f)),
                     frame.yaw + (side > 0 ? kPi : 0.0f)};
        add_box(chair, 0, 0, 0.45f, 0.21f, 0.21f, 0.025f, seat);
        add_box(chair, 0, -0.19f, 0.7f, 0.21f, 0.02f, 0.22f, seat);
        for (float cx : {-1.0f, 1.0f}) {
          for (float cy : {-1.0f, 1.0f}) {
            add_box(chair, cx * 0.18f, cy * 0.18f, 0.215f, 0.017f, 0.017f, 0.215f, legs);
          }
        }
      }
    }
    add_poi(Vector3f(frame.origin.x(), frame.origin.y(), height), Vector3f::Zero(), width, true);
  }

  void round_table() {
    const float radius = static_cast<float>(rng_.uniform(0.4, 0.6));
    const float height = static_cast<float>(rng_.uniform(0.7, 0.76));
    Frame2 frame;
    if (!find_floor_place(radius, radius, 0.6f, &frame)) return;
    const int top = wood_material(1.2f, 0.12f);
    const int metal = plaster(any_colour(0.0, 0.2, 0.1, 0.5));
    add_cylinder(frame.origin, radius, height - 0.04f, height, top, top);
    add_cylinder(frame.origin, 0.05f, 0.03f, height - 0.04f, metal, metal);
    add_cylinder(frame.origin, 0.28f, 0.0f, 0.03f, metal, metal);
    supports_.push_back({frame.origin, Vector2f::Constant(radius * 0.7f), 0.0f, height, {}});
    add_poi(Vector3f(frame.origin.x(), frame.origin.y(), height), Vector3f::Zero(), 2 * radius,
            true);
  }

  void lamp() {
    Frame2 frame;
    if (!find_floor_place(0.22f, 0.22f, 0.3f, &frame)) return;
    const int metal = plaster(any_colour(0.0, 0.3, 0.05, 0.4));
    SynthMaterial shade;
    shade.kind = Kind::kFabric;
    shade.a = colour(0.05, 0.15, 0.1, 0.4, 0.75, 0.95);
    shade.scale_u = 0.006f;
    const float radius = static_cast<float>(rng_.uniform(0.16, 0.24));
    const float top = static_cast<float>(rng_.uniform(1.45, 1.7));
    add_cylinder(frame.origin, 0.15f, 0.0f, 0.03f, metal, metal);
    add_cylinder(frame.origin, 0.015f, 0.03f, top - 0.25f, metal, metal);
    add_cylinder(frame.origin, radius, top - 0.3f, top, add(shade), add(shade));
    add_poi(Vector3f(frame.origin.x(), frame.origin.y(), top - 0.4f), Vector3f::Zero(), 0.6f, true);
  }

  void plant() {
    const float pot = static_cast<float>(rng_.uniform(0.14, 0.24));
    Frame2 frame;
    if (!find_floor_place(pot + 0.2f, pot + 0.2f, 0.3f, &frame)) return;
    const float pot_height = static_cast<float>(rng_.uniform(0.3, 0.5));
    SynthMaterial leaves;
    leaves.kind = Kind::kFoliage;
    leaves.a = colour(0.22, 0.38, 0.5, 0.9, 0.15, 0.5);
    leaves.b = colour(0.18, 0.35, 0.4, 0.9, 0.3, 0.7);
    const int foliage = add(leaves);
    const int pot_material =
        rng_.chance(0.5) ? plaster(colour(0.02, 0.08, 0.5, 0.8, 0.4, 0.7)) : object_material();
    add_cylinder(frame.origin, pot, 0.0f, pot_height, pot_material,
                 plaster(SynthColor(0.1f, 0.07f, 0.05f)));
    const int blobs = rng_.integer(1, 3);
    for (int k = 0; k < blobs; ++k) {
      const float r = static_cast<float>(rng_.uniform(0.2, 0.38));
      const Vector2f offset(static_cast<float>(rng_.uniform(-0.12, 0.12)),
                            static_cast<float>(rng_.uniform(-0.12, 0.12)));
      add_sphere(Vector3f(frame.origin.x() + offset.x(), frame.origin.y() + offset.y(),
                          pot_height + r * static_cast<float>(rng_.uniform(0.7, 1.6))),
                 r, foliage);
    }
    add_poi(Vector3f(frame.origin.x(), frame.origin.y(), pot_height + 0.3f), Vector3f::Zero(), 0.8f,
            true);
  }

  void crates() {
    const float size = static_cast<float>(rng_.uniform(0.3, 0.6));
    Frame2 frame;
    if (!find_floor_place(0.5f * size + 0.1f, 0.5f * size + 0.1f, 0.4f, &frame)) return;
    const int count = rng_.integer(1, 3);
    float z = 0.0f;
    float s = size;
    for (int k = 0; k < count; ++k) {
      add_box(frame, 0, 0, z + 0.5f * s, 0.5f * s, 0.5f * s, 0.5f * s, object_material(), -1, -1,
              static_cast<float>(rng_.uniform(-0.3, 0.3)));
      z += s;
      s *= static_cast<float>(rng_.uniform(0.6, 0.9));
    }
    add_poi(Vector3f(frame.origin.x(), frame.origin.y(), 0.5f * z), Vector3f::Zero(), size, true);
  }

  void place_furniture(int count) {
    for (int k = 0; k < count; ++k) {
      int kind;
      if (k == 0) {
        kind = 0;  // every room has a bookshelf and (with two pieces or more) a table
      } else if (k == 1) {
        kind = 4;
      } else {
        const double p = rng_.uniform();
        kind = p < 0.15   ? 0
               : p < 0.32 ? 1
               : p < 0.4  ? 2
               : p < 0.52 ? 3
               : p < 0.64 ? 4
               : p < 0.72 ? 5
               : p < 0.8  ? 6
               : p < 0.88 ? 7
                          : 8;
      }
      switch (kind) {
        case 0:
          bookshelf();
          break;
        case 1:
          cabinet(false);
          break;
        case 2:
          cabinet(true);
          break;
        case 3:
          sofa(rng_.chance(0.6));
          break;
        case 4:
          rng_.chance(0.75) ? table(false) : round_table();
          break;
        case 5:
          table(true);
          break;
        case 6:
          lamp();
          break;
        case 7:
          plant();
          break;
        default:
          crates();
          break;
      }
    }
  }

  // --- Small objects ---
  void place_small_object() {
    const bool on_floor = supports_.empty() || rng_.chance(0.25);
    for (int attempt = 0; attempt < 30; ++attempt) {
      const int kind = rng_.integer(0, 3);
      const float scale = on_floor ? 1.6f : 1.0f;
      float radius;  // footprint radius
      float hx = 0, hy = 0, h = 0, r = 0;
      if (kind == 0) {
        hx = scale * static_cast<float>(rng_.uniform(0.04, 0.17));
        hy = scale * static_cast<float>(rng_.uniform(0.04, 0.17));
        h = scale * static_cast<float>(rng_.uniform(0.05, 0.3));
        radius = std::sqrt(hx * hx + hy * hy);
      } else if (kind == 1) {  // a stack of books
        hx = static_cast<float>(rng_.uniform(0.08, 0.13));
        hy = static_cast<float>(rng_.uniform(0.1, 0.15));
        radius = std::sqrt(hx * hx + hy * hy) + 0.03f;
      } else if (kind == 2) {
        r = scale * static_cast<float>(rng_.uniform(0.03, 0.12));
        h = scale * static_cast<float>(rng_.uniform(0.08, 0.35));
        radius = r;
      } else {
        r = scale * static_cast<float>(rng_.uniform(0.04, 0.13));
        radius = r;
      }
      Vector2f position;
      float base;
      Support* support = nullptr;
      if (on_floor) {
        const Vector3f& s = scene_.room.size;
        position = Vector2f(static_cast<float>(rng_.uniform(0.3, s.x() - 0.3)),
                            static_cast<float>(rng_.uniform(0.3, s.y() - 0.3)));
        const Footprint print{position - Vector2f::Constant(radius),
                              position + Vector2f::Constant(radius)};
        if (!floor_free(print, 0.1f)) continue;
        footprints_.push_back(print);
        base = 0.0f;
      } else {
        support = &supports_[rng_.integer(0, static_cast<int>(supports_.size()) - 1)];
        const float lx = static_cast<float>(rng_.uniform(-1, 1)) *
                         std::max(0.0f, support->half.x() - radius - 0.03f);
        const float ly = static_cast<float>(rng_.uniform(-1, 1)) *
                         std::max(0.0f, support->half.y() - radius - 0.03f);
        position = Frame2{support->centre, support->yaw}.to_world(lx, ly);
        bool clear = true;
        for (const Vector3f& taken : support->taken) {
          if ((taken.head<2>() - position).norm() < taken.z() + radius + 0.02f) clear = false;
        }
        if (!clear) continue;
        support->taken.emplace_back(position.x(), position.y(), radius);
        base = support->z;
      }
      const Frame2 frame{position, static_cast<float>(rng_.uniform(0, kPi))};
      float top = base;
      if (kind == 0) {
        add_box(frame, 0, 0, base + 0.5f * h, hx, hy, 0.5f * h, object_material());
        top = base + h;
      } else if (kind == 1) {
        const int books = rng_.integer(2, 5);
        for (int b = 0; b < books; ++b) {
          const float thickness = static_cast<float>(rng_.uniform(0.02, 0.05));
          const int cover = plaster(any_colour(0.3, 0.8, 0.2, 0.8));
          const int pages = plaster(SynthColor(0.85f, 0.82f, 0.72f));
          const int id = add_box(frame, 0, 0, top + 0.5f * thickness, hx, hy, 0.5f * thickness,
                                 pages, -1, cover, static_cast<float>(rng_.uniform(-0.2, 0.2)));
          scene_.boxes[id].materials[4] = cover;
          scene_.boxes[id].materials[0] = cover;
          top += thickness;
        }
      } else if (kind == 2) {
        const int body = object_material();
        add_cylinder(position, r, base, base + h, body,
                     rng_.chance(0.5) ? body : object_material());
        top = base + h;
      } else {
        add_sphere(Vector3f(position.x(), position.y(), base + r), r, object_material());
        top = base + 2 * r;
      }
      add_poi(Vector3f(position.x(), position.y(), 0.5f * (base + top)), Vector3f::Zero(),
              std::max(0.3f, 2.0f * radius), false);
      return;
    }
  }

  // --- Decals ---
  void place_poster() {
    for (int attempt = 0; attempt < 60; ++attempt) {
      const int face = rng_.integer(0, 3);
      const float length = wall_length(face);
      const float width = static_cast<float>(rng_.uniform(0.4, 1.4));
      const float height = static_cast<float>(rng_.uniform(0.4, 1.1));
      const float centre = static_cast<float>(rng_.uniform(1.2, 1.7));
      const float bottom = std::max(0.2f, centre - 0.5f * height);
      const float top = std::min(scene_.room.size.z() - 0.15f, bottom + height);
      if (length < width + 0.4f || top - bottom < 0.3f) continue;
      const float u0 = static_cast<float>(rng_.uniform(0.2, length - width - 0.2));
      const WallSpan span{face, u0, u0 + width, bottom, top};
      if (!span_free(span, 0.1f)) continue;
      spans_.push_back(span);
      Rng image_rng(rng_.next());
      scene_.images.push_back(make_poster_image(image_rng, width / (top - bottom)));
      SynthMaterial poster;
      poster.kind = Kind::kImage;
      poster.image = static_cast<int>(scene_.images.size()) - 1;
      const int material = add(poster);
      float border = 0.0f;
      int frame = -1;
      if (rng_.chance(0.75)) {
        border = static_cast<float>(rng_.uniform(0.02, 0.07));
        frame = rng_.chance(0.5) ? wood_material(0.5f, 0.03f)
                                 : plaster(any_colour(0.0, 0.6, 0.05, 0.95));
      }
      add_decal(face, Vector2f(u0, bottom), Vector2f(u0 + width, top), material, border, frame);
      add_poi(wall_point(face, u0 + 0.5f * width, 0.5f * (bottom + top), 0.0f), wall_normal(face),
              std::max(width, top - bottom), false);
      return;
    }
  }

  void place_rug() {
    const Vector3f& s = scene_.room.size;
    for (int attempt = 0; attempt < 30; ++attempt) {
      const float w = static_cast<float>(rng_.uniform(1.2, 2.6));
      const float d = static_cast<float>(rng_.uniform(0.8, 1.8));
      if (w > s.x() - 1.0f || d > s.y() - 1.0f) continue;
      const Vector2f min(static_cast<float>(rng_.uniform(0.5, s.x() - 0.5 - w)),
                         static_cast<float>(rng_.uniform(0.5, s.y() - 0.5 - d)));
      const Vector2f max = min + Vector2f(w, d);
      bool clear = true;
      for (const SynthDecal& decal : scene_.decals) {
        if (decal.face == 4 && min.x() < decal.max.x() && decal.min.x() < max.x() &&
            min.y() < decal.max.y() && decal.min.y() < max.y()) {
          clear = false;
        }
      }
      if (!clear) continue;
      SynthMaterial rug;
      rug.kind = Kind::kCarpet;
      rug.a = any_colour(0.3, 0.8, 0.2, 0.7);
      rug.b = rug.a * 0.7f;
      rug.c = any_colour(0.3, 0.8, 0.3, 0.9);
      rug.param = 1.0f;
      rug.scale_u = static_cast<float>(rng_.uniform(0.15, 0.4));
      SynthMaterial edge = rug;
      edge.a = rug.c;
      edge.b = rug.c * 0.8f;
      edge.param = 0.0f;
      add_decal(4, min, max, add(rug), static_cast<float>(rng_.uniform(0.05, 0.12)), add(edge));
      return;
    }
  }

  void place_lights(int count) {
    const Vector3f& s = scene_.room.size;
    const bool along_x = s.x() >= s.y();
    const SynthColor tint =
        rng_.chance(0.5) ? SynthColor(1.0f, 0.92f, 0.8f) : SynthColor(0.95f, 0.97f, 1.0f);
    const float power =
        2.4f * std::sqrt(s.x() * s.y() / 25.0f) / std::sqrt(static_cast<float>(count));
    SynthMaterial lamp;
    lamp.kind = Kind::kEmissive;
    lamp.a = tint * 1.4f;
    const int lamp_material = add(lamp);
    const int rim = plaster(SynthColor(0.6f, 0.6f, 0.6f));
    for (int k = 0; k < count; ++k) {
      const float t = (static_cast<float>(k) + 0.5f) / static_cast<float>(count);
      float x = along_x ? t * s.x() : 0.5f * s.x();
      float y = along_x ? 0.5f * s.y() : t * s.y();
      x += static_cast<float>(rng_.uniform(-0.3, 0.3));
      y += static_cast<float>(rng_.uniform(-0.3, 0.3));
      SynthLight light;
      light.position = Vector3f(x, y, s.z() - 0.15f);
      light.intensity = tint * power;
      scene_.lights.push_back(light);
      const float half = static_cast<float>(rng_.uniform(0.15, 0.3));
      add_decal(5, Vector2f(x - half, y - half), Vector2f(x + half, y + half), lamp_material, 0.03f,
                rim);
    }
  }

  SynthScene& scene_;
  Rng rng_;
  std::vector<Footprint> footprints_;
  std::vector<WallSpan> spans_;
  std::vector<Support> supports_;
};

}  // namespace

}  // namespace synth

bool SynthScene::is_free(const Eigen::Vector3d& point, double margin) const {
  const Eigen::Vector3f p = point.cast<float>();
  const float m = static_cast<float>(margin);
  for (int a = 0; a < 3; ++a) {
    if (p[a] < m || p[a] > room.size[a] - m) return false;
  }
  for (const SynthBox& b : boxes) {
    const float dx = p.x() - b.centre.x();
    const float dy = p.y() - b.centre.y();
    const float c = std::cos(b.yaw);
    const float s = std::sin(b.yaw);
    const float lx = c * dx + s * dy;
    const float ly = -s * dx + c * dy;
    if (std::abs(lx) < b.half.x() + m && std::abs(ly) < b.half.y() + m &&
        std::abs(p.z() - b.centre.z()) < b.half.z() + m) {
      return false;
    }
  }
  for (const SynthCylinder& c : cylinders) {
    if ((p.head<2>() - c.centre).norm() < c.radius + m && p.z() > c.z_min - m &&
        p.z() < c.z_max + m) {
      return false;
    }
  }
  for (const SynthSphere& s : spheres) {
    if ((p - s.centre).norm() < s.radius + m) return false;
  }
  return true;
}

SynthScene make_synth_scene(const SynthOptions& options) {
  options.check();
  SynthScene scene;
  scene.options = options;
  synth::Builder(&scene, options.seed).build();
  if (options.shadows) synth::build_shadow_maps(&scene, options.threads);
  return scene;
}

}  // namespace rpr
