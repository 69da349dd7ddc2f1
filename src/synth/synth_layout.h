#pragma once
// Internals of the room layout (not part of the API), shared by synth_scene.cpp (the room shell:
// size, surfaces, door, windows, posters, rugs and lights), synth_furniture.cpp (furniture and the
// small objects on it and on the floor) and synth_posters.cpp (the poster bitmaps). One Builder
// makes a room from one random stream of options.seed; its pieces draw from that stream in the
// order build() calls them, so the split across files changes nothing in a room.

#include <cmath>
#include <vector>

#include "synth/synth_internal.h"
#include "util/constants.h"

namespace rpr::synth {

using Eigen::Vector2f;
using Eigen::Vector3f;
using Kind = SynthMaterial::Kind;

// pi as the float the layout computes with (util/constants.h is its home).
inline constexpr float kPiFloat = static_cast<float>(rpr::kPi);
static_assert(kPiFloat == 3.14159265f, "the rooms were drawn with this float");
inline constexpr uint64_t kLayoutStream = 1;

// A procedural poster or painting (abstract, landscape, Mondrian, notice, op art, marble) of
// width / height `aspect`, from its own generator (synth_posters.cpp).
SynthImage make_poster_image(Rng& rng, float aspect);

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

// Builds a room into a SynthScene: build() draws the room size and then places, in this order,
// surfaces, sky, door, windows, furniture, small objects, posters, rugs and lights. The small
// helpers are defined here (so that every file can inline them); the pieces are defined in
// synth_scene.cpp and synth_furniture.cpp.
class Builder {
 public:
  Builder(SynthScene* scene, uint64_t seed, const RoomConstraints* constraints)
      : scene_(*scene), rng_(seed, kLayoutStream), constraints_(constraints) {}
  void build();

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
  void make_room_materials();
  int accent_wall();
  void make_sky();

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
        return -0.5f * kPiFloat;
      case 1:
        return 0.5f * kPiFloat;
      case 2:
        return 0.0f;
      default:
        return kPiFloat;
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
    if (constraints_ != nullptr) {
      const float clear = constraints_->clearance;
      for (const Vector3f& camera : cameras_) {
        if (camera.x() > f.min.x() - clear && camera.x() < f.max.x() + clear &&
            camera.y() > f.min.y() - clear && camera.y() < f.max.y() + clear) {
          return false;
        }
      }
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
  void place_door();
  void place_window();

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
  bool find_wall_place(float width, float depth, float height, Frame2* frame, int* face_out);
  bool find_floor_place(float hx, float hy, float gap, Frame2* frame);
  void bookshelf();
  void cabinet(bool wardrobe);
  void television(const Frame2& frame, float width, float depth, float top);
  void sofa(bool against_wall);
  void table(bool low);
  void round_table();
  void lamp();
  void plant();
  void crates();
  void place_furniture(int count);

  // --- Small objects ---
  void place_small_object();

  // --- Decals ---
  void place_poster();
  void place_rug();
  void place_lights(int count);

  SynthScene& scene_;
  Rng rng_;
  const RoomConstraints* constraints_;  // null: a room of the generator's own paths
  std::vector<Vector3f> cameras_;       // constraints' cameras in the room frame
  std::vector<Footprint> footprints_;
  std::vector<WallSpan> spans_;
  std::vector<Support> supports_;
};

}  // namespace rpr::synth
