#pragma once
// A corpus of synthetic rooms (issue 10): `rpr synth --rooms N --out DIR` renders N rooms, seeds
// seed .. seed + N - 1, each a complete rpr synth scene, for multi-scene training and cross-scene
// generalization. Every room draws its own diversity knobs (room size and shape, furniture
// density, decoration, lighting, camera height and motion) from the ranges below; what a room
// does not draw (resolution, intrinsics, sequences, frames, splits, format, noise, exposure,
// vignetting, texture samples, shadows) comes from the base options, so a corpus made from the
// default configuration has rooms like the default scene. Textures and colours need no knob:
// every material, poster, rug, sky and light tint is drawn from the room's seed over the
// renderer's full ranges, so rooms with different seeds differ in all of them.
//
// Layout:
//   DIR/corpus.json          the index, written atomically once every room is complete (and
//                            removed when a run starts, so a corpus being made has none):
//                            {"format": "rpr synth corpus", "version": 1, "first_seed", "rooms",
//                             "base": {every SynthOptions field but seed and threads},
//                             "ranges": {SynthRoomRanges}, "room_list": [{"name": "room_<seed>",
//                             "seed", "knobs": {the sampled SynthOptions fields}, "room_size":
//                             [x, y, z] (m, as built), "sequences", "train_frames",
//                             "test_frames"}, ...]}
//   DIR/room_<seed>/         one scene in the base options' layout (7-Scenes by default, see
//                            synth.h), whose synth.yaml is the room's complete configuration
//                            (seed and synth section): rpr synth --config
//                            DIR/room_<seed>/synth.yaml renders the same room again, byte for byte.
// Resuming: a room is complete when DIR/room_<seed>/synth.yaml exists and its text equals the
// configuration the room would be made with now (synth_options_yaml of its options); such a room
// is kept, never rendered again. A room left as room_<seed>.incomplete (an interrupted render) is
// rendered again from scratch; a room made with other settings (its synth.yaml differs) is
// replaced only with `force`. The output is byte-identical for a seed whatever was interrupted,
// and for any thread count.
//
// Randomness: the knobs of room s come from the synth generator's sub-stream kCorpusStream of s
// (our own SplitMix64 with its own uniform and integer draws, not <random> distributions), so
// they are the same with any standard library and independent of the room's layout stream.

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "synth/synth.h"

namespace rpr {

// Ranges of the per-room knobs; every draw is uniform and inclusive ([min, max]). Reals are
// rounded to the step given, so the index and the room's synth.yaml show them exactly.
struct SynthRoomRanges {
  // Room shape: the short side s, the long side s * aspect (at most 30 m); the renderer draws
  // both sides in [s, s * aspect] (room_min_side, room_max_side), so rooms range from square to
  // elongated. Height: one ceiling height h (room_min_height = room_max_height = h).
  std::array<double, 2> short_side = {3.5, 6.5};  // m (0.01 m steps)
  std::array<double, 2> aspect = {1.0, 1.8};      // long side / short side (0.01 steps)
  std::array<double, 2> height = {2.4, 3.4};      // m (0.01 m steps)
  // Content. Furniture scales with the mean floor area, ((s + s * aspect) / 2)^2, times the
  // density drawn here (the default scene has about 0.25 per square metre), clamped to
  // [furniture[0], furniture[1]].
  std::array<double, 2> furniture_density = {0.12, 0.36};  // pieces per m^2 (0.01 steps)
  std::array<int, 2> furniture = {3, 24};                  // clamp of the furniture count
  std::array<int, 2> small_objects = {3, 20};              // objects on tables and the floor
  std::array<int, 2> posters = {2, 12};                    // posters and paintings
  std::array<int, 2> windows = {0, 3};                     // windows onto the sky
  // Lighting.
  std::array<int, 2> lights = {1, 4};           // point lights (renderer: 1..4)
  std::array<double, 2> ambient = {0.15, 0.6};  // ambient relative to the lights (0.01 steps)
  // Camera: the lowest camera centre, then the highest = lowest + span, at most h - 0.3.
  std::array<double, 2> camera_low = {0.6, 1.2};   // m (0.01 m steps)
  std::array<double, 2> camera_span = {0.4, 1.2};  // m (0.01 m steps)
  // Motion.
  std::array<double, 2> speed = {0.015, 0.05};            // m per frame (0.001 steps)
  std::array<double, 2> shake_translation = {0.0, 0.01};  // m (0.0001 m steps)
  std::array<double, 2> shake_rotation_deg = {0.0, 1.0};  // degrees (0.01 steps)

