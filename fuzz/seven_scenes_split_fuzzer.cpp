// 7-Scenes TrainSplit.txt ("sequence1" lines): read_split on a root holding seq-01 and seq-02
// with one identity pose each, the input as the split file.
#include "data/dataset.h"
#include "fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string root = [] {
    const std::string identity = "1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1\n";
    rpr::fuzz::write_temp("7scenes/seq-01/frame-000000.pose.txt", identity);
    rpr::fuzz::write_temp("7scenes/seq-02/frame-000000.pose.txt", identity);
    return rpr::fuzz::temp_dir() + "/7scenes";
  }();
  rpr::fuzz::write_temp("7scenes/TrainSplit.txt", data, size);
  rpr::DatasetOptions options;
  options.format = rpr::DatasetFormat::kSevenScenes;
  options.root = root;
  rpr::fuzz::expect_clear_errors([&] { rpr::read_split(options, "train"); });
  return 0;
}
