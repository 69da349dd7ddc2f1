// Cambridge Landmarks dataset_train.txt (3 header lines, "seqN/frameXXXXX.png X Y Z W P Q R"):
// read_split with format cambridge, the input as the list.
#include "data/dataset.h"
#include "fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  rpr::fuzz::write_temp("cambridge/dataset_train.txt", data, size);
  rpr::DatasetOptions options;
  options.format = rpr::DatasetFormat::kCambridge;
  options.root = rpr::fuzz::temp_dir() + "/cambridge";
  rpr::fuzz::expect_clear_errors([&] { rpr::read_split(options, "train"); });
  return 0;
}
