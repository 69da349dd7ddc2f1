// Pose lists ("name qw qx qy qz tx ty tz [f]", world-to-camera): read_split with format
// pose_list, the input as the train list.
#include "data/dataset.h"
#include "fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  rpr::fuzz::write_temp("pose_list/train.txt", data, size);
  rpr::DatasetOptions options;
  options.format = rpr::DatasetFormat::kPoseList;
  options.root = rpr::fuzz::temp_dir() + "/pose_list";
  options.train_file = "train.txt";
  options.test_file = "train.txt";
  rpr::fuzz::expect_clear_errors([&] { rpr::read_split(options, "train"); });
  return 0;
}
