// .npy headers (magic, version, length, Python dict): read_npy_header.
#include <sstream>

#include "fuzz_util.h"
#include "util/npy.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  rpr::fuzz::expect_clear_errors([&] { rpr::read_npy_header(in, "pairs.npy"); });
  return 0;
}
