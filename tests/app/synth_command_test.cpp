// rpr synth: its configuration keys and the command end to end.
#include <gtest/gtest.h>

#include <filesystem>

#include "app/cli.h"
#include "app/commands.h"
#include "app/config.h"
#include "app/options_io.h"
#include "data/dataset.h"
#include "run_command.h"
#include "test_util.h"

namespace rpr {
namespace {

std::string config_error(const std::string& yaml) {
  try {
    Config config = Config::from_text(yaml);
    read_synth_options(config);
    config.check_unused();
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
  EXPECT_NO_THROW(config.check_unused());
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

}  // namespace
}  // namespace rpr
