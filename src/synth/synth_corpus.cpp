// A corpus of synthetic rooms: per-room knobs, the room directories and the corpus index.
#include "synth/synth_corpus.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <type_traits>

#include "synth/synth_fields.h"
#include "synth/synth_internal.h"
#include "util/error.h"
#include "util/files.h"

namespace rpr {

namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

constexpr uint64_t kCorpusStream = 7000;  // apart from the layout (1) and sequence (1001..) streams
constexpr const char* kIndexName = "corpus.json";
constexpr const char* kIndexFormat = "rpr synth corpus";
constexpr int kIndexVersion = 1;
constexpr const char* kMarkerName = "synth.yaml";
constexpr const char* kRoomComment =
    "a room of an rpr synth corpus; rpr synth --config <this file> renders it again";

// --- SynthOptions <-> JSON: the fields of synth_fields.h ----------------------------------

// Calls f(key, field) for every field of a scene's configuration (synth_fields.h).
template <typename Options, typename F>
void visit_fields(Options& o, F&& f) {
  visit_synth_fields(o, [&](const SynthField& field, auto& value) { f(field.key, value); });
}

// The knobs a room draws (the index's "knobs" object), in the index's order.
std::vector<const char*> knob_keys() {
  std::vector<std::pair<int, const char*>> knobs;
  const SynthOptions defaults;
  visit_synth_fields(defaults, [&](const SynthField& field, const auto&) {
    if (field.knob >= 0) knobs.emplace_back(field.knob, field.key);
  });
  std::sort(knobs.begin(), knobs.end());
  std::vector<const char*> keys;
  keys.reserve(knobs.size());
  for (const auto& knob : knobs) keys.push_back(knob.second);
  return keys;
}

template <typename Ranges, typename F>
void visit_ranges(Ranges& r, F&& f) {
  f("short_side", r.short_side);
  f("aspect", r.aspect);
  f("height", r.height);
  f("furniture_density", r.furniture_density);
  f("furniture", r.furniture);
  f("small_objects", r.small_objects);
  f("posters", r.posters);
  f("windows", r.windows);
  f("lights", r.lights);
  f("ambient", r.ambient);
  f("camera_low", r.camera_low);
  f("camera_span", r.camera_span);
  f("speed", r.speed);
  f("shake_translation", r.shake_translation);
  f("shake_rotation_deg", r.shake_rotation_deg);
}

Json to_json_value(SynthFormat format) { return to_string(format); }
template <typename T>
Json to_json_value(const T& value) {
  return Json(value);
}

Json options_json(const SynthOptions& options) {
  Json json = Json::object();
  visit_fields(options,
               [&](const char* key, const auto& value) { json[key] = to_json_value(value); });
  return json;
}

// Reading the index: every mismatch is an InputError naming the file and the key.
[[noreturn]] void bad_index(const std::string& where, const std::string& what) {
  throw InputError(str_cat(where, ": ", what));
}

template <typename T>
void read_value(const Json& json, const std::string& where, T* value) {
  try {
    if constexpr (std::is_same_v<T, bool>) {
      if (!json.is_boolean()) throw std::invalid_argument("");
    } else if constexpr (std::is_integral_v<T>) {
      if (!json.is_number_integer()) throw std::invalid_argument("");
    } else if constexpr (std::is_floating_point_v<T>) {
      if (!json.is_number()) throw std::invalid_argument("");
    }
    *value = json.get<T>();
  } catch (const std::exception&) {
    bad_index(where, str_cat("expected a ", std::is_same_v<T, bool> ? "boolean" : "number",
                             ", got ", json.dump()));
  }
}
void read_value(const Json& json, const std::string& where, SynthFormat* value) {
  if (!json.is_string())
    bad_index(where, str_cat("expected 7scenes or cambridge, got ", json.dump()));
  try {
    *value = parse_synth_format(json.get<std::string>());
  } catch (const ConfigError& e) {
    bad_index(where, e.what());
  }
}
template <typename T>
void read_value(const Json& json, const std::string& where, std::vector<T>* value) {
  if (!json.is_array()) bad_index(where, str_cat("expected a list, got ", json.dump()));
  value->assign(json.size(), T{});
  for (size_t i = 0; i < json.size(); ++i)
    read_value(json[i], str_cat(where, "[", i, "]"), &(*value)[i]);
}
template <typename T>
void read_value(const Json& json, const std::string& where, std::array<T, 2>* value) {
  if (!json.is_array() || json.size() != 2)
    bad_index(where, str_cat("expected [min, max], got ", json.dump()));
  for (size_t i = 0; i < 2; ++i) read_value(json[i], str_cat(where, "[", i, "]"), &(*value)[i]);
}

// Reads the fields present in `json` onto *target; with `all`, every field must be present.
// Unknown keys are errors.
template <typename Target, typename Visit>
void read_fields(const Json& json, const std::string& where, bool all, Target* target,
                 Visit&& visit) {
  if (!json.is_object()) bad_index(where, str_cat("expected an object, got ", json.dump()));
  std::vector<std::string> known;
  visit(*target, [&](const char* key, auto& field) {
    known.emplace_back(key);
    const auto it = json.find(key);
    if (it == json.end()) {
      if (all) bad_index(where, str_cat("missing key '", key, "'"));
      return;
    }
    read_value(*it, str_cat(where, ".", key), &field);
  });
  for (const auto& item : json.items()) {
    if (std::find(known.begin(), known.end(), item.key()) == known.end())
      bad_index(where, str_cat("unknown key '", item.key(), "'"));
  }
}

template <typename T>
T required(const Json& json, const std::string& where, const char* key) {
  const auto it = json.find(key);
  if (it == json.end()) bad_index(where, str_cat("missing key '", key, "'"));
  T value{};
  read_value(*it, str_cat(where, ".", key), &value);
  return value;
}
std::string required_string(const Json& json, const std::string& where, const char* key) {
  const auto it = json.find(key);
  if (it == json.end() || !it->is_string())
    bad_index(where, str_cat("missing key '", key, "' (a string)"));
  return it->get<std::string>();
}

// --- Knob draws ------------------------------------------------------------------------------

// Uniform in [lo, hi], rounded to 1 / scale (scale a power of ten, so that k / scale is the
// double its decimal text reads back as).
double draw(synth::Rng& rng, const std::array<double, 2>& range, double scale) {
  const double value = std::round(rng.uniform(range[0], range[1]) * scale) / scale;
  return std::clamp(value, range[0], range[1]);
}
int draw(synth::Rng& rng, const std::array<int, 2>& range) {
  return rng.integer(range[0], range[1]);
}

template <typename T>
void require_range(const std::array<T, 2>& range, const char* name, T lo, T hi) {
  if (!(range[0] <= range[1])) {
    throw ConfigError(
        str_cat("ranges.", name, " must have min <= max (got ", range[0], ", ", range[1], ")"));
  }
  if (!(range[0] >= lo && range[1] <= hi)) {
    throw ConfigError(str_cat("ranges.", name, " must lie in [", lo, ", ", hi, "] (got ", range[0],
                              ", ", range[1], ")"));
  }
}

// --- Directories -----------------------------------------------------------------------------

// JSON text with objects and lists of objects indented, lists of numbers on one line.
void pretty_print(const Json& json, int indent, std::string* out) {
  const bool nested = json.is_object() ||
                      (json.is_array() && std::any_of(json.begin(), json.end(), [](const Json& v) {
                         return v.is_structured();
                       }));
  if (json.is_array() && !nested) {
    *out += "[";
    for (size_t k = 0; k < json.size(); ++k) *out += (k > 0 ? ", " : "") + json[k].dump();
    *out += "]";
    return;
  }
  if (!nested || json.empty()) {
    *out += json.dump();
    return;
  }
  const std::string pad(static_cast<size_t>(indent) + 2, ' ');
  *out += json.is_object() ? "{\n" : "[\n";
  size_t k = 0;
  for (auto it = json.begin(); it != json.end(); ++it, ++k) {
    *out += pad;
    if (json.is_object()) *out += Json(it.key()).dump() + ": ";
    pretty_print(*it, indent + 2, out);
    *out += k + 1 < json.size() ? ",\n" : "\n";
  }
  *out += std::string(static_cast<size_t>(indent), ' ') + (json.is_object() ? "}" : "]");
}

// room_<digits>[suffix] -> true.
bool is_room_name(const std::string& name, const std::string& suffix = "") {
  const std::string prefix = "room_";
  if (name.size() <= prefix.size() + suffix.size() || name.rfind(prefix, 0) != 0) return false;
  if (name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0) return false;
  const std::string digits =
      name.substr(prefix.size(), name.size() - prefix.size() - suffix.size());
  return std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; });
}

