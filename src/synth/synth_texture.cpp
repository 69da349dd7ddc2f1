// Procedural textures of the synthetic scenes: each is a function of surface coordinates in
// metres, so any view of a surface point sees the same albedo (Lambertian, view-independent).
#include <algorithm>
#include <cmath>

#include "synth/synth_internal.h"

namespace rpr::synth {

namespace {

using Kind = SynthMaterial::Kind;

SynthColor mix(const SynthColor& a, const SynthColor& b, float t) { return a + (b - a) * t; }

SynthColor plaster(const SynthMaterial& m, float u, float v) {
  const float low = fbm(u * 1.3f, v * 1.3f, m.seed, 2);
  const float grain = value_noise(u * 45.0f, v * 45.0f, m.seed + 7u);
  return mix(m.a, m.b, 0.25f * smooth(low)) * (0.93f + 0.1f * low + 0.06f * (grain - 0.5f));
}

SynthColor tiles(const SynthMaterial& m, float u, float v) {
  const float su = m.scale_u;
  const float sv = m.scale_v;
  const int row = floor_int(v / sv);
  const float uu = u / su + m.param * static_cast<float>(row & 1);
  const int column = floor_int(uu);
  const float fu = (uu - static_cast<float>(column)) * su;
  const float fv = (v / sv - static_cast<float>(row)) * sv;
  const float grout = m.param2;
  if (fu < grout || fv < grout) {
    return m.b * (0.9f + 0.2f * value_noise(u * 60.0f, v * 60.0f, m.seed + 3u));
  }
  const uint32_t h = hash2(column, row, m.seed);
  const float shade = 0.84f + 0.3f * unit(h);
  const SynthColor base = unit(hash32(h)) < 0.12f ? m.c : m.a;
  const float cloud = value_noise(u * 6.0f, v * 6.0f, m.seed + 11u);
  return base * (shade * (0.92f + 0.16f * cloud));
}

SynthColor wood(const SynthMaterial& m, float u, float v) {
  const float length = m.scale_u;
  const float width = m.scale_v;
  const int row = floor_int(v / width);
  const float offset = hash_unit(row, 17, m.seed) * length;
  const float uu = u + offset;
  const int plank = floor_int(uu / length);
  const float lu = uu - static_cast<float>(plank) * length;
  const float lv = v - static_cast<float>(row) * width;
  if (lu < 0.004f || lv < 0.003f) return m.a * 0.3f;
  const uint32_t h = hash2(plank, row, m.seed + 1u);
  const float tint = 0.78f + 0.38f * unit(h);
  const float warp = fbm(uu * 0.7f, lv * 4.0f + static_cast<float>(row) * 3.1f, m.seed + 5u, 2);
  const float rings = 0.5f + 0.5f * std::sin(lv * 70.0f + 9.0f * warp + unit(h) * 6.0f);
  const float fine = value_noise(uu * 3.0f, lv * 140.0f, m.seed + 9u);
  return mix(m.a, m.b, 0.55f * rings + 0.45f * fine) * tint;
}

SynthColor carpet(const SynthMaterial& m, float u, float v) {
  const float mottle = fbm(u * 2.5f, v * 2.5f, m.seed, 2);
  const float fibre = hash_unit(floor_int(u * 160.0f), floor_int(v * 160.0f), m.seed + 2u);
  SynthColor colour = mix(m.a, m.b, mottle) * (0.86f + 0.28f * fibre);
  if (m.param > 0.0f) {
    const float s = m.scale_u;
    const float du = std::abs(fract(u / s) - 0.5f);
    const float dv = std::abs(fract(v / s) - 0.5f);
    const float d = du + dv;
    if (d < 0.22f || (d > 0.34f && d < 0.38f)) colour = mix(colour, m.c, 0.75f);
  }
  return colour;
}

SynthColor stripes(const SynthMaterial& m, float u, float v) {
  const float s = fract(u / m.scale_u);
  SynthColor colour = s < 0.5f ? m.a : m.b;
  if (s > 0.5f && s < 0.53f) colour = m.c;
  if (s < 0.5f) {
    // A small motif of dots in the light stripes.
    const float pu = (s - 0.25f) * m.scale_u;
    const float pv = (fract(v / (0.5f * m.scale_u)) - 0.5f) * 0.5f * m.scale_u;
    if (pu * pu + pv * pv < 0.012f * 0.012f) colour = m.c;
  }
  const float grain = value_noise(u * 40.0f, v * 40.0f, m.seed);
  return colour * (0.95f + 0.08f * grain);
}

SynthColor checker(const SynthMaterial& m, float u, float v) {
  const int k = floor_int(u / m.scale_u) + floor_int(v / m.scale_u);
  const float grain = value_noise(u * 30.0f, v * 30.0f, m.seed);
  return ((k & 1) ? m.a : m.b) * (0.93f + 0.12f * grain);
}

SynthColor books(const SynthMaterial& m, float u, float v) {
  constexpr float kBoard = 0.025f;
  const int row = floor_int(v / m.scale_v);
  const float lv = v - static_cast<float>(row) * m.scale_v;
  if (lv < kBoard) return m.c * (0.9f + 0.2f * value_noise(u * 8.0f, lv * 80.0f, m.seed));
  const int slot = floor_int(u / m.scale_u);
  const uint32_t h = hash2(slot, row, m.seed);
  const int per_slot = 1 + static_cast<int>(h % 3u);
  const float lu = (u / m.scale_u - static_cast<float>(slot)) * static_cast<float>(per_slot);
  const int sub = std::min(per_slot - 1, floor_int(lu));
  const uint32_t book = hash2(slot * 4 + sub, row, m.seed + 1u);
  const float f = lu - static_cast<float>(sub);
  const float top = kBoard + (m.scale_v - kBoard) * (0.55f + 0.4f * unit(hash32(book)));
  const SynthColor back = m.b * 0.25f;
  if (unit(h >> 3) < 0.07f || lv > top || f < 0.04f) return back;
  const SynthColor cover =
      to_linear(hsv(unit(book), 0.25f + 0.5f * unit(book >> 5), 0.25f + 0.55f * unit(book >> 11)));
  const float rel = (lv - kBoard) / (top - kBoard);
  if (std::abs(rel - 0.72f) < 0.05f && (book & 1u)) return SynthColor(0.8f, 0.75f, 0.6f);
  if (std::abs(rel - 0.2f) < 0.02f && (book & 2u)) return cover * 0.4f;
  return cover * (0.85f + 0.15f * std::sin(f * 3.14159f));
}

SynthColor panels(const SynthMaterial& m, float u, float v) {
  const float su = m.scale_u;
  const float sv = m.scale_v;
  const int i = floor_int(u / su);
  const int j = floor_int(v / sv);
  const float lu = u - static_cast<float>(i) * su;
  const float lv = v - static_cast<float>(j) * sv;
  constexpr float kGap = 0.008f;
  if (lu < kGap || lv < kGap) return m.b;
  const float ku = lu - 0.5f * su;
  const float kv = lv - 0.8f * sv;
  if (ku * ku + kv * kv < 0.016f * 0.016f) return m.c;
  const float inset = std::min(std::min(lu, su - lu), std::min(lv, sv - lv));
  const float bevel = (inset > 0.035f && inset < 0.045f) ? 0.8f : 1.0f;
  const float grain = fbm(u * 3.0f, v * 25.0f, m.seed, 2);
  return m.a * (bevel * (0.9f + 0.2f * grain));
}

SynthColor fabric(const SynthMaterial& m, float u, float v) {
  const float k = 6.2831853f / m.scale_u;
  const float weave = 0.5f + 0.25f * (std::sin(u * k) + std::sin(v * k));
  SynthColor colour =
      m.a * ((0.85f + 0.2f * weave) * (0.9f + 0.2f * fbm(u * 2.0f, v * 2.0f, m.seed, 2)));
  if (m.param > 0.0f) {
    const float period = m.scale_u * 25.0f;
    if (fract(u / period) < 0.14f || fract(v / period) < 0.14f) colour = mix(colour, m.b, 0.55f);
  }
  return colour;
}

SynthColor foliage(const SynthMaterial& m, float u, float v) {
  const float n = fbm(u * 14.0f, v * 14.0f, m.seed, 2);
  return mix(m.a, m.b, n) * (n > 0.47f ? 1.0f : 0.45f);
}

SynthColor image(const SynthScene& scene, const SynthMaterial& m, float u, float v) {
  const SynthImage& img = scene.images[m.image];
  const float x = clamp01(u) * static_cast<float>(img.width) - 0.5f;
  const float y = (1.0f - clamp01(v)) * static_cast<float>(img.height) - 0.5f;
  const int x0 = std::clamp(floor_int(x), 0, img.width - 1);
  const int y0 = std::clamp(floor_int(y), 0, img.height - 1);
  const int x1 = std::min(x0 + 1, img.width - 1);
  const int y1 = std::min(y0 + 1, img.height - 1);
  const float tx = clamp01(x - static_cast<float>(x0));
  const float ty = clamp01(y - static_cast<float>(y0));
  auto at = [&](int xx, int yy) {
    const float* p = &img.rgb[3 * (static_cast<size_t>(yy) * img.width + xx)];
    return SynthColor(p[0], p[1], p[2]);
  };
  return mix(mix(at(x0, y0), at(x1, y0), tx), mix(at(x0, y1), at(x1, y1), tx), ty);
}

}  // namespace

SynthColor hsv(float h, float s, float v) {
  h = fract(h) * 6.0f;
  const int i = std::min(5, floor_int(h));
  const float f = h - static_cast<float>(i);
  const float p = v * (1.0f - s);
  const float q = v * (1.0f - s * f);
  const float t = v * (1.0f - s * (1.0f - f));
  switch (i) {
    case 0:
      return {v, t, p};
    case 1:
      return {q, v, p};
    case 2:
      return {p, v, t};
    case 3:
      return {p, q, v};
    case 4:
      return {t, p, v};
    default:
      return {v, p, q};
  }
}

SynthColor to_linear(const SynthColor& srgb) {
  return {std::pow(srgb.x(), 2.2f), std::pow(srgb.y(), 2.2f), std::pow(srgb.z(), 2.2f)};
}

SynthColor material_albedo(const SynthScene& scene, const SynthMaterial& material, float u,
                           float v) {
  switch (material.kind) {
    case Kind::kPlaster:
      return plaster(material, u, v);
    case Kind::kTiles:
      return tiles(material, u, v);
    case Kind::kWood:
      return wood(material, u, v);
    case Kind::kCarpet:
      return carpet(material, u, v);
    case Kind::kStripes:
      return stripes(material, u, v);
    case Kind::kChecker:
      return checker(material, u, v);
    case Kind::kBooks:
      return books(material, u, v);
    case Kind::kPanels:
      return panels(material, u, v);
    case Kind::kFabric:
      return fabric(material, u, v);
    case Kind::kFoliage:
      return foliage(material, u, v);
    case Kind::kImage:
      return image(scene, material, u, v);
    case Kind::kEmissive:
      return material.a;
    case Kind::kSky:
      return scene.sky_horizon;
  }
  return material.a;
}

SynthColor sky_radiance(const SynthScene& scene, const Eigen::Vector3f& direction) {
  const Eigen::Vector3f d = direction.normalized();
  const float azimuth = std::atan2(d.y(), d.x());
  const float elevation = std::asin(std::clamp(d.z(), -1.0f, 1.0f));
  const uint32_t seed = static_cast<uint32_t>(scene.options.seed * 2654435761u);
  // Distant hills: a silhouette over the azimuth (wrapped so that it is continuous).
  const float hill = 0.04f + 0.12f * fbm(std::cos(azimuth) * 2.5f + 10.0f,
                                         std::sin(azimuth) * 2.5f + 10.0f, seed, 4);
  if (elevation < 0.0f) {
    const float n =
        fbm(d.x() / (0.05f - d.z()) * 2.0f, d.y() / (0.05f - d.z()) * 2.0f, seed + 3u, 3);
    return SynthColor(0.16f, 0.22f, 0.08f) * (0.7f + 0.6f * n);
  }
  if (elevation < hill) {
    const float n = fbm(azimuth * 20.0f, elevation * 60.0f, seed + 5u, 3);
    return SynthColor(0.18f, 0.25f, 0.3f) * (0.8f + 0.4f * n);
  }
  const float t = std::sqrt(clamp01(elevation / 1.5708f));
  SynthColor sky = scene.sky_horizon + (scene.sky_zenith - scene.sky_horizon) * t;
  const float k = 1.0f / (d.z() + 0.15f);
  const float cloud = fbm(d.x() * k * 1.5f, d.y() * k * 1.5f, seed + 9u, 4);
  const float cover = clamp01((cloud - 0.5f) * 3.0f);
  return sky + (SynthColor(1.0f, 1.0f, 1.0f) - sky) * (0.8f * cover);
}

}  // namespace rpr::synth
