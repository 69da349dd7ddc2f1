// Analytic ray casting of the synthetic scenes: the room (a box seen from inside), yaw-rotated
// boxes, vertical cylinders and spheres. Objects are culled per 16x16 pixel tile by the image
// rectangle of their projected bounding box, so the cost follows what is visible. Colour and
// depth of a pixel come from the ray through its centre; texture anti-aliasing takes extra
// samples on the tangent plane of the hit surface only, never on other surfaces.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "synth/synth_internal.h"
#include "util/parallel.h"

namespace rpr::synth {

namespace {

using Eigen::Vector3f;
using Kind = SynthMaterial::Kind;

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kEpsilon = 1e-4f;
constexpr int kTile = 16;
constexpr int kShadowMapResolution = 512;

struct BoxData {
  float cx, cy, cz, hx, hy, hz, c, s;
};
struct CylinderData {
  float x, y, r, z0, z1;
};
struct SphereData {
  float x, y, z, r;
};

// The first surface along a ray: object -1 is the room (face 0..5), else an index into the
// tracer's objects (boxes, then cylinders, then spheres).
struct Hit {
  float t = kInf;
  int object = -1;
  int face = 0;
};

// A surface point's material and texture coordinates.
struct SurfaceSample {
  int material = 0;
  float u = 0.0f;
  float v = 0.0f;
};

struct ScreenRect {
  bool visible = false;
  float u0 = 0, v0 = 0, u1 = 0, v1 = 0;
};

class Tracer {
 public:
  explicit Tracer(const SynthScene& scene) : scene_(scene) {
    const Vector3f& size = scene.room.size;
    room_ = {size.x(), size.y(), size.z()};
    for (const SynthBox& b : scene.boxes) {
      boxes_.push_back({b.centre.x(), b.centre.y(), b.centre.z(), b.half.x(), b.half.y(),
                        b.half.z(), std::cos(b.yaw), std::sin(b.yaw)});
      const float c = std::abs(boxes_.back().c);
      const float s = std::abs(boxes_.back().s);
      const Vector3f extent(c * b.half.x() + s * b.half.y(), s * b.half.x() + c * b.half.y(),
                            b.half.z());
      lower_.push_back(b.centre - extent);
      upper_.push_back(b.centre + extent);
    }
    for (const SynthCylinder& c : scene.cylinders) {
      cylinders_.push_back({c.centre.x(), c.centre.y(), c.radius, c.z_min, c.z_max});
      lower_.emplace_back(c.centre.x() - c.radius, c.centre.y() - c.radius, c.z_min);
      upper_.emplace_back(c.centre.x() + c.radius, c.centre.y() + c.radius, c.z_max);
    }
    for (const SynthSphere& s : scene.spheres) {
      spheres_.push_back({s.centre.x(), s.centre.y(), s.centre.z(), s.radius});
      lower_.push_back(s.centre - Vector3f::Constant(s.radius));
      upper_.push_back(s.centre + Vector3f::Constant(s.radius));
    }
    for (size_t i = 0; i < scene.decals.size(); ++i)
      face_decals_[scene.decals[i].face].push_back(i);
  }

  int object_count() const { return static_cast<int>(lower_.size()); }

  // Image rectangle covered by object i's bounding box (conservative), or not visible.
  ScreenRect project(int i, const TraceCamera& camera) const {
    ScreenRect rect;
    rect.u0 = rect.v0 = kInf;
    rect.u1 = rect.v1 = -kInf;
    int behind = 0;
    for (int k = 0; k < 8; ++k) {
      const Vector3f corner((k & 1) ? upper_[i].x() : lower_[i].x(),
                            (k & 2) ? upper_[i].y() : lower_[i].y(),
                            (k & 4) ? upper_[i].z() : lower_[i].z());
      const Vector3f q = camera.rotation.transpose() * (corner - camera.centre);
      if (q.z() <= 1e-3f) {
        ++behind;
        continue;
      }
      const float u = camera.fx * q.x() / q.z() + camera.cx;
      const float v = camera.fy * q.y() / q.z() + camera.cy;
      rect.u0 = std::min(rect.u0, u);
      rect.u1 = std::max(rect.u1, u);
      rect.v0 = std::min(rect.v0, v);
      rect.v1 = std::max(rect.v1, v);
    }
    if (behind == 8) return rect;
    rect.visible = true;
    if (behind > 0) {  // straddles the camera plane: may cover any pixel
      rect.u0 = rect.v0 = -kInf;
      rect.u1 = rect.v1 = kInf;
    } else {
      rect.u0 -= 1.0f;
      rect.v0 -= 1.0f;
      rect.u1 += 1.0f;
      rect.v1 += 1.0f;
    }
    return rect;
  }

