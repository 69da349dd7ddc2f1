// YAML configs: Config::load on the input as a config file, then every option reader
// (config_readers.h).
#include "config_readers.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = rpr::fuzz::write_temp("config.yaml", data, size);
  rpr::Config config;
  bool loaded = false;
  rpr::fuzz::expect_clear_errors([&] {
    config = rpr::Config::load(path);
    loaded = true;
  });
  if (loaded) rpr::fuzz::read_every_section(config);
  return 0;
}
