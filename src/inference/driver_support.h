#pragma once
// What the evaluation drivers share (rpr eval, reloc, score, generalize): loading a model whose
// architecture is checked against the configuration, progress bars for the evaluation stages,
// and logging the warnings of dataset readers and report writers.

#include <string>
#include <vector>

#include "data/dataset.h"
#include "eval/eval_report.h"
#include "inference/evaluate.h"
#include "model/model.h"

namespace rpr {

// Loads the checkpoint; when the config has a model section (`configured_from_config`) and the
// checkpoint is a Siamese model, throws InputError naming the checkpoint and both architectures
// if they differ.
Model load_checked_model(const std::string& checkpoint, bool configured_from_config,
                         const ModelOptions& configured);

// The report fields an evaluation of `model` (loaded from `checkpoint`) on `total_pairs` pairs
// fills: checkpoint, model, total_pairs, skipped_pairs, missing_images, images and the timings.
// The caller sets the rest (scene, config, sources, plots, protocol).
EvalReportInfo eval_report_info(const RelativeEvaluation& evaluation, const Model& model,
                                const std::string& checkpoint, size_t total_pairs);

// Progress bars for the evaluation stages (no-ops when disabled).
EvalCallbacks progress_callbacks(bool enabled);

// Logs a split's reader warnings (at most 10, then a count).
void log_split_warnings(const SplitFrames& split);

// Logs a report's figure warnings and prints where the report is.
void log_report_warnings(const std::vector<std::string>& warnings);

}  // namespace rpr