  // Candidate objects per tile, as offsets into one flat list.
  void cull(const TraceCamera& camera, std::vector<int>* offsets, std::vector<int>* objects) const {
    const int tiles_x = (camera.width + kTile - 1) / kTile;
    const int tiles_y = (camera.height + kTile - 1) / kTile;
    std::vector<ScreenRect> rects(object_count());
    for (int i = 0; i < object_count(); ++i) rects[i] = project(i, camera);
    offsets->assign(1, 0);
    objects->clear();
    for (int ty = 0; ty < tiles_y; ++ty) {
      for (int tx = 0; tx < tiles_x; ++tx) {
        const float u0 = static_cast<float>(tx * kTile);
        const float v0 = static_cast<float>(ty * kTile);
        for (int i = 0; i < object_count(); ++i) {
          const ScreenRect& r = rects[i];
          if (r.visible && r.u1 >= u0 && r.u0 <= u0 + kTile && r.v1 >= v0 && r.v0 <= v0 + kTile) {
            objects->push_back(i);
          }
        }
        offsets->push_back(static_cast<int>(objects->size()));
      }
    }
  }

  Hit trace(const Vector3f& o, const Vector3f& d, const int* candidates, int count) const {
    Hit hit;
    for (int a = 0; a < 3; ++a) {  // the room seen from inside: the nearest exit plane
      float t = kInf;
      int face = 0;
      if (d[a] > 0.0f) {
        t = (room_[a] - o[a]) / d[a];
        face = 2 * a + 1;
      } else if (d[a] < 0.0f) {
        t = -o[a] / d[a];
        face = 2 * a;
      }
      if (t < hit.t) {
        hit.t = t;
        hit.face = face;
      }
    }
    const int boxes = static_cast<int>(boxes_.size());
    const int cylinders = static_cast<int>(cylinders_.size());
    for (int k = 0; k < count; ++k) {
      const int i = candidates[k];
      if (i < boxes) {
        hit_box(i, o, d, &hit);
      } else if (i < boxes + cylinders) {
        hit_cylinder(i, o, d, &hit);
      } else {
        hit_sphere(i, o, d, &hit);
      }
    }
    return hit;
  }

  // Outward normal of the hit surface at p (world).
  Vector3f normal(const Hit& hit, const Vector3f& p) const {
    const int boxes = static_cast<int>(boxes_.size());
    const int cylinders = static_cast<int>(cylinders_.size());
    if (hit.object < 0) {
      Vector3f n = Vector3f::Zero();
      n[hit.face / 2] = (hit.face % 2 == 0) ? 1.0f : -1.0f;  // the room faces inwards
      return n;
    }
    if (hit.object < boxes) {
      const BoxData& b = boxes_[hit.object];
      const float sign = (hit.face % 2 == 0) ? -1.0f : 1.0f;
      const int axis = hit.face / 2;
      if (axis == 2) return Vector3f(0, 0, sign);
      const float lx = axis == 0 ? sign : 0.0f;
      const float ly = axis == 1 ? sign : 0.0f;
      return Vector3f(b.c * lx - b.s * ly, b.s * lx + b.c * ly, 0.0f);
    }
    if (hit.object < boxes + cylinders) {
      const CylinderData& c = cylinders_[hit.object - boxes];
      if (hit.face == 1) return Vector3f(0, 0, 1);
      if (hit.face == 2) return Vector3f(0, 0, -1);
      return Vector3f(p.x() - c.x, p.y() - c.y, 0.0f).normalized();
    }
    const SphereData& s = spheres_[hit.object - boxes - cylinders];
    return Vector3f(p.x() - s.x, p.y() - s.y, p.z() - s.z).normalized();
  }

