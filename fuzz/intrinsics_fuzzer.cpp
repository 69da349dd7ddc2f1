// intrinsics.txt ("fx fy cx cy width height", '#' comments): read_intrinsics_file.
#include "data/dataset.h"
#include "fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = rpr::fuzz::write_temp(rpr::kIntrinsicsFileName, data, size);
  rpr::fuzz::expect_clear_errors([&] { rpr::read_intrinsics_file(path); });
  return 0;
}
