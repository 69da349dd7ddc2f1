#pragma once
// Internals of the synthetic scene generator shared by synth_*.cpp (not part of the API):
// deterministic random numbers, hashing and value noise, texture evaluation and the ray tracer.

#include <cmath>
#include <cstdint>
#include <functional>
#include <vector>

#include "synth/synth.h"
#include "util/constants.h"

namespace rpr::synth {

// --- Random numbers --------------------------------------------------------------------------

// SplitMix64 finaliser: a good 64-bit mix.
inline uint64_t mix64(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// A small deterministic generator (SplitMix64). Its own uniform/normal, so that the same seed
// gives the same scene with any standard library.
class Rng {
 public:
  explicit Rng(uint64_t seed) : state_(mix64(seed)) {}
  // A generator for sub-stream `stream` of `seed` (scene layout, sequence k, ...).
  Rng(uint64_t seed, uint64_t stream) : state_(mix64(mix64(seed) ^ mix64(stream + 0x51ED))) {}

  uint64_t next() {
    state_ += 0x9E3779B97F4A7C15ull;
    uint64_t z = state_;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }  // [0, 1)
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  int integer(int lo, int hi) {  // inclusive range
    return lo + static_cast<int>(next() % static_cast<uint64_t>(hi - lo + 1));
  }
  bool chance(double p) { return uniform() < p; }
  double normal() {  // Box-Muller
    const double u1 = 1.0 - uniform();
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * kPi * u2);
  }
  uint32_t seed32() { return static_cast<uint32_t>(next() >> 32); }

 private:
  uint64_t state_;
};

// --- Hashing and noise for textures ----------------------------------------------------------

inline uint32_t hash32(uint32_t x) {
  x ^= x >> 16;
  x *= 0x7FEB352Du;
  x ^= x >> 15;
  x *= 0x846CA68Bu;
  x ^= x >> 16;
  return x;
}
inline uint32_t hash2(int32_t x, int32_t y, uint32_t seed) {
  return hash32(static_cast<uint32_t>(x) * 0x8DA6B343u ^ static_cast<uint32_t>(y) * 0xD8163841u ^
                seed * 0xCB1AB31Fu);
}
// Uniform in [0, 1) from a hash.
inline float unit(uint32_t h) { return static_cast<float>(h >> 8) * (1.0f / 16777216.0f); }
inline float hash_unit(int32_t x, int32_t y, uint32_t seed) { return unit(hash2(x, y, seed)); }

inline int floor_int(float x) {
  const int i = static_cast<int>(x);
  return i - (x < static_cast<float>(i));
}
inline float fract(float x) { return x - static_cast<float>(floor_int(x)); }
inline float smooth(float t) { return t * t * (3.0f - 2.0f * t); }
inline float lerp(float a, float b, float t) { return a + (b - a) * t; }
inline float clamp01(float x) { return x < 0.0f ? 0.0f : (x > 1.0f ? 1.0f : x); }

// Value noise in [0, 1) on the integer lattice, smoothly interpolated.
inline float value_noise(float x, float y, uint32_t seed) {
  const int ix = floor_int(x);
  const int iy = floor_int(y);
  const float tx = smooth(x - static_cast<float>(ix));
  const float ty = smooth(y - static_cast<float>(iy));
  const float a = hash_unit(ix, iy, seed);
  const float b = hash_unit(ix + 1, iy, seed);
  const float c = hash_unit(ix, iy + 1, seed);
  const float d = hash_unit(ix + 1, iy + 1, seed);
  return lerp(lerp(a, b, tx), lerp(c, d, tx), ty);
}

// Fractal sum of value noise, octaves doubling in frequency, normalised to [0, 1).
inline float fbm(float x, float y, uint32_t seed, int octaves) {
  float sum = 0.0f;
  float amplitude = 0.5f;
  float total = 0.0f;
  for (int i = 0; i < octaves; ++i) {
    sum += amplitude * value_noise(x, y, seed + 0x9E37u * static_cast<uint32_t>(i));
    total += amplitude;
    x = x * 2.03f + 17.1f;
    y = y * 2.03f + 5.3f;
    amplitude *= 0.5f;
  }
  return sum / total;
}

// HSV (h in [0, 1), s, v in [0, 1]) to RGB in [0, 1].
SynthColor hsv(float h, float s, float v);
// An sRGB-encoded colour to linear RGB (gamma 2.2).
SynthColor to_linear(const SynthColor& srgb);

// --- Textures (synth_texture.cpp) ------------------------------------------------------------

// Albedo of a material at surface coordinates (u, v) in metres (kImage: (u, v) in [0, 1] over
// the decal, v = 0 at the bottom).
SynthColor material_albedo(const SynthScene& scene, const SynthMaterial& material, float u,
                           float v);

// Radiance of the sky (and the distant landscape) seen through a window in `direction`.
SynthColor sky_radiance(const SynthScene& scene, const Eigen::Vector3f& direction);

// --- Room layout (synth_scene.cpp) ----------------------------------------------------------

// What a room built around given cameras must respect (synth_paths.cpp).
struct RoomConstraints {
  Eigen::Vector3f min_size = Eigen::Vector3f::Zero();  // m: the room is at least this large
  // Camera centres: x, y relative to the centre of the floor, z above the floor (the room's
  // size is drawn first, so the cameras are placed in its middle).
  std::vector<Eigen::Vector3f> cameras;
  float clearance = 0.4f;  // m: furniture footprints keep this horizontal distance from each
};

// Builds the room, its content and lights into *scene from scene->options (its seed); with
// constraints, the room is at least constraints->min_size and no furniture or floor object
// stands within constraints->clearance (horizontally) of a camera centre, the cameras centred
// on the floor.
void build_room(SynthScene* scene, const RoomConstraints* constraints);

// --- Writing (synth_write.cpp) ---------------------------------------------------------------

// A scene and its frames to write: `rendered` holds the poses the images are rendered from (room
// frame), `written` the same sequences with the poses written to disk (equal to `rendered` for
// the generator's own paths; the source's poses for paths given in another frame).
struct SceneFiles {
  const SynthScene& scene;
  const std::vector<SynthSequence>& rendered;
  const std::vector<SynthSequence>& written;
  bool exact_poses = false;  // poses printed with 17 significant digits (else 10)
};

// Renders and writes the scene into <out>.incomplete and commits it onto <out> (the layout of
// synth.h); scene_seconds is reported in the summary.
SynthSummary write_scene_files(const SceneFiles& files, const SynthOutputOptions& output,
                               const std::function<void()>& on_frame, double scene_seconds);

// --- Ray tracer (synth_render.cpp) -----------------------------------------------------------

// A pinhole camera in world coordinates: ray of pixel (u, v) is centre + t * R (x, y, 1) with
// x = (u - cx) / fx, y = (v - cy) / fy, so t is the z-depth.
struct TraceCamera {
  Eigen::Matrix3f rotation;  // world_from_cam rotation
  Eigen::Vector3f centre;
  float fx, fy, cx, cy;
  int width, height;
};

// Renders the z-depth of the first surface for each pixel (room faces included, no shading):
// the shadow maps are such renders from the lights.
std::vector<float> trace_depth(const SynthScene& scene, const TraceCamera& camera);

// Builds one shadow cube map per light (parallel over faces and rows; deterministic).
void build_shadow_maps(SynthScene* scene, int threads);

// The six cube faces as world_from_cam rotations: face k looks along +x, -x, +y, -y, +z, -z.
Eigen::Matrix3f cube_face_rotation(int face);

}  // namespace rpr::synth