  // Material and texture coordinates of the hit surface at p (a point on or near it).
  SurfaceSample sample(const Hit& hit, const Vector3f& p) const {
    const int boxes = static_cast<int>(boxes_.size());
    const int cylinders = static_cast<int>(cylinders_.size());
    if (hit.object < 0) return room_sample(hit.face, p);
    if (hit.object < boxes) {
      const BoxData& b = boxes_[hit.object];
      const float px = p.x() - b.cx;
      const float py = p.y() - b.cy;
      const float lx = b.c * px + b.s * py + b.hx;
      const float ly = -b.s * px + b.c * py + b.hy;
      const float lz = p.z() - b.cz + b.hz;
      const int material = scene_.boxes[hit.object].materials[hit.face];
      SurfaceSample sample;
      float extent_u, extent_v;
      switch (hit.face / 2) {
        case 0:
          sample = {material, ly, lz};
          extent_u = 2 * b.hy;
          extent_v = 2 * b.hz;
          break;
        case 1:
          sample = {material, lx, lz};
          extent_u = 2 * b.hx;
          extent_v = 2 * b.hz;
          break;
        default:
          sample = {material, lx, ly};
          extent_u = 2 * b.hx;
          extent_v = 2 * b.hy;
          break;
      }
      // Faces -x and +y: u runs to the right as seen from outside (images read correctly).
      if (hit.face == 0 || hit.face == 3) sample.u = extent_u - sample.u;
      if (scene_.materials[material].kind == Kind::kImage) {  // stretched over the face
        sample.u /= extent_u;
        sample.v /= extent_v;
      }
      return sample;
    }
    if (hit.object < boxes + cylinders) {
      const SynthCylinder& c = scene_.cylinders[hit.object - boxes];
      const float dx = p.x() - c.centre.x();
      const float dy = p.y() - c.centre.y();
      if (hit.face == 0) {
        return {c.side_material, std::atan2(dy, dx) * c.radius, p.z() - c.z_min};
      }
      return {c.cap_material, dx + c.radius, dy + c.radius};
    }
    const SynthSphere& s = scene_.spheres[hit.object - boxes - cylinders];
    const Vector3f q = p - s.centre;
    const float elevation = std::asin(std::clamp(q.z() / q.norm(), -1.0f, 1.0f));
    return {s.material, std::atan2(q.y(), q.x()) * s.radius, elevation * s.radius};
  }

 private:
  SurfaceSample room_sample(int face, const Vector3f& p) const {
    float u, v;
    switch (face / 2) {
      case 0:
        u = p.y();
        v = p.z();
        break;
      case 1:
        u = p.x();
        v = p.z();
        break;
      default:
        u = p.x();
        v = p.y();
        break;
    }
    for (size_t index : face_decals_[face]) {
      const SynthDecal& decal = scene_.decals[index];
      if (u < decal.min.x() || u > decal.max.x() || v < decal.min.y() || v > decal.max.y())
        continue;
      const float edge = std::min(std::min(u - decal.min.x(), decal.max.x() - u),
                                  std::min(v - decal.min.y(), decal.max.y() - v));
      if (edge < decal.border && decal.border_material >= 0) return {decal.border_material, u, v};
      if (scene_.materials[decal.material].kind == Kind::kImage) {
        float iu = (u - decal.min.x()) / (decal.max.x() - decal.min.x());
        if (face == 1 || face == 2) iu = 1.0f - iu;  // u runs to the right as seen from inside
        return {decal.material, iu, (v - decal.min.y()) / (decal.max.y() - decal.min.y())};
      }
      return {decal.material, u - decal.min.x(), v - decal.min.y()};
    }
    return {scene_.room.materials[face], u, v};
  }

  void hit_box(int i, const Vector3f& o, const Vector3f& d, Hit* hit) const {
    const BoxData& b = boxes_[i];
    const float px = o.x() - b.cx;
    const float py = o.y() - b.cy;
    const float origin[3] = {b.c * px + b.s * py, -b.s * px + b.c * py, o.z() - b.cz};
    const float dir[3] = {b.c * d.x() + b.s * d.y(), -b.s * d.x() + b.c * d.y(), d.z()};
    const float half[3] = {b.hx, b.hy, b.hz};
    float t0 = 0.0f;
    float t1 = hit->t;
    int axis = -1;
    for (int a = 0; a < 3; ++a) {
      const float inv = 1.0f / dir[a];
      float ta = (-half[a] - origin[a]) * inv;
      float tb = (half[a] - origin[a]) * inv;
      if (ta > tb) std::swap(ta, tb);
      if (ta > t0) {
        t0 = ta;
        axis = a;
      }
      if (tb < t1) t1 = tb;
      if (t0 > t1) return;
    }
    if (axis < 0 || t0 <= kEpsilon || t0 >= hit->t) return;
    hit->t = t0;
    hit->object = i;
    hit->face = 2 * axis + (dir[axis] > 0.0f ? 0 : 1);
  }

