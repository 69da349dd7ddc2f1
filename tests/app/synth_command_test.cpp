// rpr synth: its configuration keys and the command end to end.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "app/cli.h"
#include "app/commands.h"
#include "config/config.h"
#include "config/config_keys.h"
#include "config/options_io.h"
#include "data/dataset.h"
#include "data/pair_file.h"
#include "run_command.h"
#include "synth/synth_corpus.h"
#include "synth/synth_fields.h"
#include "test_util.h"

namespace rpr {
namespace {

std::string config_error(const std::string& yaml) {
  try {
    Config config = Config::from_text(yaml);
    read_synth_options(config);
    config.check_keys();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(SynthConfig, ReadsEveryKeyOntoTheOptions) {
  Config config = Config::from_text(
      "seed: 4\nthreads: 1\nsynth:\n  format: cambridge\n  width: 96\n  height: 64\n  fx: 80\n"
      "  sequences: 3\n  frames_per_sequence: 12\n  test_sequences: [1, 3]\n  shadows: false\n"
      "  texture_samples: 1\n  noise: 0\n");
  const SynthOptions o = read_synth_options(config);
  EXPECT_NO_THROW(config.check_keys());
  EXPECT_EQ(o.format, SynthFormat::kCambridge);
  EXPECT_EQ(o.width, 96);
  EXPECT_EQ(o.height, 64);
  EXPECT_EQ(o.camera().fx, 80.0);
  EXPECT_EQ(o.camera().fy, 80.0);  // fy = 0: equal to fx
  EXPECT_EQ(o.sequences, 3);
  EXPECT_EQ(o.frames_per_sequence, 12);
  EXPECT_EQ(o.test_sequences, (std::vector<int>{1, 3}));
  EXPECT_FALSE(o.shadows);
  EXPECT_EQ(o.texture_samples, 1);
  EXPECT_EQ(o.noise, 0.0);
  EXPECT_EQ(o.seed, 4u);
  EXPECT_EQ(o.threads, 1);
  const std::string resolved = config.resolved_yaml();
  EXPECT_NE(resolved.find("vignetting"), std::string::npos);  // defaults are recorded too
}

TEST(SynthConfig, BadValuesAndUnknownKeysAreNamed) {
  EXPECT_EQ(config_error("synth:\n  width: 320\n"), "");
  EXPECT_NE(config_error("synth:\n  width: 0\n").find("synth.width must be > 0"),
            std::string::npos);
  EXPECT_NE(config_error("synth:\n  near: 2\n  far: 1\n")
                .find("synth.far must be > near (got far 1, near 2)"),
            std::string::npos);
  EXPECT_NE(config_error("synth:\n  sequences: 0\n").find("synth.sequences must be >= 2"),
            std::string::npos);
  EXPECT_NE(config_error("synth:\n  format: colmap\n").find("synth.format must be one of"),
            std::string::npos);
  EXPECT_NE(config_error("synth:\n  test_sequences: [1.5]\n").find("synth.test_sequences"),
            std::string::npos);
  EXPECT_NE(config_error("seed: -1\n").find("seed must be >= 0"), std::string::npos);
  EXPECT_NE(config_error("synth:\n  widht: 320\n").find("synth.widht"), std::string::npos);
  EXPECT_NE(config_error("synth:\n  width: wide\n").find("synth.width"), std::string::npos);
}

using Result = test::CommandResult;

Result run_synth(std::vector<std::string> args) {
  return test::run_command(synth_main, "synth", std::move(args));
}

TEST(SynthCommand, WritesTheSmallSceneAndRefusesToOverwriteIt) {
  test::TempDir dir;
  const std::string config = test::source_dir() + "/configs/synth_small.yaml";
  const std::string out = dir.file("scene");
  const Result first =
      run_synth({"--config", config, "--out", out, "--quiet", "--set", "synth.shadows=false"});
  ASSERT_EQ(first.code, kExitOk) << first.err;
  EXPECT_NE(first.out.find("synthetic scene written to " + out), std::string::npos) << first.out;
  EXPECT_NE(first.out.find("contact_sheet.png"), std::string::npos);

  DatasetOptions dataset;
  dataset.root = out;
  EXPECT_EQ(read_split(dataset, "train").frames.size(), 20u);
  EXPECT_EQ(read_split(dataset, "test").frames.size(), 20u);
  EXPECT_EQ(read_split(dataset, "train").frames[0].camera, (Camera{52.5, 52.5, 32, 24, 64, 48}));
  EXPECT_TRUE(std::filesystem::exists(out + "/synth.yaml"));

  const Result again = run_synth({"--config", config, "--out", out, "--quiet"});
  EXPECT_EQ(again.code, kExitInputError);
  EXPECT_NE(again.err.find("not empty; use --force"), std::string::npos) << again.err;

  const Result forced = run_synth({"--config", config, "--out", out, "--quiet", "--force", "--set",
                                   "synth.frames_per_sequence=5", "--set", "synth.shadows=false"});
  ASSERT_EQ(forced.code, kExitOk) << forced.err;
  EXPECT_EQ(read_split(dataset, "train").frames.size(), 5u);

  const Result unknown =
      run_synth({"--config", config, "--out", dir.file("x"), "--set", "synth.colour=red"});
  EXPECT_EQ(unknown.code, kExitConfigError);
  EXPECT_NE(unknown.err.find("synth.colour"), std::string::npos) << unknown.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("x")));
}

// Relative path -> bytes of every file under root.
std::map<std::string, std::string> read_tree(const std::string& root) {
  std::map<std::string, std::string> files;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(root)) {
    if (!entry.is_regular_file()) continue;
    std::ifstream in(entry.path(), std::ios::binary);
    std::ostringstream bytes;
    bytes << in.rdbuf();
    files[std::filesystem::relative(entry.path(), root).string()] = bytes.str();
  }
  return files;
}

TEST(SynthCommand, RoomsWritesAResumableCorpusWhoseRoomsReproduce) {
  test::TempDir dir;
  const std::string config = test::source_dir() + "/configs/synth_small.yaml";
  const std::string out = dir.file("corpus");
  const std::vector<std::string> args = {"--config", config,    "--out",
                                         out,        "--quiet", "--set",
                                         "seed=5",   "--set",   "synth.frames_per_sequence=6",
                                         "--rooms",  "2"};
  const Result first = run_synth(args);
  ASSERT_EQ(first.code, kExitOk) << first.err;
  EXPECT_NE(first.out.find("synthetic corpus written to " + out +
                           ": 2 rooms (seeds 5..6; 2 rendered, 0 kept)"),
            std::string::npos)
      << first.out;
  const SynthCorpus corpus = read_synth_corpus(out);
  ASSERT_EQ(corpus.rooms.size(), 2u);
  EXPECT_EQ(corpus.rooms[1].name, "room_6");
  EXPECT_EQ(corpus.base.width, 64);  // the base config's resolution and frames
  EXPECT_EQ(corpus.rooms[1].options.frames_per_sequence, 6);

  // Run again: both rooms kept, nothing rendered.
  const Result again = run_synth(args);
  ASSERT_EQ(again.code, kExitOk) << again.err;
  EXPECT_NE(again.out.find("0 rendered, 2 kept"), std::string::npos) << again.out;

  // A room's synth.yaml is its configuration: rpr synth renders the same room from it (every
  // key it holds is a key rpr synth reads).
  const std::string copy = dir.file("copy");
  const Result single =
      run_synth({"--config", out + "/room_6/synth.yaml", "--out", copy, "--quiet"});
  ASSERT_EQ(single.code, kExitOk) << single.err;
  auto room = read_tree(out + "/room_6");
  auto scene = read_tree(copy);
  room.erase("synth.yaml");
  scene.erase("synth.yaml");
  EXPECT_EQ(room.size(), scene.size());
  EXPECT_TRUE(room == scene) << "the room rendered from its synth.yaml differs";
}

TEST(SynthCommand, RoomsBadInputs) {
  test::TempDir dir;
  const std::string config = test::source_dir() + "/configs/synth_small.yaml";
  const Result zero = run_synth({"--config", config, "--out", dir.file("c"), "--rooms", "0"});
  EXPECT_EQ(zero.code, kExitConfigError);
  EXPECT_NE(zero.err.find("--rooms must be >= 1 (got 0)"), std::string::npos) << zero.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("c")));

  const std::string out = dir.file("mixed");
  test::write_file(out + "/notes.txt", "not a room\n");
  const Result foreign = run_synth({"--config", config, "--out", out, "--rooms", "2", "--quiet"});
  EXPECT_EQ(foreign.code, kExitInputError);
  EXPECT_NE(foreign.err.find(out + "/notes.txt: not part of a synthetic corpus"), std::string::npos)
      << foreign.err;
  EXPECT_FALSE(std::filesystem::exists(out + "/room_1"));

  const Result preview =
      run_synth({"--config", config, "--out", dir.file("p"), "--rooms", "2", "--preview"});
  EXPECT_EQ(preview.code, kExitConfigError);
}

