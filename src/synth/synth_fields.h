#pragma once
// The one list of SynthOptions' fields (issue 29): each field's key in the configuration's synth
// section, its one-line help, its bounds, and whether a corpus draws it per room. Everything that
// goes over the fields comes from visit_synth_fields:
//   - reading the synth section onto SynthOptions (config/options_io.cpp, read_synth_options),
//     and with it the resolved config.yaml (the keys in the order read);
//   - the key registry's synth.* keys (config/config_keys.cpp: rpr keys, --help, the README);
//   - the bounds checked by SynthOptions::check (the relations between fields, such as
//     far > near, are checked there after the bounds) and by SynthRoomRanges::check for the
//     ranges of the knobs a corpus draws;
//   - a room's synth.yaml and the corpus index (synth/synth_corpus.cpp), and its knobs.
// seed and threads are top-level keys, not fields of the synth section, and are not listed.
// A new field is added to SynthOptions (synth.h) and here, nowhere else.

#include <cmath>
#include <limits>
#include <string_view>

#include "synth/synth.h"

namespace rpr {

// Inclusive or exclusive bounds of a number; a value outside, NaN or +-Inf, is refused.
struct SynthBounds {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;  // lo itself is refused (> lo)
  bool hi_open = false;  // hi itself is refused (< hi)
  // The constraint in the words of SynthOptions::check's message ("<key> must be <text> (got
  // <value>)"); empty: the field has no bounds.
  const char* text = "";