  void hit_cylinder(int i, const Vector3f& o, const Vector3f& d, Hit* hit) const {
    const CylinderData& c = cylinders_[i - static_cast<int>(boxes_.size())];
    const float ox = o.x() - c.x;
    const float oy = o.y() - c.y;
    const float a = d.x() * d.x() + d.y() * d.y();
    const float b = ox * d.x() + oy * d.y();
    const float k = ox * ox + oy * oy - c.r * c.r;
    if (a > 0.0f) {
      const float disc = b * b - a * k;
      if (disc >= 0.0f) {
        const float t = (-b - std::sqrt(disc)) / a;
        const float z = o.z() + t * d.z();
        if (t > kEpsilon && t < hit->t && z >= c.z0 && z <= c.z1) {
          hit->t = t;
          hit->object = i;
          hit->face = 0;
        }
      }
    }
    if (d.z() != 0.0f) {
      const bool from_above = o.z() > c.z1;
      const float plane = from_above ? c.z1 : c.z0;
      if (from_above || o.z() < c.z0) {
        const float t = (plane - o.z()) / d.z();
        const float x = ox + t * d.x();
        const float y = oy + t * d.y();
        if (t > kEpsilon && t < hit->t && x * x + y * y <= c.r * c.r) {
          hit->t = t;
          hit->object = i;
          hit->face = from_above ? 1 : 2;
        }
      }
    }
  }

  void hit_sphere(int i, const Vector3f& o, const Vector3f& d, Hit* hit) const {
    const SphereData& s = spheres_[i - static_cast<int>(boxes_.size() + cylinders_.size())];
    const float ox = o.x() - s.x;
    const float oy = o.y() - s.y;
    const float oz = o.z() - s.z;
    const float a = d.squaredNorm();
    const float b = ox * d.x() + oy * d.y() + oz * d.z();
    const float k = ox * ox + oy * oy + oz * oz - s.r * s.r;
    const float disc = b * b - a * k;
    if (disc < 0.0f) return;
    const float t = (-b - std::sqrt(disc)) / a;
    if (t > kEpsilon && t < hit->t) {
      hit->t = t;
      hit->object = i;
      hit->face = 0;
    }
  }

  const SynthScene& scene_;
  std::array<float, 3> room_{};
  std::vector<BoxData> boxes_;
  std::vector<CylinderData> cylinders_;
  std::vector<SphereData> spheres_;
  std::vector<Vector3f> lower_, upper_;  // world bounding boxes of all objects
  std::array<std::vector<size_t>, 6> face_decals_;
};

// Fraction of light `l` reaching p (with outward normal n): 2x2 bilinear filtering of the depth
// comparisons in the light's shadow cube map.
float shadow_factor(const SynthShadowMap& map, const Eigen::Matrix3f* faces, const Vector3f& light,
                    const Vector3f& p, const Vector3f& n) {
  const Vector3f d = p + 0.01f * n - light;
  int axis = 0;
  if (std::abs(d.y()) > std::abs(d[axis])) axis = 1;
  if (std::abs(d.z()) > std::abs(d[axis])) axis = 2;
  const int face = 2 * axis + (d[axis] < 0.0f ? 1 : 0);
  const Vector3f q = faces[face].transpose() * d;
  const float half = 0.5f * static_cast<float>(map.resolution);
  const float u = half * q.x() / q.z() + half - 0.5f;
  const float v = half * q.y() / q.z() + half - 0.5f;
  const int x0 = floor_int(u);
  const int y0 = floor_int(v);
  const float tx = u - static_cast<float>(x0);
  const float ty = v - static_cast<float>(y0);
  const float bias = 0.01f + 0.01f * q.z();
  const int last = map.resolution - 1;
  const std::vector<float>& depth = map.depth[face];
  auto lit = [&](int x, int y) {
    x = std::clamp(x, 0, last);
    y = std::clamp(y, 0, last);
    return depth[static_cast<size_t>(y) * map.resolution + x] + bias >= q.z() ? 1.0f : 0.0f;
  };
  return lerp(lerp(lit(x0, y0), lit(x0 + 1, y0), tx),
              lerp(lit(x0, y0 + 1), lit(x0 + 1, y0 + 1), tx), ty);
}

// 255 * x^(1/2.2) on [0, 1], tabulated.
class GammaTable {
 public:
  GammaTable() {
    for (int i = 0; i <= kSize; ++i) {
      table_[i] = 255.0f * std::pow(static_cast<float>(i) / kSize, 1.0f / 2.2f);
    }
  }
  float operator()(float x) const {
    const float s = clamp01(x) * kSize;
    const int i = std::min(kSize - 1, static_cast<int>(s));
    return lerp(table_[i], table_[i + 1], s - static_cast<float>(i));
  }