bool is_empty_directory(const fs::path& path) {
  std::error_code ec;
  return fs::is_empty(path, ec) && !ec;
}

// Throws InputError for the first entry of `dir` (sorted by name) that is not part of a corpus.
// Hidden entries (a lock file) and AtomicFile temporaries of the index are ignored. `writing`:
// the leftovers of an interrupted run (room_<seed>.incomplete, room_<seed>.replaced, an empty
// room_<seed>) are allowed, as the writer redoes them.
void check_entries(const std::string& dir, bool writing) {
  const std::string expected =
      "expected only room_<seed>/ directories written by rpr synth --rooms and corpus.json";
  if (is_file(join_path(dir, kMarkerName))) {
    throw InputError(str_cat(dir, ": holds one rpr synth scene (", kMarkerName,
                             "), not a corpus of rooms; choose another --out"));
  }
  std::vector<fs::directory_entry> entries{fs::directory_iterator(dir), fs::directory_iterator()};
  std::sort(entries.begin(), entries.end());
  for (const fs::directory_entry& entry : entries) {
    const std::string name = entry.path().filename().string();
    const std::string path = entry.path().string();
    if (name.empty() || name[0] == '.') continue;
    if (name == kIndexName) {
      if (!entry.is_regular_file())
        throw InputError(str_cat(path, ": not a file (", expected, ")"));
      continue;
    }
    if (name.rfind(std::string(kIndexName) + ".tmp.", 0) == 0) continue;
    if (is_room_name(name)) {
      if (!entry.is_directory())
        throw InputError(str_cat(path, ": not a directory (", expected, ")"));
      if (is_file(join_path(path, kMarkerName))) continue;
      if (writing && is_empty_directory(entry.path())) continue;
      throw InputError(str_cat(path, ": not a room: no ", kMarkerName, " (", expected, ")"));
    }
    if (is_room_name(name, ".incomplete")) {
      if (writing && entry.is_directory()) continue;
      throw InputError(str_cat(path,
                               ": an unfinished room left by an interrupted rpr synth --rooms run; "
                               "run it again to complete the corpus"));
    }
    if (writing && is_room_name(name, ".replaced") && entry.is_directory()) continue;
    throw InputError(str_cat(path, ": not part of a synthetic corpus (", expected, ")"));
  }
}

