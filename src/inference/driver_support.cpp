#include "inference/driver_support.h"

#include <spdlog/spdlog.h>

#include <memory>

#include "util/error.h"
#include "util/progress.h"

namespace rpr {

Model load_checked_model(const std::string& checkpoint, bool configured_from_config,
                         const ModelOptions& configured) {
  if (checkpoint.empty()) throw ConfigError("--checkpoint FILE is required");
  Model model = load_model(checkpoint);
  // A naive checkpoint has no architecture to disagree with (it is evaluated like any model).
  if (configured_from_config && model.siamese) {
    check_model_matches(configured, model.options, checkpoint);
  }
  return model;
}

EvalReportInfo eval_report_info(const RelativeEvaluation& evaluation, const Model& model,
                                const std::string& checkpoint, size_t total_pairs) {
  EvalReportInfo info;
  info.checkpoint = checkpoint;
  info.model = model_options_json(model.options);
  info.total_pairs = total_pairs;
  info.skipped_pairs = evaluation.skipped_pairs;
  info.missing_images = evaluation.missing_images;
  info.images = evaluation.images;
  info.descriptor_seconds = evaluation.descriptor_seconds;
  info.decode_seconds = evaluation.decode_seconds;
  return info;
}

EvalCallbacks progress_callbacks(bool enabled) {
  EvalCallbacks callbacks;
  if (!enabled) return callbacks;
  auto bar = std::make_shared<std::unique_ptr<Progress>>();
  callbacks.begin = [bar](const std::string& stage, uint64_t total) {
    *bar = std::make_unique<Progress>(stage, total, true);
  };
  callbacks.advance = [bar](uint64_t done) {
    if (*bar) (*bar)->add(done);
  };
  callbacks.end = [bar] {
    if (*bar) (*bar)->finish();
    bar->reset();
  };
  return callbacks;
}

void log_split_warnings(const SplitFrames& split) {
  constexpr size_t kMaxShown = 10;
  for (size_t i = 0; i < split.warnings.size() && i < kMaxShown; ++i) {
    spdlog::warn("{}", split.warnings[i]);
  }
  if (split.warnings.size() > kMaxShown) {
    spdlog::warn("... and {} more warnings in {}", split.warnings.size() - kMaxShown, split.source);
  }
}

void log_report_warnings(const std::vector<std::string>& warnings) {
  for (const std::string& w : warnings) spdlog::warn("{}", w);
}

}  // namespace rpr
