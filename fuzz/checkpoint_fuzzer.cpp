// Checkpoint loading (model/model.h load_model: open_archive, the version and model_options
// entries, build_model, read_state). Two kinds of input:
//   - a file: the bytes are the checkpoint (seeds: save_model of a naive and a tiny Siamese
//     model, scripts/fuzz.sh); torch's zip reader sees them first;
//   - "{...": the text is the model_options JSON of a checkpoint that the harness writes around
//     it (version 1, the state of a naive model), so the fuzzer reaches rpr's option parsing
//     and the architecture check behind the zip's CRCs.
#include "fuzz_util.h"
#include "model/checkpoint.h"
#include "model/model.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const bool init = [] {
    torch::set_num_threads(1);
    return true;
  }();
  (void)init;
  std::string path;
  if (size > 0 && data[0] == '{') {
    static const rpr::Model naive = [] {
      rpr::ModelOptions options;
      options.type = rpr::ModelType::kNaive;
      return rpr::build_model(options);
    }();
    torch::serialize::OutputArchive archive;
    archive.write("rpr_checkpoint", c10::IValue(int64_t{1}));
    archive.write("model_options",
                  c10::IValue(std::string(reinterpret_cast<const char*>(data), size)));
    torch::serialize::OutputArchive state;
    rpr::write_state(state, *naive.module());
    archive.write("model", state);
    path = rpr::fuzz::temp_dir() + "/options.pt";
    rpr::save_archive(archive, path);
  } else {
    path = rpr::fuzz::write_temp("checkpoint.pt", data, size);
  }
  rpr::fuzz::expect_clear_errors([&] { rpr::load_model(path); });
  return 0;
}