  // Throws ConfigError naming the range, e.g. "ranges.aspect must have min <= max (got 2, 1)",
  // or one whose draws could break SynthOptions::check (camera_low[1] + 0.3 > height[0]).
  void check() const;
};

// The options of room `seed`: `base` with the knobs drawn from `ranges` and seed = `seed`.
// Deterministic; the result passes SynthOptions::check (throws ConfigError otherwise).
SynthOptions sample_room_options(const SynthOptions& base, uint64_t seed,
                                 const SynthRoomRanges& ranges = {});

// The configuration text of a scene as rpr synth reads it: "seed: <seed>" and a synth section
// with every SynthOptions field (threads left out: it does not change the output). Written as
// each room's synth.yaml, and compared with it to decide whether a room is complete.
std::string synth_options_yaml(const SynthOptions& options, const std::string& comment = "");

// "room_<seed>".
std::string synth_room_name(uint64_t seed);

// One room of a corpus.
struct SynthCorpusRoom {
  std::string name;                             // room_<seed>
  std::string dir;                              // <corpus>/room_<seed>
  uint64_t seed = 0;                            // the room's seed (SynthOptions::seed)
  SynthOptions options;                         // the room's complete options (base plus knobs)
  std::array<double, 3> room_size = {0, 0, 0};  // m: x, y, z of the room as built
  int train_frames = 0;
  int test_frames = 0;
};

struct SynthCorpus {
  std::string dir;
  uint64_t first_seed = 0;
  SynthOptions base;  // the base options (seed: first_seed)
  SynthRoomRanges ranges;
  std::vector<SynthCorpusRoom> rooms;  // in seed order
};

struct SynthCorpusOptions {
  std::string out_dir;     // the corpus directory (created when absent)
  int rooms = 1;           // number of rooms, >= 1
  bool force = false;      // replace rooms made with other settings (synth.yaml differs)
  SynthRoomRanges ranges;  // ranges of the per-room knobs
};

// What happened to one room (passed to the callbacks).
struct SynthRoomProgress {
  int index = 0;  // 0-based position in the corpus
  int count = 0;  // rooms in the corpus
  const SynthCorpusRoom* room = nullptr;
  int left_to_render = 0;  // rooms still to render, this one included
  bool kept = false;       // complete already: not rendered
  bool replaced = false;   // rendered over a room made with other settings
  SynthSummary summary;    // of the render (on_room_done of a rendered room)
};

struct SynthCorpusCallbacks {
  std::function<void(const SynthRoomProgress&)> on_room_start;  // before a room is rendered/kept
  std::function<void(const SynthRoomProgress&)> on_room_done;   // after
  std::function<void()> on_frame;  // once per frame written (from worker threads)
};

// Renders the corpus (the rooms base.seed .. base.seed + rooms - 1, see the layout at the top).
// Before any work it checks the directory: every entry must belong to a corpus (room_<seed>
// directories holding a synth.yaml, or empty; room_<seed>.incomplete and room_<seed>.replaced
// left by an interrupted render; corpus.json and its temporaries; hidden entries such as a lock
// file are ignored), anything else is an InputError naming the entry; a room made with other
// settings is an InputError without options.force. Then it removes the index, keeps complete
// rooms, renders the others in seed order, and writes the index. Rooms of other seeds found in
// DIR are left alone and not indexed. Throws ConfigError for bad options, ranges or rooms < 1.
SynthCorpus write_synth_corpus(const SynthOptions& base, const SynthCorpusOptions& options,
                               const SynthCorpusCallbacks& callbacks = {});

// Reads DIR/corpus.json and checks DIR: InputError for a missing or malformed index, a room the
// index names that is missing, has no synth.yaml or one that differs from the index's settings,
// and an entry that is not part of a complete corpus (anything but corpus.json and room_<seed>
// directories with a synth.yaml, hidden entries aside; an interrupted room_<seed>.incomplete
// included), each message naming the entry and what was expected. This is how other code finds
// a corpus's rooms (each room's dir is a 7-Scenes-layout dataset root).
SynthCorpus read_synth_corpus(const std::string& dir);

// The index text written as DIR/corpus.json (exposed for tests).
std::string synth_corpus_index(const SynthCorpus& corpus);

}  // namespace rpr
