#include "eval/eval_options.h"

#include "util/error.h"

namespace rpr {

void InferenceOptions::check() const {
  if (image_batch < 1)
    throw ConfigError(str_cat("image_batch must be >= 1 (got ", image_batch, ")"));
  if (workers < 1) throw ConfigError(str_cat("workers must be >= 1 (got ", workers, ")"));
  if (decode_batch < 1) {
    throw ConfigError(str_cat("decode_batch must be >= 1 (got ", decode_batch, ")"));
  }
  if (threads < 0)
    throw ConfigError(str_cat("threads must be >= 0 (0: all cores) (got ", threads, ")"));
}

void EvalOptions::check() const {
  sweep.check();
  inference.check();
}

void EvalRunOptions::check() const { eval.check(); }

void RelocRunOptions::check() const {
  reloc.check();
  inference.check();
}

void GeneralizeOptions::check() const {
  if (synthetic_scenes < -1) {
    throw ConfigError(
        str_cat("synthetic_scenes must be >= 0, or -1 for automatic (got ", synthetic_scenes, ")"));
  }
  if (!synth_seeds.empty() && synthetic_scenes >= 0 &&
      static_cast<int>(synth_seeds.size()) != synthetic_scenes) {
    throw ConfigError(str_cat("synth_seeds has ", synth_seeds.size(), " seeds for ",
                              synthetic_scenes, " synthetic_scenes"));
  }
  if (!(threshold >= 0 && threshold <= 1)) {
    throw ConfigError(str_cat("threshold must be in [0, 1] (got ", threshold, ")"));
  }
  if (mode != "one_scene" && mode != "leave_one_out" && mode != "train_on_all_but") {
    throw ConfigError(
        str_cat("mode must be one_scene, leave_one_out or train_on_all_but (got '", mode, "')"));
  }
  if (mode == "train_on_all_but" && held_out.empty()) {
    throw ConfigError("held_out must name the scenes left out of training (mode train_on_all_but)");
  }
  if (mode != "train_on_all_but" && !held_out.empty()) {
    throw ConfigError(str_cat("held_out is for mode train_on_all_but (mode is ", mode, ")"));
  }
  if (mode != "one_scene" && !train_scenes.empty()) {
    throw ConfigError(str_cat("train_scenes is for mode one_scene (mode is ", mode, ")"));
  }
  if (similarity_samples < 2) {
    throw ConfigError(str_cat("similarity_samples must be >= 2 (got ", similarity_samples, ")"));
  }
}

}  // namespace rpr
