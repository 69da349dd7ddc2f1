// Furniture of the synthetic rooms (bookshelves, cabinets and wardrobes, a television, sofas,
// tables, lamps, plants, crates), against the walls and in the room, and the small objects on
// tables, cabinets and the floor. Every piece draws from the room's one random stream (see
// synth_layout.h).
#include <algorithm>
#include <cmath>

#include "synth/synth_layout.h"

namespace rpr::synth {

// A frame for a piece of width x depth against a wall (its back to the wall, front +y), or
// nothing when no free place was found.
bool Builder::find_wall_place(float width, float depth, float height, Frame2* frame,
                              int* face_out) {
  for (int attempt = 0; attempt < 60; ++attempt) {
    const int face = rng_.integer(0, 3);
    const float length = wall_length(face);
    if (length < width + 0.2f) continue;
    const float u = static_cast<float>(rng_.uniform(0.1 + 0.5 * width, length - 0.1 - 0.5 * width));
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

bool Builder::find_floor_place(float hx, float hy, float gap, Frame2* frame) {
  const Vector3f& s = scene_.room.size;
  for (int attempt = 0; attempt < 60; ++attempt) {
    Frame2 f{Vector2f(static_cast<float>(rng_.uniform(0.5, s.x() - 0.5)),
                      static_cast<float>(rng_.uniform(0.5, s.y() - 0.5))),
             static_cast<float>(rng_.uniform(0, kPiFloat))};
    if (rng_.chance(0.5)) f.yaw = rng_.chance(0.5) ? 0.0f : 0.5f * kPiFloat;
    const Footprint print = footprint_of(f, hx, hy);
    if (!floor_free(print, gap)) continue;
    footprints_.push_back(print);
    *frame = f;
    return true;
  }
  return false;
}

void Builder::bookshelf() {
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
  add_box(frame, 0, 0, 0.5f * height, 0.5f * width, 0.5f * depth, 0.5f * height, body, add(books));
  add_poi(Vector3f(frame.origin.x(), frame.origin.y(), 0.5f * height) +
              0.5f * depth * wall_normal(face),
          wall_normal(face), std::max(width, height), false);
}

void Builder::cabinet(bool wardrobe) {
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

void Builder::television(const Frame2& frame, float width, float depth, float top) {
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

void Builder::sofa(bool against_wall) {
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

void Builder::table(bool low) {
  const float width = static_cast<float>(low ? rng_.uniform(0.8, 1.3) : rng_.uniform(1.0, 1.8));
  const float depth = static_cast<float>(low ? rng_.uniform(0.5, 0.7) : rng_.uniform(0.6, 1.0));
  const float height = static_cast<float>(low ? rng_.uniform(0.4, 0.48) : rng_.uniform(0.72, 0.78));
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
  supports_.push_back({frame.origin, Vector2f(0.5f * width, 0.5f * depth), frame.yaw, height, {}});
  if (chairs) {
    const int seat = rng_.chance(0.5) ? fabric_material() : object_material();
    const int count = rng_.integer(1, 2);
    for (int k = 0; k < count; ++k) {
      const float side = k == 0 ? 1.0f : -1.0f;
      const float along = static_cast<float>(rng_.uniform(-0.25, 0.25)) * width;
      Frame2 chair{frame.to_world(along, side * (0.5f * depth + 0.3f)),
                   frame.yaw + (side > 0 ? kPiFloat : 0.0f)};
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

void Builder::round_table() {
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
  add_poi(Vector3f(frame.origin.x(), frame.origin.y(), height), Vector3f::Zero(), 2 * radius, true);
}

void Builder::lamp() {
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

void Builder::plant() {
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

void Builder::crates() {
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

void Builder::place_furniture(int count) {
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

void Builder::place_small_object() {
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
    const Frame2 frame{position, static_cast<float>(rng_.uniform(0, kPiFloat))};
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
        const int id = add_box(frame, 0, 0, top + 0.5f * thickness, hx, hy, 0.5f * thickness, pages,
                               -1, cover, static_cast<float>(rng_.uniform(-0.2, 0.2)));
        scene_.boxes[id].materials[4] = cover;
        scene_.boxes[id].materials[0] = cover;
        top += thickness;
      }
    } else if (kind == 2) {
      const int body = object_material();
      add_cylinder(position, r, base, base + h, body, rng_.chance(0.5) ? body : object_material());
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

}  // namespace rpr::synth
