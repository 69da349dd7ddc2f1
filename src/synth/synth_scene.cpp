// The room shell of the synthetic rooms: room size and surface materials, the sky, a door,
// windows, posters and paintings on the walls, rugs, ceiling lamps and point lights; and the
// scene's free-space test. Furniture and objects are in synth_furniture.cpp, the poster bitmaps
// in synth_posters.cpp. Every choice comes from one random stream of options.seed.
#include <algorithm>
#include <cmath>

#include "synth/synth_layout.h"

namespace rpr {

namespace synth {

void Builder::build() {
  const SynthOptions& o = scene_.options;
  Vector3f& size = scene_.room.size;
  size.x() = static_cast<float>(rng_.uniform(o.room_min_side, o.room_max_side));
  size.y() = static_cast<float>(rng_.uniform(o.room_min_side, o.room_max_side));
  size.z() = static_cast<float>(rng_.uniform(o.room_min_height, o.room_max_height));
  if (constraints_ != nullptr) {
    size = size.cwiseMax(constraints_->min_size);
    for (const Vector3f& camera : constraints_->cameras)
      cameras_.push_back(camera + Vector3f(0.5f * size.x(), 0.5f * size.y(), 0.0f));
  }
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

void Builder::make_room_materials() {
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

int Builder::accent_wall() {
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

void Builder::make_sky() {
  scene_.sky_horizon = colour(0.52, 0.6, 0.05, 0.25, 0.85, 1.0) * 1.2f;
  scene_.sky_zenith = colour(0.55, 0.65, 0.35, 0.7, 0.6, 0.9) * 1.1f;
}

void Builder::place_door() {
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

void Builder::place_window() {
  SynthMaterial sky;
  sky.kind = Kind::kSky;
  const int sky_material = add(sky);
  const int frame = plaster(colour(0, 1, 0, 0.08, 0.8, 0.97));
  for (int attempt = 0; attempt < 50; ++attempt) {
    const int face = rng_.integer(0, 3);
    const float length = wall_length(face);
    const float width = static_cast<float>(rng_.uniform(0.8, 1.6));
    const float bottom = static_cast<float>(rng_.uniform(0.85, 1.0));
    const float top =
        std::min(bottom + static_cast<float>(rng_.uniform(1.0, 1.4)), scene_.room.size.z() - 0.25f);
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

void Builder::place_poster() {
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
      frame =
          rng_.chance(0.5) ? wood_material(0.5f, 0.03f) : plaster(any_colour(0.0, 0.6, 0.05, 0.95));
    }
    add_decal(face, Vector2f(u0, bottom), Vector2f(u0 + width, top), material, border, frame);
    add_poi(wall_point(face, u0 + 0.5f * width, 0.5f * (bottom + top), 0.0f), wall_normal(face),
            std::max(width, top - bottom), false);
    return;
  }
}

void Builder::place_rug() {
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

void Builder::place_lights(int count) {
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

void build_room(SynthScene* scene, const RoomConstraints* constraints) {
  Builder(scene, scene->options.seed, constraints).build();
}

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
  synth::build_room(&scene, nullptr);
  if (options.shadows) synth::build_shadow_maps(&scene, options.threads);
  return scene;
}

}  // namespace rpr