int split_frames(const SynthOptions& options, const std::string& split) {
  return static_cast<int>(options.split_sequences(split).size()) * options.frames_per_sequence;
}

// The room entry (room size as built, frame counts) of `options` in corpus `dir`.
SynthCorpusRoom make_room(const std::string& dir, const SynthOptions& options) {
  SynthCorpusRoom room;
  room.name = synth_room_name(options.seed);
  room.dir = join_path(dir, room.name);
  room.seed = options.seed;
  room.options = options;
  room.train_frames = split_frames(options, "train");
  room.test_frames = split_frames(options, "test");
  return room;
}

void set_room_size(SynthCorpusRoom* room) {
  SynthOptions layout = room->options;
  layout.shadows = false;  // the layout does not depend on shadows; their maps take time
  const SynthScene scene = make_synth_scene(layout);
  for (int a = 0; a < 3; ++a) room->room_size[a] = std::round(scene.room.size[a] * 1000.0) / 1000.0;
}

}  // namespace

void SynthRoomRanges::check() const {
  // A range of a knob lies within the bounds of the field it sets (synth_fields.h); the shape
  // ratios, the density and the camera span have their own.
  const SynthBounds min_side = synth_field("room_min_side").bounds;
  const SynthBounds max_side = synth_field("room_max_side").bounds;
  const SynthBounds max_height = synth_field("room_max_height").bounds;
  auto field_range = [](const auto& range, const char* name) {
    using T = typename std::decay_t<decltype(range)>::value_type;
    const SynthBounds bounds = synth_field(name).bounds;
    require_range(range, name, static_cast<T>(bounds.lo), static_cast<T>(bounds.hi));
  };
  require_range(short_side, "short_side", min_side.lo, max_side.hi);
  require_range(aspect, "aspect", 1.0, 12.0);
  if (short_side[1] * aspect[1] > max_side.hi) {
    throw ConfigError(str_cat("ranges: short_side max x aspect max must be <= ", max_side.hi,
                              " m (got ", short_side[1] * aspect[1], ")"));
  }
  require_range(height, "height", synth_field("room_min_height").bounds.lo, max_height.hi);
  require_range(furniture_density, "furniture_density", 0.0, 10.0);
  field_range(furniture, "furniture");
  field_range(small_objects, "small_objects");
  field_range(posters, "posters");
  field_range(windows, "windows");
  field_range(lights, "lights");
  field_range(ambient, "ambient");
  require_range(camera_low, "camera_low", synth_field("min_camera_height").bounds.lo,
                max_height.hi);
  require_range(camera_span, "camera_span", 0.0, max_height.hi);
  if (camera_low[1] > height[0] - 0.31) {
    throw ConfigError(str_cat("ranges.camera_low max must be <= height min - 0.31 m (got ",
                              camera_low[1], ", height min ", height[0], ")"));
  }
  // speed's field bound is open at 0: a range starts at a millimetre per frame.
  require_range(speed, "speed", 0.001, synth_field("speed").bounds.hi);
  field_range(shake_translation, "shake_translation");
  field_range(shake_rotation_deg, "shake_rotation_deg");
}

