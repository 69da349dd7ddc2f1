// 7-Scenes frame-XXXXXX.pose.txt (16 numbers, camera-to-world): read_seven_scenes_pose.
#include "data/dataset.h"
#include "fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = rpr::fuzz::write_temp("frame-000000.pose.txt", data, size);
  rpr::fuzz::expect_clear_errors([&] { rpr::read_seven_scenes_pose(path); });
  return 0;
}
