#include "config/config.h"

#include <gtest/gtest.h>

#include "config/options_io.h"
#include "test_util.h"
#include "util/error.h"

namespace rpr {
namespace {

std::string config_error(const std::string& yaml, const std::vector<std::string>& overrides = {}) {
  test::TempDir dir;
  test::write_file(dir.file("c.yaml"), yaml);
  try {
    Config config = Config::load(dir.file("c.yaml"), overrides);
    const DatasetOptions dataset = read_dataset_options(config);
    read_pair_mining_options(config, dataset.format);
    config.check_keys();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

const char* kBase =
    "dataset:\n  format: pose_list\n  root: /tmp\n  train_file: a.txt\n  test_file: b.txt\n";

TEST(Config, ValidConfigAndResolvedDefaults) {
  Config config = Config::from_text(std::string(kBase) + "overlap:\n  far: 4.5\n");
  const DatasetOptions dataset = read_dataset_options(config);
  const PairMiningOptions mining = read_pair_mining_options(config, dataset.format);
  EXPECT_NO_THROW(config.check_keys());
  EXPECT_EQ(mining.overlap.frustum.far, 4.5);
  EXPECT_EQ(mining.overlap.frustum.near, 0.1);
  const std::string resolved = config.resolved_yaml();
  EXPECT_NE(resolved.find("far: 4.5"), std::string::npos) << resolved;
  EXPECT_NE(resolved.find("grid_depth: 16"), std::string::npos) << resolved;
  EXPECT_NE(resolved.find("max_rotation_deg: 60"), std::string::npos) << resolved;
}

TEST(Config, PerDatasetOverlapDefaults) {
  Config config = Config::from_text("dataset:\n  format: cambridge\n  root: /tmp\n");
  const DatasetOptions dataset = read_dataset_options(config);
  const PairMiningOptions mining = read_pair_mining_options(config, dataset.format);
  EXPECT_EQ(mining.overlap.frustum.far, OverlapOptions::outdoor().frustum.far);
}

TEST(Config, OverridesWin) {
  test::TempDir dir;
  test::write_file(dir.file("c.yaml"), std::string(kBase) + "overlap:\n  far: 4.5\n");
  Config config = Config::load(dir.file("c.yaml"), {"overlap.far=6", "overlap.grid_u=8"});
  const DatasetOptions dataset = read_dataset_options(config);
  const PairMiningOptions mining = read_pair_mining_options(config, dataset.format);
  EXPECT_EQ(mining.overlap.frustum.far, 6.0);
  EXPECT_EQ(mining.overlap.frustum.grid_u, 8);
  EXPECT_THROW(Config::load(dir.file("c.yaml"), {"overlap.far"}), ConfigError);
}

TEST(Config, UnknownKeyIsNamed) {
  const std::string e = config_error(std::string(kBase) + "overlap:\n  farr: 4\n");
  EXPECT_NE(e.find("unknown config key 'overlap.farr'"), std::string::npos) << e;
  const std::string top = config_error(std::string(kBase) + "trainig:\n  epochs: 3\n");
  EXPECT_NE(top.find("'trainig'"), std::string::npos) << top;
}

TEST(Config, WrongTypeNamesKeyAndLine) {
  const std::string e = config_error(std::string(kBase) + "overlap:\n  near: close\n");
  EXPECT_NE(e.find("c.yaml:7"), std::string::npos) << "[" << e << "]";
  EXPECT_NE(e.find("key 'overlap.near'"), std::string::npos) << e;
  EXPECT_NE(e.find("expected a finite number, got 'close'"), std::string::npos) << e;
  const std::string i = config_error(std::string(kBase) + "overlap:\n  grid_u: 2.5\n");
  EXPECT_NE(i.find("expected an integer"), std::string::npos) << i;
}

TEST(Config, OutOfRangeValues) {
  EXPECT_NE(config_error(kBase, {"overlap.near=0"}).find("overlap.near must be > 0"),
            std::string::npos);
  EXPECT_NE(
      config_error(kBase, {"overlap.near=2", "overlap.far=1"}).find("overlap.far must be > near"),
      std::string::npos);
  EXPECT_NE(config_error(kBase, {"overlap.grid_v=0"}).find("overlap.grid_v must be >= 1"),
            std::string::npos);
  EXPECT_NE(config_error(kBase, {"overlap.max_rotation_deg=0"}).find("overlap.max_rotation_deg"),
            std::string::npos);
  EXPECT_NE(config_error(kBase, {"overlap.max_rotation_deg=200"}).find("(0, 180]"),
            std::string::npos);
  EXPECT_NE(config_error(kBase, {"overlap.symmetric=max"}).find("overlap.symmetric"),
            std::string::npos);
  EXPECT_NE(config_error(kBase, {"dataset.format=kitti"}).find("dataset.format"),
            std::string::npos);
  EXPECT_NE(config_error(kBase, {"pairs.min_score=2"}).find("pairs.min_score"), std::string::npos);
  EXPECT_NE(config_error("dataset:\n  format: 7scenes\n").find("dataset.root must be set"),
            std::string::npos);
}

TEST(Config, InvalidYamlNamesLine) {
  const std::string e = config_error("dataset:\n  root: [unclosed\n");
  EXPECT_NE(e.find("c.yaml:"), std::string::npos) << e;
  EXPECT_NE(e.find("invalid YAML"), std::string::npos) << e;
}

// A list index in --set appends at most one element: "datasets.999999999.root" once grew the
// list to a billion empty mappings (memory exhaustion).
TEST(Config, SetListIndexBeyondTheListIsAnErrorNamingTheKey) {
  test::TempDir dir;
  test::write_file(dir.file("c.yaml"), "datasets:\n  - root: /a\n");
  try {
    Config::load(dir.file("c.yaml"), {"datasets.999999999.root=x"});
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("key 'datasets.999999999.root'"), std::string::npos) << message;
    EXPECT_NE(message.find("beyond the 1 element(s)"), std::string::npos) << message;
  }
  EXPECT_THROW(Config::load(dir.file("c.yaml"), {"datasets.2.root=x"}), ConfigError);
  // Index 1 (the length) appends; index 0 replaces; a list made by --set starts at 0.
  Config appended = Config::load(dir.file("c.yaml"), {"datasets.1.root=/b", "datasets.0.root=/c"});
  EXPECT_TRUE(appended.has("datasets.1.root"));
  EXPECT_FALSE(appended.has("datasets.2"));
  EXPECT_THROW(Config::load("", {"generalize.scenes.3=x"}), ConfigError);
}

TEST(Config, KeyGivenTwiceInOneMappingNamesBothLines) {
  const std::string top = config_error(std::string(kBase) + "overlap:\n  far: 4\noverlap:\n");
  EXPECT_NE(top.find("c.yaml:8: key 'overlap' is given twice in one mapping (lines 6 and 8)"),
            std::string::npos)
      << top;
  const std::string nested = config_error(std::string(kBase) + "overlap:\n  far: 4\n  far: 5\n");
  EXPECT_NE(
      nested.find("c.yaml:8: key 'overlap.far' is given twice in one mapping (lines 7 and 8)"),
      std::string::npos)
      << nested;
  // Inside a list element, and in a --set value.
  const std::string listed = config_error("datasets:\n  - root: /a\n    root: /b\n");
  EXPECT_NE(listed.find("key 'datasets.0.root' is given twice"), std::string::npos) << listed;
  const std::string set = config_error(kBase, {"overlap={far: 4, far: 5}"});
  EXPECT_NE(set.find("--set 'overlap={far: 4, far: 5}'"), std::string::npos) << set;
  EXPECT_NE(set.find("key 'overlap.far' is given twice"), std::string::npos) << set;
  // The same name in two different mappings is fine.
  EXPECT_EQ(config_error(std::string(kBase) + "overlap:\n  far: 4\n"), "");
}

}  // namespace
}  // namespace rpr