SynthOptions sample_room_options(const SynthOptions& base, uint64_t seed,
                                 const SynthRoomRanges& ranges) {
  ranges.check();
  synth::Rng rng(seed, kCorpusStream);
  SynthOptions o = base;
  o.seed = seed;
  // The draws in a fixed order: a new knob goes at the end, so old corpora keep their rooms.
  const double short_side = draw(rng, ranges.short_side, 100);
  const double aspect = draw(rng, ranges.aspect, 100);
  o.room_min_side = short_side;
  o.room_max_side = std::max(short_side, std::min(synth_field("room_max_side").bounds.hi,
                                                  std::round(short_side * aspect * 100) / 100));
  o.room_min_height = o.room_max_height = draw(rng, ranges.height, 100);
  const double density = draw(rng, ranges.furniture_density, 100);
  const double mean_side = 0.5 * (o.room_min_side + o.room_max_side);
  o.furniture = std::clamp(static_cast<int>(std::lround(density * mean_side * mean_side)),
                           ranges.furniture[0], ranges.furniture[1]);
  o.small_objects = draw(rng, ranges.small_objects);
  o.posters = draw(rng, ranges.posters);
  o.windows = draw(rng, ranges.windows);
  o.lights = draw(rng, ranges.lights);
  o.ambient = draw(rng, ranges.ambient, 100);
  o.min_camera_height = draw(rng, ranges.camera_low, 100);
  const double span = draw(rng, ranges.camera_span, 100);
  // The highest camera centre stays 0.3 m below the ceiling, on the 0.01 m grid.
  const double ceiling = o.room_min_height - 0.3;
  double cap = std::floor(ceiling * 100 + 1e-6) / 100;
  if (cap > ceiling) cap = (std::round(cap * 100) - 1) / 100;
  o.max_camera_height = std::max(
      o.min_camera_height, std::min(std::round((o.min_camera_height + span) * 100) / 100, cap));
  o.speed = draw(rng, ranges.speed, 1000);
  o.shake_translation = draw(rng, ranges.shake_translation, 10000);
  o.shake_rotation_deg = draw(rng, ranges.shake_rotation_deg, 100);
  o.check();
  return o;
}

std::string synth_options_yaml(const SynthOptions& options, const std::string& comment) {
  std::string text;
  if (!comment.empty()) text += str_cat("# ", comment, "\n");
  text += str_cat("seed: ", options.seed, "\nsynth:\n");
  const Json fields = options_json(options);
  for (const auto& [key, value] : fields.items())
    text += str_cat("  ", key, ": ", value.dump(), "\n");
  return text;
}

std::string synth_room_name(uint64_t seed) { return str_cat("room_", seed); }