// The key registry's synth section is the field list: the same keys, order and help.
TEST(SynthConfig, RegistryDeclaresExactlyTheFieldList) {
  std::vector<std::pair<std::string, std::string>> declared;
  for (const ConfigKey& key : config_keys()) {
    if (key.key.substr(0, 6) == "synth.") declared.emplace_back(key.key, key.help);
  }
  std::vector<std::pair<std::string, std::string>> listed;
  const SynthOptions defaults;
  visit_synth_fields(defaults, [&](const SynthField& field, const auto&) {
    listed.emplace_back(std::string("synth.") + field.key, field.help);
  });
  EXPECT_EQ(declared, listed);
  EXPECT_EQ(listed.size(), 33u);
}

// The chess pose lists, every 25th frame (160 train, 80 test), written into dir.
void write_chess_subsample(const test::TempDir& dir) {
  for (const std::string split : {"train", "test"}) {
    std::ifstream in(test::source_dir() + "/data/real_poses/7scenes/chess/pgt_dslam/chess_" +
                     split + ".txt");
    std::string text;
    for (std::string line; std::getline(in, line);) {
      if (std::stoi(line.substr(13, 6)) % 25 == 0) text += line + "\n";
    }
    test::write_file(dir.file("chess_" + split + ".txt"), text);
  }
}

