#pragma once
// Depth-reprojection overlap (SPEC section 4, the style of earlier RPR work), the second
// scorer of pair mining (overlap.method: depth).
//
// directed(s, t): the valid depth samples of frame s (every stride-th sample of its cached
// depth map; 0 and 65535 mm are invalid) are back-projected with s's depth intrinsics, moved
// into t's camera by t_from_s = inverse(world_from_t) * world_from_s, and projected into t.
// A sample counts when it lands inside t's image (0 <= u < width, 0 <= v < height) in front of
// the camera and t has a valid depth d_t there that agrees with the sample's depth z:
//   |z - d_t| <= abs_tolerance + rel_tolerance * d_t
// which is the occlusion check: a sample hidden behind a nearer surface of t (z > d_t) or lying
// in what t sees as free space (z < d_t) does not count. The score is
//   (samples that count) / (valid samples of s),  0 when s has no valid sample.
// For the pair (anchor, query) the score is directed(query, anchor): the fraction of the
// query's observed surface that the anchor sees, the same direction as the frustum score.
//
// Depth maps are cached once per frame at 1/downsample resolution: cached sample (i, j) is the
// full-resolution pixel (downsample * i + downsample / 2, downsample * j + downsample / 2), and
// a point projected to full-resolution pixel (u, v) is compared with the cached sample of the
// block that contains it (u / downsample, v / downsample).

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "data/dataset.h"
#include "geometry/camera.h"
#include "geometry/frustum.h"
#include "geometry/rigid3.h"

namespace rpr {

inline constexpr uint16_t kDepthInvalidFar = 65535;  // "no surface" in 7-Scenes depth maps

struct DepthOverlapOptions {
  int downsample = 4;  // cache every downsample-th pixel of each depth map, >= 1
  int stride = 2;      // back-project every stride-th cached sample along u and v, >= 1
  // Depth camera focal length in pixels at the depth map's resolution, principal point at the
  // map's centre; 0 = the frame's colour intrinsics scaled to the depth map's size (registered
  // depth, as rpr synth writes). Raw 7-Scenes depth is unregistered: focal 585.
  // Declared before the tolerances on purpose: with focal after them, GCC 12.2 at -O2
  // -march=native (SLP vectorizer) copies {0.05, 0.05, 0, 0} as four 0.05s (wrong code).
  double focal = 0.0;
  double abs_tolerance = 0.05;  // metres of depth disagreement always accepted, >= 0
  double rel_tolerance = 0.05;  // plus this fraction of the target's depth, >= 0

  // Throws ConfigError naming the field; abs_tolerance and rel_tolerance may not both be 0.
  void check() const;
  bool operator==(const DepthOverlapOptions& o) const {
    return downsample == o.downsample && stride == o.stride && abs_tolerance == o.abs_tolerance &&
           rel_tolerance == o.rel_tolerance && focal == o.focal;
  }
};

// One frame's depth, cached for repeated scoring.
struct DepthFrame {
  Rigid3 world_from_cam;
  Camera camera;  // depth intrinsics at the full resolution of the depth map
  int downsample = 1;
  int grid_width = 0;              // ceil(camera.width / downsample)
  int grid_height = 0;             // ceil(camera.height / downsample)
  std::vector<uint16_t> depth_mm;  // grid_width * grid_height samples, row-major, millimetres

  uint16_t at(int i, int j) const { return depth_mm[size_t(j) * grid_width + i]; }
  size_t bytes() const { return depth_mm.size() * sizeof(uint16_t); }
};

// From a full-resolution depth map (width x height millimetres, row-major). `camera` holds the
// depth intrinsics at that resolution (its width and height are set to the map's).
DepthFrame make_depth_frame(const uint16_t* depth_mm, int width, int height, Camera camera,
                            const Rigid3& world_from_cam, int downsample);

// Reads frame.depth_path (16-bit PNG). Throws InputError naming the frame and the file for a
// frame without depth, a missing, truncated or corrupt file, or a map that is not 16-bit.
DepthFrame load_depth_frame(const Frame& frame, const DepthOverlapOptions& options);

// Every frame's depth, loaded in parallel; `on_loaded(n)` (optional) reports progress.
std::vector<DepthFrame> load_depth_frames(const std::vector<Frame>& frames,
                                          const DepthOverlapOptions& options, int threads,
                                          const std::function<void(uint64_t)>& on_loaded = {});

class DepthOverlap {
 public:
  // `symmetry`: none scores directed(query, anchor); mean / min combine both directions.
  explicit DepthOverlap(const DepthOverlapOptions& options,
                        OverlapSymmetry symmetry = OverlapSymmetry::kNone);
  const DepthOverlapOptions& options() const { return options_; }

  // The fraction of source's valid samples that target sees at a consistent depth.
  double directed(const DepthFrame& source, const DepthFrame& target) const;
  // The pair score of (anchor, query) with the configured symmetry.
  double score(const DepthFrame& anchor, const DepthFrame& query) const;

 private:
  DepthOverlapOptions options_;
  OverlapSymmetry symmetry_;
};

}  // namespace rpr