std::string synth_corpus_index(const SynthCorpus& corpus) {
  Json json;
  json["format"] = kIndexFormat;
  json["version"] = kIndexVersion;
  json["first_seed"] = corpus.first_seed;
  json["rooms"] = corpus.rooms.size();
  json["base"] = options_json(corpus.base);
  Json ranges = Json::object();
  visit_ranges(corpus.ranges, [&](const char* key, const auto& range) { ranges[key] = range; });
  json["ranges"] = ranges;
  Json rooms = Json::array();
  for (const SynthCorpusRoom& room : corpus.rooms) {
    const Json all = options_json(room.options);
    Json knobs = Json::object();
    for (const char* key : knob_keys()) knobs[key] = all[key];
    Json entry;
    entry["name"] = room.name;
    entry["seed"] = room.seed;
    entry["knobs"] = knobs;
    entry["room_size"] = room.room_size;
    entry["sequences"] = room.options.sequences;
    entry["train_frames"] = room.train_frames;
    entry["test_frames"] = room.test_frames;
    rooms.push_back(entry);
  }
  json["room_list"] = rooms;
  std::string text;
  pretty_print(json, 0, &text);
  return text + "\n";
}

SynthCorpus write_synth_corpus(const SynthOptions& base, const SynthCorpusOptions& options,
                               const SynthCorpusCallbacks& callbacks) {
  base.check();
  options.ranges.check();
  if (options.rooms < 1) throw ConfigError(str_cat("rooms must be >= 1 (got ", options.rooms, ")"));
  if (options.out_dir.empty()) throw InputError("synth: no corpus directory given (--out DIR)");
  const std::string out = normalise_path(options.out_dir);
  if (fs::exists(out) && !fs::is_directory(out))
    throw InputError(str_cat(out, ": exists and is not a directory"));

  SynthCorpus corpus;
  corpus.dir = out;
  corpus.first_seed = base.seed;
  corpus.base = base;
  corpus.ranges = options.ranges;
  std::vector<std::string> markers;
  for (int k = 0; k < options.rooms; ++k) {
    const uint64_t seed = base.seed + static_cast<uint64_t>(k);
    corpus.rooms.push_back(make_room(out, sample_room_options(base, seed, options.ranges)));
    markers.push_back(synth_options_yaml(corpus.rooms.back().options, kRoomComment));
  }

  // Before any work: every entry belongs to a corpus, and no room made with other settings is
  // replaced without force.
  std::vector<bool> kept(corpus.rooms.size(), false);
  std::vector<bool> replaced(corpus.rooms.size(), false);
  if (fs::exists(out)) {
    check_entries(out, true);
    for (size_t k = 0; k < corpus.rooms.size(); ++k) {
      const std::string marker = join_path(corpus.rooms[k].dir, kMarkerName);
      if (!is_file(marker)) continue;
      kept[k] = read_file(marker) == markers[k];
      replaced[k] = !kept[k];
      if (replaced[k] && !options.force) {
        throw InputError(str_cat(corpus.rooms[k].dir, ": made with other settings (its ",
                                 kMarkerName,
                                 " differs from this run's); use --force to render it again, "
                                 "or choose another --out"));
      }
    }
  }
  ensure_directory(out);
  std::error_code ec;
  fs::remove(join_path(out, kIndexName), ec);
  if (ec)
    throw InputError(str_cat(join_path(out, kIndexName), ": cannot remove (", ec.message(), ")"));

  for (size_t k = 0; k < corpus.rooms.size(); ++k) {
    SynthCorpusRoom& room = corpus.rooms[k];
    set_room_size(&room);
    SynthRoomProgress progress;
    progress.index = static_cast<int>(k);
    progress.count = static_cast<int>(corpus.rooms.size());
    progress.room = &room;
    progress.kept = kept[k];
    progress.replaced = replaced[k];
    progress.left_to_render = static_cast<int>(std::count(kept.begin() + k, kept.end(), false));
    if (callbacks.on_room_start) callbacks.on_room_start(progress);
    if (!kept[k]) {
      SynthOutputOptions output;
      output.out_dir = room.dir;
      output.force = replaced[k];
      output.config_yaml = markers[k];
      progress.summary = write_synth_scene(room.options, output, callbacks.on_frame);
    }
    if (callbacks.on_room_done) callbacks.on_room_done(progress);
  }
  write_text_atomic(join_path(out, kIndexName), synth_corpus_index(corpus));
  return corpus;
}