// name (without extension) pair -> record, from a pair file.
std::map<std::pair<std::string, std::string>, PairRecord> pairs_by_name(const std::string& npy) {
  const PairSet set = read_pair_set(npy);
  auto stem = [](const std::string& name) { return name.substr(0, name.find('.')); };
  std::map<std::pair<std::string, std::string>, PairRecord> pairs;
  for (const PairRecord& r : set.pairs)
    pairs[{stem(set.info.anchor_names[r.anchor]), stem(set.info.query_names[r.query])}] = r;
  return pairs;
}

TEST(SynthCommand, TrajectoryRendersChessWhosePairFilesAreTheSources) {
  test::TempDir dir;
  write_chess_subsample(dir);
  const std::string out = dir.file("chess");
  const Result synth = run_synth({"--trajectory", dir.file("chess_train.txt"), "--out", out, "-q",
                                  "--set", "synth.width=40", "--set", "synth.height=30", "--set",
                                  "synth.shadows=false", "--set", "synth.texture_samples=1"});
  ASSERT_EQ(synth.code, kExitOk) << synth.err;
  EXPECT_NE(synth.out.find("160 train frames, 80 test frames"), std::string::npos) << synth.out;
  const std::vector<std::string> source = {
      "--set", "dataset.format=pose_list",           "--set", "dataset.root=" + dir.path(),
      "--set", "dataset.train_file=chess_train.txt", "--set", "dataset.test_file=chess_test.txt"};
  const std::vector<std::string> rendered = {"--set", "dataset.format=7scenes", "--set",
                                             "dataset.root=" + out};
  for (const std::string query : {"train", "test"}) {
    for (const auto& [name, flags] : {std::pair{"source", source}, {"rendered", rendered}}) {
      std::vector<std::string> args = flags;
      for (const char* a : {"-q", "--query-split", query.c_str(), "--out"}) args.push_back(a);
      args.push_back(dir.file(std::string(name) + "_" + query));
      const Result pairs = test::run_pairs(args);
      ASSERT_EQ(pairs.code, kExitOk) << name << ": " << pairs.err;
    }
    const std::string file = "/pairs_train_" + query + ".npy";
    const auto expected = pairs_by_name(dir.file("source_" + query).append(file));
    const auto got = pairs_by_name(dir.file("rendered_" + query).append(file));
    EXPECT_GT(expected.size(), 200u);
    ASSERT_EQ(got.size(), expected.size());
    for (const auto& [names, a] : expected) {
      const auto it = got.find(names);
      ASSERT_NE(it, got.end()) << names.first << " " << names.second;
      float la[7], lb[7];
      a.label_values(la);
      it->second.label_values(lb);
      EXPECT_EQ(a.score, it->second.score);
      for (int k = 0; k < 7; ++k) EXPECT_NEAR(la[k], lb[k], 1e-6);
    }
  }

  const Result rooms = run_synth(
      {"--trajectory", dir.file("chess_train.txt"), "--rooms", "2", "--out", dir.file("x")});
  EXPECT_EQ(rooms.code, kExitConfigError);
  const Result step = run_synth({"--trajectory-step", "2", "--out", dir.file("y")});
  EXPECT_EQ(step.code, kExitConfigError);
  EXPECT_NE(step.err.find("need --trajectory"), std::string::npos) << step.err;
}

}  // namespace
}  // namespace rpr
