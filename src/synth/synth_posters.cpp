// Poster bitmaps of the synthetic rooms: procedural paintings with high-frequency structure
// (abstract shapes, landscapes, Mondrian grids, notices, op art, marble), one generator each.
#include <algorithm>
#include <cmath>

#include "synth/synth_layout.h"

namespace rpr::synth {

namespace {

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
  canvas.paint(
      [&](float, float, const SynthColor&) -> SynthColor { return SynthColor(background); });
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
    const float angle = static_cast<float>(rng.uniform(0, kPiFloat));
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
    if (x < 0.05f || x > 0.95f) return SynthColor(paper);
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
    if (y < 0.2f || y > 0.95f || fract(line) > 0.55f) return SynthColor(paper);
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

}  // namespace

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

}  // namespace rpr::synth