SynthCorpus read_synth_corpus(const std::string& dir_in) {
  const std::string dir = normalise_path(dir_in);
  if (!is_directory(dir)) throw InputError(str_cat(dir, ": no such corpus directory"));
  const std::string index_path = join_path(dir, kIndexName);
  if (!is_file(index_path)) {
    if (is_file(join_path(dir, kMarkerName))) check_entries(dir, false);  // names the scene
    throw InputError(str_cat(index_path,
                             ": missing: not a complete synthetic corpus (rpr synth --rooms N "
                             "writes the index once every room is rendered)"));
  }
  Json json;
  try {
    json = Json::parse(read_file(index_path));
  } catch (const Json::parse_error& e) {
    throw InputError(str_cat(index_path, ": not valid JSON (", e.what(), ")"));
  }
  if (!json.is_object() || json.value("format", "") != kIndexFormat) {
    throw InputError(str_cat(index_path, ": not an rpr synth corpus index (expected \"format\": \"",
                             kIndexFormat, "\")"));
  }
  const int version = required<int>(json, index_path, "version");
  if (version != kIndexVersion) {
    throw InputError(str_cat(index_path, ": index version ", version, " (this rpr reads version ",
                             kIndexVersion, ")"));
  }
  SynthCorpus corpus;
  corpus.dir = dir;
  corpus.first_seed = required<uint64_t>(json, index_path, "first_seed");
  const auto base = json.find("base");
  if (base == json.end()) bad_index(index_path, "missing key 'base'");
  read_fields(*base, index_path + ": base", true, &corpus.base,
              [](auto& o, auto&& f) { visit_fields(o, f); });
  corpus.base.seed = corpus.first_seed;
  const auto ranges = json.find("ranges");
  if (ranges == json.end()) bad_index(index_path, "missing key 'ranges'");
  read_fields(*ranges, index_path + ": ranges", true, &corpus.ranges,
              [](auto& r, auto&& f) { visit_ranges(r, f); });
  const auto rooms = json.find("room_list");
  if (rooms == json.end() || !rooms->is_array())
    bad_index(index_path, "missing key 'room_list' (a list)");
  const size_t count = required<size_t>(json, index_path, "rooms");
  if (count != rooms->size()) {
    bad_index(index_path,
              str_cat("'rooms' is ", count, " but 'room_list' has ", rooms->size(), " entries"));
  }
  for (size_t k = 0; k < rooms->size(); ++k) {
    const Json& entry = (*rooms)[k];
    const std::string where = str_cat(index_path, ": room_list[", k, "]");
    if (!entry.is_object()) bad_index(where, "expected an object");
    SynthOptions options = corpus.base;
    options.seed = required<uint64_t>(entry, where, "seed");
    const auto knobs = entry.find("knobs");
    if (knobs == entry.end()) bad_index(where, "missing key 'knobs'");
    read_fields(*knobs, where + ".knobs", false, &options,
                [](auto& o, auto&& f) { visit_fields(o, f); });
    SynthCorpusRoom room = make_room(dir, options);
    const std::string name = required_string(entry, where, "name");
    if (name != room.name)
      bad_index(where, str_cat("name '", name, "' does not match seed ", room.seed, " (expected '",
                               room.name, "')"));
    const auto size = required<std::vector<double>>(entry, where, "room_size");
    if (size.size() != 3) bad_index(where, "room_size: expected [x, y, z]");
    std::copy(size.begin(), size.end(), room.room_size.begin());
    room.train_frames = required<int>(entry, where, "train_frames");
    room.test_frames = required<int>(entry, where, "test_frames");
    const std::string marker = join_path(room.dir, kMarkerName);
    if (!is_directory(room.dir)) {
      throw InputError(str_cat(room.dir, ": named in ", index_path,
                               " but missing (expected the room's directory, written by rpr synth "
                               "--rooms)"));
    }
    if (!is_file(marker)) {
      throw InputError(
          str_cat(room.dir, ": named in ", index_path, " but not a room: no ", kMarkerName));
    }
    if (read_file(marker) != synth_options_yaml(options, kRoomComment)) {
      throw InputError(str_cat(marker, ": does not match ", index_path,
                               " (the room was made with other settings); run rpr synth --rooms "
                               "again to complete the corpus"));
    }
    corpus.rooms.push_back(std::move(room));
  }
  check_entries(dir, false);
  return corpus;
}

}  // namespace rpr