  bool contains(double value) const {
    return std::isfinite(value) && (lo_open ? value > lo : value >= lo) &&
           (hi_open ? value < hi : value <= hi);
  }
};

struct SynthField {
  const char* key;     // the key in the synth section ("width": synth.width)
  const char* help;    // one line for rpr keys and --help
  SynthBounds bounds;  // checked by SynthOptions::check (text empty: none)
  // >= 0: a corpus draws the field per room (synth_corpus.h), and this is its position in the
  // corpus index's "knobs" object (the order of the first corpora, kept so they stay readable
  // byte for byte); -1: the field comes from the base options.
  int knob = -1;
};

namespace synth_fields_detail {
constexpr double kInf = std::numeric_limits<double>::infinity();
// Bounds [lo, hi] with the message text.
constexpr SynthBounds closed(double lo, double hi, const char* text) {
  return {lo, hi, false, false, text};
}
// Bounds (lo, hi] with the message text.
constexpr SynthBounds above(double lo, double hi, const char* text) {
  return {lo, hi, true, false, text};
}
}  // namespace synth_fields_detail

// Calls f(const SynthField&, field) for every field of the synth section, in the order of
// synth.h (which is the order of the resolved config.yaml and of a room's synth.yaml).
template <typename Options, typename F>
void visit_synth_fields(Options& o, F&& f) {
  using synth_fields_detail::above;
  using synth_fields_detail::closed;
  using synth_fields_detail::kInf;
  f(SynthField{"format", "7scenes | cambridge: the layout written", {}}, o.format);
  f(SynthField{"width", "image width in pixels", above(0, 8192, "> 0 and <= 8192")}, o.width);
  f(SynthField{"height", "image height in pixels", above(0, 8192, "> 0 and <= 8192")}, o.height);
  f(SynthField{"fx", "focal length in pixels (0: 525 x width / 640)",
               closed(0, kInf, ">= 0 (0: derived from width)")},
    o.fx);
  f(SynthField{"fy", "focal length in pixels (0: fx)", closed(0, kInf, ">= 0 (0: equal to fx)")},
    o.fy);
  f(SynthField{"cx", "principal point x (0: width / 2)",
               closed(0, kInf, ">= 0 and < width (0: width / 2)")},
    o.cx);
  f(SynthField{"cy", "principal point y (0: height / 2)",
               closed(0, kInf, ">= 0 and < height (0: height / 2)")},
    o.cy);
  f(SynthField{"near", "m: nearer surfaces get no depth", above(0, kInf, "> 0")}, o.near);
  f(SynthField{"far", "m: farther surfaces get no depth (<= 65.534)",
               closed(-kInf, 65.534, "<= 65.534 (uint16 millimetres)")},
    o.far);
  f(SynthField{"sequences", "number of camera paths (>= 2)",
               closed(2, 99, ">= 2 (a train and a test sequence) and <= 99")},
    o.sequences);
  f(SynthField{"frames_per_sequence", "frames per path", above(0, 999999, "> 0 and <= 999999")},
    o.frames_per_sequence);
  f(SynthField{"test_sequences", "sequence numbers of the test split (default every third)", {}},
    o.test_sequences);
  f(SynthField{"room_min_side", "m: shortest room side drawn", closed(2.5, kInf, ">= 2.5 m"), 0},
    o.room_min_side);
  f(SynthField{"room_max_side", "m: longest room side drawn",
               closed(-kInf, 30, ">= room_min_side and <= 30 m"), 1},
    o.room_max_side);
  f(SynthField{"room_min_height", "m: lowest ceiling drawn", closed(2, kInf, ">= 2 m"), 2},
    o.room_min_height);
  f(SynthField{"room_max_height", "m: highest ceiling drawn",
               closed(-kInf, 10, ">= room_min_height and <= 10 m"), 3},
    o.room_max_height);
  f(SynthField{"furniture", "furniture pieces", closed(0, 40, ">= 0 and <= 40"), 4}, o.furniture);
  f(SynthField{"small_objects", "objects on tables and the floor", closed(0, 60, ">= 0 and <= 60"),
               5},
    o.small_objects);
  f(SynthField{"posters", "posters and paintings on the walls", closed(0, 30, ">= 0 and <= 30"), 6},
    o.posters);
  f(SynthField{"windows", "windows onto a sky at infinity", closed(0, 6, ">= 0 and <= 6"), 7},
    o.windows);
  f(SynthField{"lights", "point lights near the ceiling (1..4)", closed(1, 4, ">= 1 and <= 4"), 8},
    o.lights);
  f(SynthField{"speed", "m per frame while walking (mean)",
               above(0, 0.5, "> 0 and <= 0.5 m per frame"), 12},
    o.speed);
  f(SynthField{"keyframe_interval", "frames between two trajectory control points",
               closed(2, 200, ">= 2 and <= 200")},
    o.keyframe_interval);
  f(SynthField{"shake_translation", "m: amplitude of the hand-held shake",
               closed(0, 0.1, ">= 0 and <= 0.1 m"), 13},
    o.shake_translation);
  f(SynthField{"shake_rotation_deg", "degrees: amplitude of the rotational shake",
               closed(0, 10, ">= 0 and <= 10"), 14},
    o.shake_rotation_deg);
  f(SynthField{"min_camera_height", "m: lowest camera centre", closed(0.3, kInf, ">= 0.3 m"), 10},
    o.min_camera_height);
  f(SynthField{"max_camera_height", "m: highest camera centre",
               closed(-kInf, kInf, ">= min_camera_height"), 11},
    o.max_camera_height);
  f(SynthField{"ambient", "ambient light relative to the point lights",
               closed(0, 2, ">= 0 and <= 2"), 9},
    o.ambient);
  f(SynthField{"shadows", "cast shadows from the point lights", {}}, o.shadows);
  f(SynthField{"texture_samples", "texture samples per pixel (1 or 4)", closed(1, 4, "1 or 4")},
    o.texture_samples);
  f(SynthField{"noise", "std of the sensor noise in 8-bit grey levels",
               closed(0, 50, ">= 0 and <= 50")},
    o.noise);
  f(SynthField{"exposure_jitter", "relative std of the per-frame exposure gain",
               closed(0, 0.5, ">= 0 and <= 0.5")},
    o.exposure_jitter);
  f(SynthField{"vignetting", "relative darkening in the image corners",
               SynthBounds{0, 1, false, true, ">= 0 and < 1"}},
    o.vignetting);
}

// The field of `key` (e.g. "furniture"); throws std::logic_error for a key that is not listed
// (a programming error).
SynthField synth_field(std::string_view key);

}  // namespace rpr
