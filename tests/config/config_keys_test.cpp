// The one declaration of the config keys (config/config_keys.h): every key a reader reads is
// declared and every declared key is read; each command reads only keys of its sections; one
// file holding every command's sections is accepted while undeclared keys and mistyped values
// anywhere are refused; docs/configuration.md documents exactly the declared keys and the README
// and docs/ name no other.
#include "config/config_keys.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include "app/command_keys.h"
#include "config/config.h"
#include "config/options_io.h"
#include "config/train_options_io.h"
#include "test_util.h"
#include "util/error.h"

namespace rpr {
namespace {

std::set<std::string> resolved_keys(const Config& config) {
  std::set<std::string> keys;
  for (const auto& [key, value] : config.resolved_values()) keys.insert(key);
  return keys;
}

std::string error_of(const std::string& yaml, const std::vector<std::string>& overrides = {}) {
  test::TempDir dir;
  test::write_file(dir.file("c.yaml"), yaml);
  try {
    Config config = Config::load(dir.file("c.yaml"), overrides);
    read_dataset_options(config);
    config.check_keys();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(ConfigKeys, EveryDeclaredKeyIsReadAndEveryReadKeyDeclared) {
  // A config that makes the conditional readers run too (the camera, the depth scorer).
  Config config =
      Config::from_text("dataset:\n  root: /\n  camera: {fx: 500}\noverlap:\n  method: depth\n");
  read_all_sections(config);  // an undeclared read would throw std::logic_error
  const std::set<std::string> read = resolved_keys(config);
  std::vector<std::string> unread;
  for (const ConfigKey& key : config_keys()) {
    const std::string name(key.key);
    if (name.size() > 2 && name.substr(name.size() - 2) == ".*") continue;  // per-scene keys
    if (key.type == KeyType::kSections) continue;  // read element by element (list_size)
    // Read only in a datasets element (datasets.<i>.corpus, tests/train/train_command_test.cpp).
    if (name == "dataset.corpus") continue;
    if (!read.count(name)) unread.push_back(name);
  }
  EXPECT_TRUE(unread.empty()) << "declared but read by no reader: "
                              << ::testing::PrintToString(unread);
  for (const std::string& key : read) EXPECT_NE(find_config_key(key), nullptr) << key;
}

TEST(ConfigKeys, ReadingAnUndeclaredKeyOrTypeIsAProgrammingError) {
  Config config = Config::from_text("");
  double value = 0.0;
  EXPECT_THROW(config.read("train.no_such_key", &value), std::logic_error);
  int number = 0;
  EXPECT_THROW(config.read("train.lr", &number), std::logic_error);  // declared as a number
  EXPECT_NO_THROW(config.read("train.lr", &value));
}

TEST(ConfigKeys, FamiliesAndSections) {
  ASSERT_NE(find_config_key("generalize.checkpoints.chess"), nullptr);
  EXPECT_EQ(find_config_key("generalize.checkpoints.a.b"), nullptr);
  EXPECT_EQ(find_config_key("generalize.checkpoints"), nullptr);
  EXPECT_TRUE(is_config_section("images.train"));
  EXPECT_TRUE(is_config_section("overlap"));
  EXPECT_FALSE(is_config_section("overlap.near"));
  EXPECT_EQ(closest_config_key("train.lrr"), "train.lr");
  EXPECT_EQ(closest_config_key("overlap.neer"), "overlap.near");
  EXPECT_EQ(closest_config_key("completely.unrelated.thing"), "");
}

TEST(ConfigKeys, EachCommandReadsOnlyItsSections) {
  auto check = [](const std::string& command, const Config& config) {
    const std::vector<std::string>& sections = command_sections(command);
    for (const std::string& key : resolved_keys(config)) {
      const std::string section = key.substr(0, key.find('.'));
      EXPECT_NE(std::find(sections.begin(), sections.end(), section), sections.end())
          << command << " reads " << key << " outside its sections";
    }
  };
  const std::string base = "dataset:\n  root: /\n";
  {
    Config c = Config::from_text(base);
    read_synth_options(c);
    check("synth", c);
  }
  {
    Config c = Config::from_text(base);
    const DatasetOptions d = read_dataset_options(c);
    read_pair_mining_options(c, d.format);
    check("pairs", c);
  }
  {
    Config c = Config::from_text(base);
    read_train_config(c);
    check("train", c);
    read_eval_run_options(c);
    check("eval", c);
    check("score", c);
  }
  {
    Config c = Config::from_text(base);
    const TrainConfig t = read_train_config(c);
    read_reloc_run_options(c, t.dataset.format);
    check("reloc", c);
  }
  {
    Config c = Config::from_text(base);
    read_generalize_options(c);
    read_eval_run_options(c);
    read_train_settings(c, DatasetFormat::kSevenScenes);
    read_synth_options(c);
    check("generalize", c);
  }
  EXPECT_TRUE(command_sections("compare").empty());
  EXPECT_THROW(command_sections("nope"), std::invalid_argument);
}

TEST(ConfigKeys, OneFileServesEveryCommand) {
  // Every section at once: each command reads its own keys and accepts the rest.
  const std::string yaml =
      "seed: 3\nthreads: 2\n"
      "dataset: {format: 7scenes, root: /data/chess}\n"
      "overlap: {far: 4}\npairs: {min_score: 0.1, anchor_split: train}\n"
      "synth: {width: 64, height: 48}\n"
      "train: {epochs: 2, lr: 0.001}\nvalidation: {mode: none}\n"
      "images: {train: {width: 96}, eval: {width: 96}}\nloader: {batch_size: 8}\n"
      "model: {backbone: {width: 16}}\nloss: {form: kendall}\ndistributed: {timeout_s: 60}\n"
      "eval: {thresholds: [0.2, 0.5]}\nreport: {plots: false}\nreloc: {k: 3}\n"
      "generalize: {threshold: 0.2, checkpoints: {chess: a.pt}}\n";
  EXPECT_EQ(error_of(yaml), "");
  Config pairs = Config::from_text(yaml);
  const DatasetOptions d = read_dataset_options(pairs);
  EXPECT_EQ(read_pair_mining_options(pairs, d.format).overlap.frustum.far, 4.0);
  EXPECT_NO_THROW(pairs.check_keys());
  // The resolved config holds the keys the command read, not the other sections.
  const std::set<std::string> keys = resolved_keys(pairs);
  EXPECT_TRUE(keys.count("overlap.far"));
  EXPECT_FALSE(keys.count("train.lr"));
}

TEST(ConfigKeys, UndeclaredKeysAreRefusedWithLineAndSuggestion) {
  const std::string base = "dataset:\n  root: /x\n";
  std::string e = error_of(base + "train:\n  lrr: 0.1\n");
  EXPECT_NE(e.find("c.yaml:4: unknown config key 'train.lrr'"), std::string::npos) << e;
  EXPECT_NE(e.find("did you mean 'train.lr'?"), std::string::npos) << e;
  e = error_of(base + "evall:\n  thresholds: [0.1]\n");
  EXPECT_NE(e.find("'evall'"), std::string::npos) << e;
  e = error_of(base, {"overlap.neer=3"});
  EXPECT_NE(e.find("overlap.neer"), std::string::npos) << e;
  EXPECT_NE(e.find("did you mean 'overlap.near'?"), std::string::npos) << e;
  // Two unknown keys: both named.
  e = error_of(base + "foo: 1\nbar: 2\n");
  EXPECT_NE(e.find("'foo'"), std::string::npos) << e;
  EXPECT_NE(e.find("'bar'"), std::string::npos) << e;
  // A family key's last part is free, deeper keys are not.
  EXPECT_EQ(error_of(base + "generalize:\n  checkpoints:\n    any_scene: x.pt\n"), "");
  EXPECT_NE(error_of(base + "generalize:\n  checkpoints:\n    a:\n      b: x.pt\n"), "");
}

TEST(ConfigKeys, MistypedValuesInOtherCommandsSectionsAreRefused) {
  const std::string base = "dataset:\n  root: /x\n";
  std::string e = error_of(base + "reloc:\n  k: many\n");
  EXPECT_NE(e.find("key 'reloc.k': expected an integer, got 'many'"), std::string::npos) << e;
  e = error_of(base + "eval:\n  thresholds: 0.3\n");
  EXPECT_NE(e.find("eval.thresholds"), std::string::npos) << e;
  EXPECT_NE(e.find("list"), std::string::npos) << e;
  e = error_of(base + "train: 5\n");
  EXPECT_NE(e.find("key 'train': expected a mapping"), std::string::npos) << e;
  e = error_of(base + "train:\n  deterministic: maybe\n");
  EXPECT_NE(e.find("expected true or false"), std::string::npos) << e;
  EXPECT_EQ(error_of(base + "train:\n  lr:\n"), "");  // null: the default
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in) << path << " not found";
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

// The key reference of docs/configuration.md (between the markers) is what `rpr keys --markdown`
// prints, and every key named in README.md and in any docs/*.md page is declared.
TEST(ConfigKeys, DocsDocumentExactlyTheDeclaredKeys) {
  const std::string reference = read_text(test::source_dir() + "/docs/configuration.md");
  const std::string begin = "<!-- config-keys:begin (rpr keys --markdown) -->\n";
  const std::string end = "<!-- config-keys:end -->";
  const size_t a = reference.find(begin);
  const size_t b = reference.find(end);
  ASSERT_NE(a, std::string::npos) << "docs/configuration.md lacks the key reference markers";
  ASSERT_NE(b, std::string::npos);
  EXPECT_EQ(reference.substr(a + begin.size(), b - a - begin.size()), describe_keys({}, true))
      << "regenerate the key reference of docs/configuration.md with `rpr keys --markdown`";

  std::vector<std::string> pages = {test::source_dir() + "/README.md"};
  for (const auto& entry : std::filesystem::directory_iterator(test::source_dir() + "/docs")) {
    if (entry.path().extension() == ".md") pages.push_back(entry.path().string());
  }
  std::sort(pages.begin(), pages.end());
  ASSERT_GT(pages.size(), 2u) << "docs/*.md not found";

  // Every `section.key` token in the prose names a declared key, family or section.
  const std::set<std::string> file_suffixes = {"md",  "html", "json", "csv",  "yaml", "txt",
                                               "npy", "pt",   "png",  "h",    "cpp",  "sh",
                                               "py",  "zip",  "log",  "load", "svg"};
  const std::regex token("`([a-z_]+(\\.[a-zA-Z_0-9*{},]+)+)`");
  std::vector<std::string> stale;
  for (const std::string& page : pages) {
    const std::string text = read_text(page);
    for (auto it = std::sregex_iterator(text.begin(), text.end(), token);
         it != std::sregex_iterator(); ++it) {
      const std::string word = (*it)[1];
      const std::string first = word.substr(0, word.find('.'));
      const std::string last = word.substr(word.rfind('.') + 1);
      if (!is_config_section(first) || file_suffixes.count(last)) continue;
      std::vector<std::string> names;
      const size_t brace = word.find('{');
      if (brace != std::string::npos) {  // a.b.{x,y}
        std::stringstream parts(word.substr(brace + 1, word.find('}') - brace - 1));
        for (std::string part; std::getline(parts, part, ',');) {
          names.push_back(word.substr(0, brace) + part);
        }
      } else {
        names.push_back(word);
      }
      for (const std::string& name : names) {
        const bool family = name.size() > 2 && name.substr(name.size() - 2) == ".*";
        const bool declared =
            family ? is_config_section(name.substr(0, name.size() - 2)) || find_config_key(name)
                   : find_config_key(name) || is_config_section(name);
        if (!declared) stale.push_back(page.substr(page.rfind('/') + 1) + ": " + name);
      }
    }
  }
  EXPECT_TRUE(stale.empty()) << "undeclared keys named: " << ::testing::PrintToString(stale);
}

}  // namespace
}  // namespace rpr
