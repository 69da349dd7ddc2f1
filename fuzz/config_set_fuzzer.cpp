// --set overrides: each input line is one "key.path=value" (value: a YAML scalar or flow
// sequence), applied by Config::load without a file, then every option reader
// (config_readers.h).
#include <string_view>
#include <vector>

#include "config_readers.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::string_view input(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> overrides;
  while (!input.empty()) {
    const size_t end = input.find('\n');
    overrides.emplace_back(input.substr(0, end));
    if (end == std::string_view::npos) break;
    input.remove_prefix(end + 1);
  }
  rpr::Config config;
  bool loaded = false;
  rpr::fuzz::expect_clear_errors([&] {
    config = rpr::Config::load("", overrides);
    loaded = true;
  });
  if (loaded) rpr::fuzz::read_every_section(config);
  return 0;
}