 private:
  static constexpr int kSize = 1024;
  std::array<float, kSize + 1> table_{};
};

// A soft shoulder above 0.8 instead of hard clipping (lamps, the sky).
float tone(float x) {
  constexpr float kKnee = 0.8f;
  if (x <= kKnee) return x;
  return kKnee + (1.0f - kKnee) * (1.0f - std::exp(-(x - kKnee) / (1.0f - kKnee)));
}

TraceCamera trace_camera(const SynthScene& scene, const Rigid3& world_from_cam) {
  const Camera camera = scene.options.camera();
  TraceCamera trace;
  trace.rotation = world_from_cam.rotation_matrix().cast<float>();
  trace.centre = world_from_cam.translation.cast<float>();
  trace.fx = static_cast<float>(camera.fx);
  trace.fy = static_cast<float>(camera.fy);
  trace.cx = static_cast<float>(camera.cx);
  trace.cy = static_cast<float>(camera.cy);
  trace.width = camera.width;
  trace.height = camera.height;
  return trace;
}

// Shades the pixels of one frame: lighting, texture sampling on the hit surface, and the camera
// model (exposure, vignetting, tone curve, gamma, sensor noise).
class FrameShader {
 public:
  FrameShader(const SynthScene& scene, const TraceCamera& camera, const Tracer& tracer, double gain,
              uint64_t noise_seed)
      : scene_(scene), options_(scene.options), camera_(camera), tracer_(tracer) {
    for (int f = 0; f < 6; ++f) faces_[f] = cube_face_rotation(f);
    shadows_ = options_.shadows && scene.shadow_maps.size() == scene.lights.size();
    SynthColor mean_light = SynthColor::Zero();
    for (const SynthLight& light : scene.lights) mean_light += light.intensity;
    if (!scene.lights.empty()) mean_light /= static_cast<float>(scene.lights.size());
    ambient_ = mean_light * static_cast<float>(options_.ambient);
    samples_ = options_.texture_samples >= 4 ? 4 : 1;
    step_u_ = camera.rotation.col(0) / camera.fx;
    step_v_ = camera.rotation.col(1) / camera.fy;
    gain_ = static_cast<float>(gain);
    frame_key_ = mix64(options_.seed ^ mix64(noise_seed + 0xF00D));
  }

  // Light arriving at p (outward normal n): ambient plus the point lights, with shadows.
  SynthColor irradiance(const Vector3f& p, const Vector3f& n) const {
    SynthColor light = ambient_ * (0.8f + 0.2f * n.z());
    for (size_t l = 0; l < scene_.lights.size(); ++l) {
      const Vector3f to_light = scene_.lights[l].position - p;
      const float distance2 = to_light.squaredNorm();
      const float cosine = n.dot(to_light) / std::sqrt(distance2);
      if (cosine <= 0.0f) continue;
      const float visible =
          shadows_ ? shadow_factor(scene_.shadow_maps[l], faces_, scene_.lights[l].position, p, n)
                   : 1.0f;
      light += scene_.lights[l].intensity * (visible * cosine / (1.0f + 0.25f * distance2));
    }
    return light;
  }

