// rpr export: the model alone out of a checkpoint. A trainer's checkpoint (rpr train's
// checkpoints/*.pt) also holds the loss weights, the optimizer's moments and the RNG state
// for exact resumption, about three times the model's size; evaluation needs only the model
// entries (model/model.h), which this writes to a file of their own (atomically), e.g. for
// models/synth_multiroom.pt. Every command that takes --checkpoint reads either file.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <string>

#include "app/cli.h"
#include "app/commands.h"
#include "model/model.h"
#include "util/error.h"
#include "util/files.h"

namespace rpr {

namespace {

struct ExportFlags {
  CommonFlags common;
  std::string checkpoint;
  std::string out;
};

int run_export(const ExportFlags& flags) {
  setup_logging(flags.common);
  if (!flags.common.config_path.empty() || !flags.common.overrides.empty()) {
    spdlog::warn("rpr export reads no config: --config and --set are ignored");
  }
  const Model model = load_model(flags.checkpoint);
  if (!model.siamese) {
    throw InputError(
        str_cat(flags.checkpoint, ": a naive model; export takes a Siamese checkpoint"));
  }
  const std::filesystem::path parent = std::filesystem::path(flags.out).parent_path();
  if (!parent.empty()) ensure_directory(parent.string());
  save_model(flags.out, model);
  int64_t parameters = 0;
  for (const torch::Tensor& p : model.siamese->parameters()) parameters += p.numel();
  std::printf("model of %s (%lld parameters, %s) written to %s (%.1f MB; the checkpoint %.1f MB)\n",
              flags.checkpoint.c_str(), static_cast<long long>(parameters),
              model_options_json(model.options).c_str(), flags.out.c_str(),
              static_cast<double>(std::filesystem::file_size(flags.out)) / 1e6,
              static_cast<double>(std::filesystem::file_size(flags.checkpoint)) / 1e6);
  return kExitOk;
}

}  // namespace

int export_main(int argc, char** argv) {
  CLI::App app(
      "Write the model alone (architecture and weights, no optimizer or training state) of a "
      "checkpoint to a file of its own, a third of a trainer checkpoint's size; rpr eval, reloc, "
      "generalize and score read it with --checkpoint.",
      "rpr export");
  ExportFlags flags;
  add_common_flags(app, &flags.common);
  app.add_option("--checkpoint", flags.checkpoint, "A checkpoint (rpr train's, or a model file)")
      ->required()
      ->transform(shipped_path_transform());
  app.add_option("--out", flags.out, "The model file to write (replaced atomically)")->required();
  return parse_and_run(app, argc, argv, [&] { return run_export(flags); });
}

}  // namespace rpr
