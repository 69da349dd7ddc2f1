// The synthetic corpus: per-room knobs (deterministic, within the documented ranges, different
// between rooms), the corpus on disk (byte-identical for a seed, resumed after an interruption
// to the same bytes), its index and the errors for directories that are not corpora.
#include "synth/synth_corpus.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "data/dataset.h"
#include "test_util.h"
#include "util/error.h"

namespace rpr {
namespace {

namespace fs = std::filesystem;

// Tiny rooms: 2 sequences x 6 frames at 48x36, no shadows (a room renders in well under 1 s).
SynthOptions tiny() {
  SynthOptions o;
  o.width = 48;
  o.height = 36;
  o.sequences = 2;
  o.frames_per_sequence = 6;
  o.test_sequences = {2};
  o.shadows = false;
  o.texture_samples = 1;
  o.threads = 2;
  o.seed = 11;
  return o;
}

SynthCorpusOptions corpus_in(const std::string& dir, int rooms) {
  SynthCorpusOptions options;
  options.out_dir = dir;
  options.rooms = rooms;
  return options;
}

// Relative path -> bytes, for every file under root.
std::map<std::string, std::string> read_tree(const std::string& root) {
  std::map<std::string, std::string> files;
  for (const auto& entry : fs::recursive_directory_iterator(root)) {
    if (!entry.is_regular_file()) continue;
    std::ifstream in(entry.path(), std::ios::binary);
    std::ostringstream bytes;
    bytes << in.rdbuf();
    files[fs::relative(entry.path(), root).string()] = bytes.str();
  }
  return files;
}

// Compares two trees file by file, naming the first difference.
void expect_same_tree(const std::string& a, const std::string& b) {
  const auto files_a = read_tree(a);
  const auto files_b = read_tree(b);
  std::set<std::string> names_a, names_b;
  for (const auto& [name, bytes] : files_a) names_a.insert(name);
  for (const auto& [name, bytes] : files_b) names_b.insert(name);
  ASSERT_EQ(names_a, names_b);
  for (const auto& [name, bytes] : files_a)
    EXPECT_TRUE(bytes == files_b.at(name)) << name << " differs";
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

template <typename T>
bool within(T value, const std::array<T, 2>& range) {
  return value >= range[0] && value <= range[1];
}

// The knobs are a function of the seed alone, within the ranges, on their grids, and valid.
TEST(SynthCorpusKnobs, DeterministicAndWithinTheDocumentedRanges) {
  const SynthOptions base;
  const SynthRoomRanges r;
  std::set<int> furniture, lights, windows;
  double min_side = 1e9, max_side = 0, min_height = 1e9, max_height = 0;
  for (uint64_t seed = 1; seed <= 500; ++seed) {
    const SynthOptions o = sample_room_options(base, seed);
    const SynthOptions again = sample_room_options(base, seed);
    ASSERT_EQ(synth_options_yaml(o), synth_options_yaml(again));
    EXPECT_EQ(o.seed, seed);
    EXPECT_NO_THROW(o.check());
    EXPECT_TRUE(within(o.room_min_side, r.short_side)) << o.room_min_side;
    const double aspect = o.room_max_side / o.room_min_side;
    EXPECT_GE(aspect, r.aspect[0] - 0.01);
    EXPECT_LE(aspect, r.aspect[1] + 0.01);
    EXPECT_EQ(o.room_min_height, o.room_max_height);
    EXPECT_TRUE(within(o.room_min_height, r.height));
    EXPECT_TRUE(within(o.furniture, r.furniture));
    EXPECT_TRUE(within(o.small_objects, r.small_objects));
    EXPECT_TRUE(within(o.posters, r.posters));
    EXPECT_TRUE(within(o.windows, r.windows));
    EXPECT_TRUE(within(o.lights, r.lights));
    EXPECT_TRUE(within(o.ambient, r.ambient));
    EXPECT_TRUE(within(o.min_camera_height, r.camera_low));
    EXPECT_GE(o.max_camera_height, o.min_camera_height);
    EXPECT_LE(o.max_camera_height, o.min_camera_height + r.camera_span[1] + 1e-9);
    EXPECT_LE(o.max_camera_height, o.room_min_height - 0.3);
    EXPECT_TRUE(within(o.speed, r.speed));
    EXPECT_TRUE(within(o.shake_translation, r.shake_translation));
    EXPECT_TRUE(within(o.shake_rotation_deg, r.shake_rotation_deg));
    // On the 0.01 grid: the decimal text reads back as the same double.
    EXPECT_EQ(std::stod(str_cat(o.room_min_side)), o.room_min_side);
    EXPECT_EQ(std::round(o.room_min_height * 100) / 100, o.room_min_height);
    // Not sampled: from the base.
    EXPECT_EQ(o.width, base.width);
    EXPECT_EQ(o.frames_per_sequence, base.frames_per_sequence);
    EXPECT_EQ(o.sequences, base.sequences);
    EXPECT_EQ(o.noise, base.noise);
    furniture.insert(o.furniture);
    lights.insert(o.lights);
    windows.insert(o.windows);
    min_side = std::min(min_side, o.room_min_side);
    max_side = std::max(max_side, o.room_max_side);
    min_height = std::min(min_height, o.room_min_height);
    max_height = std::max(max_height, o.room_max_height);
  }
  // The ranges are covered, not collapsed onto a few values.
  EXPECT_GE(furniture.size(), 15u);
  EXPECT_EQ(lights.size(), 4u);
  EXPECT_EQ(windows.size(), 4u);
  EXPECT_LT(min_side, r.short_side[0] + 0.1);
  EXPECT_GT(max_side, r.short_side[1] * r.aspect[1] - 1.0);
  EXPECT_LT(min_height, r.height[0] + 0.05);
  EXPECT_GT(max_height, r.height[1] - 0.05);
}

// Every sampled room can be built and walked: the renderer finds collision-free camera paths
// for the default scene's 40 sequences in the smallest, most crowded rooms too.
TEST(SynthCorpusKnobs, EverySampledRoomHasCameraPaths) {
  SynthOptions base;
  base.shadows = false;
  base.frames_per_sequence = 20;
  for (uint64_t seed = 1; seed <= 40; ++seed) {
    const SynthOptions o = sample_room_options(base, seed);
    const SynthScene scene = make_synth_scene(o);
    std::vector<SynthSequence> sequences;
    ASSERT_NO_THROW(sequences = make_synth_trajectories(scene)) << "seed " << seed;
    EXPECT_EQ(sequences.size(), 40u);
  }
}

TEST(SynthCorpusKnobs, BadRangesAreNamed) {
  SynthRoomRanges r;
  r.aspect = {1.5, 1.2};
  EXPECT_NE(error_of([&] { r.check(); }).find("ranges.aspect must have min <= max"),
            std::string::npos);
  r = {};
  r.lights = {0, 3};
  EXPECT_NE(error_of([&] { r.check(); }).find("ranges.lights must lie in [1, 4]"),
            std::string::npos);
  r = {};
  r.camera_low = {0.6, 2.3};
  EXPECT_NE(error_of([&] { r.check(); }).find("ranges.camera_low max must be <= height min"),
            std::string::npos);
}

TEST(SynthCorpus, WritesRoomsAndAnIndexThatReadsBack) {
  test::TempDir tmp;
  const std::string dir = tmp.file("corpus");
  int started = 0;
  int frames = 0;
  SynthCorpusCallbacks callbacks;
  callbacks.on_room_start = [&](const SynthRoomProgress& p) {
    EXPECT_EQ(p.index, started++);
    EXPECT_EQ(p.count, 3);
    EXPECT_FALSE(p.kept);
  };
  callbacks.on_frame = [&] { ++frames; };
  const SynthCorpus written = write_synth_corpus(tiny(), corpus_in(dir, 3), callbacks);
  EXPECT_EQ(started, 3);
  EXPECT_EQ(frames, 3 * 12);
  ASSERT_EQ(written.rooms.size(), 3u);

  const SynthCorpus corpus = read_synth_corpus(dir);
  EXPECT_EQ(corpus.first_seed, 11u);
  EXPECT_EQ(synth_options_yaml(corpus.base), synth_options_yaml(tiny()));
  ASSERT_EQ(corpus.rooms.size(), 3u);
  for (int k = 0; k < 3; ++k) {
    const SynthCorpusRoom& room = corpus.rooms[k];
    EXPECT_EQ(room.seed, 11u + k);
    EXPECT_EQ(room.name, str_cat("room_", 11 + k));
    EXPECT_EQ(room.dir, dir + "/" + room.name);
    EXPECT_EQ(synth_options_yaml(room.options),
              synth_options_yaml(sample_room_options(tiny(), room.seed)));
    EXPECT_EQ(room.room_size, written.rooms[k].room_size);
    EXPECT_GE(room.room_size[0], room.options.room_min_side - 1e-3);
    EXPECT_LE(room.room_size[0], room.options.room_max_side + 1e-3);
    EXPECT_NEAR(room.room_size[2], room.options.room_min_height, 1e-3);
    EXPECT_EQ(room.train_frames, 6);
    EXPECT_EQ(room.test_frames, 6);
    // Each room is a scene in the 7-Scenes layout the dataset reader takes.
    DatasetOptions dataset;
    dataset.root = room.dir;
    EXPECT_EQ(read_split(dataset, "train").frames.size(), 6u);
    EXPECT_EQ(read_split(dataset, "test").frames.size(), 6u);
  }
  EXPECT_EQ(read_tree(dir).count("corpus.json"), 1u);
}

// Rooms differ: their knobs and their images.
TEST(SynthCorpus, RoomsDiffer) {
  test::TempDir tmp;
  const SynthCorpus corpus = write_synth_corpus(tiny(), corpus_in(tmp.file("c"), 3));
  for (int a = 0; a < 3; ++a) {
    for (int b = a + 1; b < 3; ++b) {
      const SynthOptions& x = corpus.rooms[a].options;
      const SynthOptions& y = corpus.rooms[b].options;
      int differing = (x.room_min_side != y.room_min_side) + (x.room_max_side != y.room_max_side) +
                      (x.room_min_height != y.room_min_height) + (x.ambient != y.ambient) +
                      (x.speed != y.speed) + (x.min_camera_height != y.min_camera_height);
      EXPECT_GE(differing, 5) << a << " vs " << b;
      const auto files_a = read_tree(corpus.rooms[a].dir);
      const auto files_b = read_tree(corpus.rooms[b].dir);
      const std::string frame = "seq-01/frame-000000.color.png";
      ASSERT_EQ(files_a.count(frame), 1u);
      EXPECT_NE(files_a.at(frame), files_b.at(frame));
      EXPECT_NE(files_a.at("preview/contact_sheet.png"), files_b.at("preview/contact_sheet.png"));
    }
  }
}

// Byte identity for a seed, and resumption: a deleted room, a room left as .incomplete and an
// index left out are completed to the same bytes; complete rooms are kept, not rendered again.
TEST(SynthCorpus, ByteIdenticalAndResumable) {
  test::TempDir tmp;
  const std::string first = tmp.file("first");
  const std::string second = tmp.file("second");
  write_synth_corpus(tiny(), corpus_in(first, 3));
  SynthOptions other_threads = tiny();
  other_threads.threads = 1;
  write_synth_corpus(other_threads, corpus_in(second, 3));
  expect_same_tree(first, second);

  // Interrupted: room_12 was being rendered (its staging directory is left), room_13 missing.
  fs::remove_all(second + "/room_13");
  fs::rename(second + "/room_12", second + "/room_12.incomplete");
  std::ofstream(second + "/room_12.incomplete/.rpr_synth_incomplete") << "rpr synth is writing\n";
  fs::remove(second + "/room_12.incomplete/synth.yaml");
  fs::remove(second + "/corpus.json");
  const auto kept_before = fs::last_write_time(second + "/room_11/synth.yaml");
  std::vector<bool> kept;
  SynthCorpusCallbacks callbacks;
  callbacks.on_room_start = [&](const SynthRoomProgress& p) { kept.push_back(p.kept); };
  write_synth_corpus(tiny(), corpus_in(second, 3), callbacks);
  EXPECT_EQ(kept, (std::vector<bool>{true, false, false}));
  EXPECT_EQ(fs::last_write_time(second + "/room_11/synth.yaml"), kept_before);
  EXPECT_FALSE(fs::exists(second + "/room_12.incomplete"));
  expect_same_tree(first, second);

  // A complete corpus run again: every room kept, same bytes.
  kept.clear();
  write_synth_corpus(tiny(), corpus_in(second, 3), callbacks);
  EXPECT_EQ(kept, (std::vector<bool>{true, true, true}));
  expect_same_tree(first, second);

  // Growing the corpus keeps the rooms it has and indexes the new ones.
  kept.clear();
  write_synth_corpus(tiny(), corpus_in(second, 4), callbacks);
  EXPECT_EQ(kept, (std::vector<bool>{true, true, true, false}));
  EXPECT_EQ(read_synth_corpus(second).rooms.size(), 4u);
}

TEST(SynthCorpus, RoomsMadeWithOtherSettingsNeedForce) {
  test::TempDir tmp;
  const std::string dir = tmp.file("c");
  write_synth_corpus(tiny(), corpus_in(dir, 2));
  SynthOptions changed = tiny();
  changed.frames_per_sequence = 4;
  const std::string error = error_of([&] { write_synth_corpus(changed, corpus_in(dir, 2)); });
  EXPECT_NE(error.find(dir + "/room_11: made with other settings"), std::string::npos) << error;
  EXPECT_NE(error.find("--force"), std::string::npos) << error;
  EXPECT_TRUE(fs::exists(dir + "/corpus.json"));  // refused before any change
  SynthCorpusOptions forced = corpus_in(dir, 2);
  forced.force = true;
  write_synth_corpus(changed, forced);
  EXPECT_EQ(read_synth_corpus(dir).rooms[0].train_frames, 4);
}

TEST(SynthCorpus, BadInputsAreNamed) {
  test::TempDir tmp;
  EXPECT_NE(error_of([&] {
              write_synth_corpus(tiny(), corpus_in(tmp.file("a"), 0));
            }).find("rooms must be >= 1 (got 0)"),
            std::string::npos);
  EXPECT_FALSE(fs::exists(tmp.file("a")));

  // Writing into a directory holding something that is not a room: refused, naming it.
  const std::string dir = tmp.file("c");
  test::write_file(dir + "/notes.txt", "mine\n");
  std::string error = error_of([&] { write_synth_corpus(tiny(), corpus_in(dir, 1)); });
  EXPECT_NE(error.find(dir + "/notes.txt: not part of a synthetic corpus"), std::string::npos)
      << error;
  EXPECT_FALSE(fs::exists(dir + "/room_11"));
  fs::remove(dir + "/notes.txt");
  test::write_file(dir + "/room_3/frame.png", "x");
  error = error_of([&] { write_synth_corpus(tiny(), corpus_in(dir, 1)); });
  EXPECT_NE(error.find(dir + "/room_3: not a room: no synth.yaml"), std::string::npos) << error;
  fs::remove_all(dir + "/room_3");

  // A single scene is not a corpus.
  SynthOutputOptions scene;
  scene.out_dir = tmp.file("scene");
  write_synth_scene(tiny(), scene);
  error = error_of([&] { write_synth_corpus(tiny(), corpus_in(tmp.file("scene"), 1)); });
  EXPECT_NE(error.find("holds one rpr synth scene"), std::string::npos) << error;
  error = error_of([&] { read_synth_corpus(tmp.file("scene")); });
  EXPECT_NE(error.find("holds one rpr synth scene"), std::string::npos) << error;

  // Reading: no index, a foreign entry, a room the index names that is missing, an
  // unfinished room.
  error = error_of([&] { read_synth_corpus(tmp.file("nothing")); });
  EXPECT_NE(error.find("no such corpus directory"), std::string::npos) << error;
  write_synth_corpus(tiny(), corpus_in(dir, 2));
  EXPECT_NO_THROW(read_synth_corpus(dir));
  test::write_file(dir + "/.lock", "");  // hidden entries (a lock file) are ignored
  EXPECT_NO_THROW(read_synth_corpus(dir));
  test::write_file(dir + "/extra.txt", "x");
  error = error_of([&] { read_synth_corpus(dir); });
  EXPECT_NE(error.find(dir + "/extra.txt: not part of a synthetic corpus (expected only room_"),
            std::string::npos)
      << error;
  fs::remove(dir + "/extra.txt");
  fs::create_directory(dir + "/room_12.incomplete");
  error = error_of([&] { read_synth_corpus(dir); });
  EXPECT_NE(error.find(dir + "/room_12.incomplete: an unfinished room"), std::string::npos)
      << error;
  fs::remove(dir + "/room_12.incomplete");
  fs::rename(dir + "/room_12", tmp.file("room_12"));
  error = error_of([&] { read_synth_corpus(dir); });
  EXPECT_NE(error.find(dir + "/room_12: named in " + dir + "/corpus.json but missing"),
            std::string::npos)
      << error;
  fs::rename(tmp.file("room_12"), dir + "/room_12");
  std::ofstream(dir + "/corpus.json") << "{\"format\": \"rpr synth corpus\"";
  error = error_of([&] { read_synth_corpus(dir); });
  EXPECT_NE(error.find(dir + "/corpus.json: not valid JSON"), std::string::npos) << error;
  fs::remove(dir + "/corpus.json");
  error = error_of([&] { read_synth_corpus(dir); });
  EXPECT_NE(error.find(dir + "/corpus.json: missing"), std::string::npos) << error;
}

}  // namespace
}  // namespace rpr
