// Pair files: the .npy of packed records and its JSON sidecar, read by read_pair_set. The
// input is the .npy bytes, the separator kSidecarSeparator, then the sidecar's text (seeds:
// scripts/fuzz.sh joins files that write_pair_set wrote); without the separator the whole input
// is the .npy and the sidecar is empty.
#include <string_view>

#include "data/pair_file.h"
#include "fuzz_util.h"

namespace {
constexpr std::string_view kSidecarSeparator = "\n--- rpr sidecar ---\n";
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  const size_t split = input.find(kSidecarSeparator);
  const std::string_view npy = input.substr(0, split);
  const std::string_view sidecar =
      split == std::string_view::npos ? "" : input.substr(split + kSidecarSeparator.size());
  const std::string path = rpr::fuzz::write_temp("pairs.npy", std::string(npy));
  rpr::fuzz::write_temp("pairs.json", std::string(sidecar));
  rpr::fuzz::expect_clear_errors([&] { rpr::read_pair_set(path); });
  return 0;
}
