// Inputs found by the libFuzzer harnesses (fuzz/config_fuzzer.cpp, scripts/fuzz.sh) that
// crashed the configuration parser, each now refused with one ConfigError naming the file, the
// line and the section.
#include <gtest/gtest.h>

#include <string>

#include "config/config.h"
#include "test_util.h"
#include "util/error.h"

namespace rpr {
namespace {

using testing::HasSubstr;

std::string check_keys_error(const std::string& yaml) {
  try {
    Config::from_text(yaml, "config.yaml").check_keys();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

// fuzz config: a YAML complex key ("? form: squared", a mapping as a key) escaped check_keys as
// YAML::TypedBadConversion<std::string> (key.as<std::string>()), i.e. std::terminate.
TEST(FuzzRegressions, MappingAsKey) {
  EXPECT_THAT(check_keys_error("seed: 1\n? form: squared\n: 1\n"),
              HasSubstr("config.yaml:2: a top-level key is a mapping; expected a key name"));
  EXPECT_THAT(
      check_keys_error("loss:\n  ? form: squared\n  init_alpha: 1.0\n"),
      HasSubstr("config.yaml:2: a key in section 'loss' is a mapping; expected a key name"));
}

TEST(FuzzRegressions, SequenceAsKey) {
  EXPECT_THAT(check_keys_error("overlap:\n  [near, far]: 1\n"),
              HasSubstr("config.yaml:2: a key in section 'overlap' is a sequence"));
}

}  // namespace
}  // namespace rpr