  // Radiance towards the camera along ray d hitting `hit` at p: the surface's texture averaged
  // over sub-pixel rays that meet the hit surface's tangent plane (never other surfaces).
  SynthColor surface_radiance(const Hit& hit, const Vector3f& p, const Vector3f& d,
                              const SurfaceSample& centre) const {
    Vector3f n = tracer_.normal(hit, p);
    if (n.dot(d) > 0.0f) n = -n;
    const SynthColor light = irradiance(p, n);
    const Kind kind = scene_.materials[centre.material].kind;
    // Plaster, lamps and leaves have no detail at pixel scale: one sample suffices.
    const bool smooth = kind == Kind::kPlaster || kind == Kind::kEmissive || kind == Kind::kFoliage;
    const int taken = smooth ? 1 : samples_;
    const float nd = n.dot(d);
    SynthColor radiance = SynthColor::Zero();
    for (int s = 0; s < taken; ++s) {
      SurfaceSample sample = centre;
      if (taken > 1) {
        const Vector3f ds = d + kOffsets[s][0] * step_u_ + kOffsets[s][1] * step_v_;
        const float nds = n.dot(ds);
        if (nds * nd > 0.0f) {
          const float ts = n.dot(p - camera_.centre) / nds;
          if (ts > 0.0f && ts < 2.0f * hit.t)
            sample = tracer_.sample(hit, camera_.centre + ts * ds);
        }
      }
      const SynthMaterial& material = scene_.materials[sample.material];
      if (material.kind == Kind::kSky) {
        radiance += sky_radiance(scene_, d);
      } else if (material.kind == Kind::kEmissive) {
        radiance += material.a;
      } else {
        radiance += material_albedo(scene_, material, sample.u, sample.v).cwiseProduct(light);
      }
    }
    return radiance / static_cast<float>(taken);
  }

  // The camera model: 8-bit RGB of the radiance at pixel (col, row).
  void expose(const SynthColor& radiance, int col, int row, uint8_t* rgb) const {
    static const GammaTable gamma;
    const float du = (static_cast<float>(col) + 0.5f) / (0.5f * camera_.width) - 1.0f;
    const float dv = (static_cast<float>(row) + 0.5f) / (0.5f * camera_.height) - 1.0f;
    const float exposure =
        gain_ * (1.0f - static_cast<float>(options_.vignetting) * 0.5f * (du * du + dv * dv));
    const float noise = static_cast<float>(options_.noise);
    const uint64_t pixel = static_cast<uint64_t>(row) * camera_.width + col;
    for (int c = 0; c < 3; ++c) {
      float value = gamma(tone(exposure * radiance[c]));
      if (noise > 0.0f) {
        // Irwin-Hall sum of three uniforms (mean 1.5, std 0.5) from one hash per channel.
        const uint64_t b = mix64(frame_key_ ^ (pixel * 3 + c) * 0x9E3779B97F4A7C15ull);
        const float sum = static_cast<float>(b & 0xFFFFF) +
                          static_cast<float>((b >> 20) & 0xFFFFF) +
                          static_cast<float>((b >> 40) & 0xFFFFF);
        value += noise * 2.0f * (sum * (1.0f / 1048576.0f) - 1.5f);
      }
      rgb[c] = static_cast<uint8_t>(std::clamp(std::round(value), 0.0f, 255.0f));
    }
  }

 private:
  // Texture samples: a rotated grid inside the pixel (offsets in pixels).
  static constexpr float kOffsets[4][2] = {
      {-0.375f, -0.125f}, {0.125f, -0.375f}, {0.375f, 0.125f}, {-0.125f, 0.375f}};

  const SynthScene& scene_;
  const SynthOptions& options_;
  const TraceCamera& camera_;
  const Tracer& tracer_;
  Eigen::Matrix3f faces_[6];
  bool shadows_ = false;
  SynthColor ambient_;
  int samples_ = 1;
  Vector3f step_u_, step_v_;
  float gain_ = 1.0f;
  uint64_t frame_key_ = 0;
};

}  // namespace

Eigen::Matrix3f cube_face_rotation(int face) {
  const int axis = face / 2;
  Vector3f forward = Vector3f::Zero();
  forward[axis] = (face % 2 == 0) ? 1.0f : -1.0f;
  const Vector3f down = axis == 2 ? Vector3f(1, 0, 0) : Vector3f(0, 0, -1);
  Eigen::Matrix3f rotation;
  rotation.col(0) = down.cross(forward);
  rotation.col(1) = down;
  rotation.col(2) = forward;
  return rotation;
}

// One camera's view of the tracer: the objects culled per kTile x kTile screen tile, and the
// primary ray through a pixel's centre traced against its tile's list.
class TiledView {
 public:
  TiledView(const Tracer& tracer, const TraceCamera& camera)
      : tracer_(tracer), camera_(camera), tiles_x_((camera.width + kTile - 1) / kTile) {
    tracer.cull(camera, &offsets_, &objects_);
  }

  // The hit of pixel (row, col)'s ray; *direction gets the ray's direction (world, unnormalised:
  // unit depth along the optical axis).
  Hit trace(int row, int col, Vector3f* direction) const {
    const int tile = (row / kTile) * tiles_x_ + col / kTile;
    *direction = camera_.rotation *
                 Vector3f((static_cast<float>(col) + 0.5f - camera_.cx) / camera_.fx,
                          (static_cast<float>(row) + 0.5f - camera_.cy) / camera_.fy, 1.0f);
    return tracer_.trace(camera_.centre, *direction, objects_.data() + offsets_[tile],
                         offsets_[tile + 1] - offsets_[tile]);
  }

 private:
  const Tracer& tracer_;
  const TraceCamera& camera_;
  int tiles_x_;
  std::vector<int> offsets_, objects_;
};

std::vector<float> trace_depth(const SynthScene& scene, const TraceCamera& camera) {
  const Tracer tracer(scene);
  const TiledView view(tracer, camera);
  std::vector<float> depth(static_cast<size_t>(camera.width) * camera.height);
  for (int row = 0; row < camera.height; ++row) {
    for (int col = 0; col < camera.width; ++col) {
      Vector3f d;
      const Hit hit = view.trace(row, col, &d);
      depth[static_cast<size_t>(row) * camera.width + col] = hit.t;
    }
  }
  return depth;
}

void build_shadow_maps(SynthScene* scene, int threads) {
  scene->shadow_maps.assign(scene->lights.size(), SynthShadowMap{});
  const size_t tasks = scene->lights.size() * 6;
  parallel_for(tasks, threads, 1, [&](size_t begin, size_t end, int) {
    for (size_t task = begin; task < end; ++task) {
      const size_t light = task / 6;
      const int face = static_cast<int>(task % 6);
      TraceCamera camera;
      camera.rotation = cube_face_rotation(face);
      camera.centre = scene->lights[light].position;
      camera.fx = camera.fy = camera.cx = camera.cy = 0.5f * kShadowMapResolution;
      camera.width = camera.height = kShadowMapResolution;
      scene->shadow_maps[light].depth[face] = trace_depth(*scene, camera);
    }
  });
  for (SynthShadowMap& map : scene->shadow_maps) map.resolution = kShadowMapResolution;
}

}  // namespace rpr::synth

namespace rpr {

SynthRender render_synth_frame(const SynthScene& scene, const Rigid3& world_from_cam, double gain,
                               uint64_t noise_seed) {
  using namespace synth;
  const TraceCamera camera = trace_camera(scene, world_from_cam);
  const Tracer tracer(scene);
  const TiledView view(tracer, camera);
  const FrameShader shader(scene, camera, tracer, gain, noise_seed);
  const float near_mm = static_cast<float>(scene.options.near * 1000.0);
  const float far_mm = static_cast<float>(scene.options.far * 1000.0);

  SynthRender out;
  out.width = camera.width;
  out.height = camera.height;
  out.rgb.assign(static_cast<size_t>(camera.width) * camera.height * 3, 0);
  out.depth.assign(static_cast<size_t>(camera.width) * camera.height, kSynthNoDepth);
  for (int row = 0; row < camera.height; ++row) {
    for (int col = 0; col < camera.width; ++col) {
      Vector3f d;
      const Hit hit = view.trace(row, col, &d);
      const Vector3f p = camera.centre + hit.t * d;
      const SurfaceSample centre = tracer.sample(hit, p);
      const size_t pixel = static_cast<size_t>(row) * camera.width + col;
      SynthColor radiance;
      if (scene.materials[centre.material].kind == Kind::kSky) {
        radiance = sky_radiance(scene, d);  // at infinity: no depth; smooth: one sample
      } else {
        const float depth_mm = hit.t * 1000.0f;  // d has unit z in the camera: t is the z-depth
        if (depth_mm >= near_mm && depth_mm <= far_mm) {
          out.depth[pixel] = static_cast<uint16_t>(std::min(65534.0f, std::round(depth_mm)));
        }
        radiance = shader.surface_radiance(hit, p, d, centre);
      }
      shader.expose(radiance, col, row, &out.rgb[3 * pixel]);
    }
  }
  return out;
}

}  // namespace rpr
