#include "train/train_options.h"

#include <cmath>

#include "util/error.h"
#include "util/parallel.h"

namespace rpr {

LrSchedule parse_lr_schedule(const std::string& text) {
  if (text == "constant") return LrSchedule::kConstant;
  if (text == "step") return LrSchedule::kStep;
  if (text == "cosine") return LrSchedule::kCosine;
  throw ConfigError(str_cat("schedule must be 'constant', 'step' or 'cosine' (got '", text, "')"));
}

std::string to_string(LrSchedule schedule) {
  switch (schedule) {
    case LrSchedule::kConstant:
      return "constant";
    case LrSchedule::kStep:
      return "step";
    case LrSchedule::kCosine:
      return "cosine";
  }
  return "constant";
}

TrainPrecision parse_train_precision(const std::string& text) {
  if (text == "fp32") return TrainPrecision::kFloat32;
  if (text == "bf16") return TrainPrecision::kBFloat16;
  if (text == "auto") return TrainPrecision::kAuto;
  throw ConfigError(str_cat("precision must be 'fp32', 'bf16' or 'auto' (got '", text, "')"));
}

std::string to_string(TrainPrecision precision) {
  switch (precision) {
    case TrainPrecision::kFloat32:
      return "fp32";
    case TrainPrecision::kBFloat16:
      return "bf16";
    case TrainPrecision::kAuto:
      return "auto";
  }
  return "?";
}

ChannelsLast parse_channels_last(const std::string& text) {
  if (text == "false") return ChannelsLast::kOff;
  if (text == "true") return ChannelsLast::kOn;
  if (text == "auto") return ChannelsLast::kAuto;
  throw ConfigError(str_cat("channels_last must be 'true', 'false' or 'auto' (got '", text, "')"));
}

std::string to_string(ChannelsLast setting) {
  switch (setting) {
    case ChannelsLast::kOff:
      return "false";
    case ChannelsLast::kOn:
      return "true";
    case ChannelsLast::kAuto:
      return "auto";
  }
  return "?";
}

ValidationMode parse_validation_mode(const std::string& text) {
  if (text == "sequences") return ValidationMode::kSequences;
  if (text == "fraction") return ValidationMode::kFraction;
  if (text == "none") return ValidationMode::kNone;
  throw ConfigError(str_cat("mode must be 'sequences', 'fraction' or 'none' (got '", text, "')"));
}

std::string to_string(ValidationMode mode) {
  switch (mode) {
    case ValidationMode::kSequences:
      return "sequences";
    case ValidationMode::kFraction:
      return "fraction";
    case ValidationMode::kNone:
      return "none";
  }
  return "sequences";
}

void TrainOptions::check() const {
  if (epochs < 1) throw ConfigError(str_cat("epochs must be >= 1 (got ", epochs, ")"));
  if (steps_per_epoch < 0) {
    throw ConfigError(
        str_cat("steps_per_epoch must be >= 0 (0: a full pass) (got ", steps_per_epoch, ")"));
  }
  if (!(lr > 0) || !std::isfinite(lr)) throw ConfigError(str_cat("lr must be > 0 (got ", lr, ")"));
  if (!(weight_decay >= 0)) {
    throw ConfigError(str_cat("weight_decay must be >= 0 (got ", weight_decay, ")"));
  }
  if (!(adam_beta1 >= 0 && adam_beta1 < 1)) {
    throw ConfigError(str_cat("adam_beta1 must be in [0, 1) (got ", adam_beta1, ")"));
  }
  if (!(adam_beta2 >= 0 && adam_beta2 < 1)) {
    throw ConfigError(str_cat("adam_beta2 must be in [0, 1) (got ", adam_beta2, ")"));
  }
  if (warmup_steps < 0) {
    throw ConfigError(str_cat("warmup_steps must be >= 0 (got ", warmup_steps, ")"));
  }
  if (step_epochs < 1)
    throw ConfigError(str_cat("step_epochs must be >= 1 (got ", step_epochs, ")"));
  if (!(step_gamma > 0 && step_gamma <= 1)) {
    throw ConfigError(str_cat("step_gamma must be in (0, 1] (got ", step_gamma, ")"));
  }
  if (!(min_lr_factor >= 0 && min_lr_factor <= 1)) {
    throw ConfigError(str_cat("min_lr_factor must be in [0, 1] (got ", min_lr_factor, ")"));
  }
  if (threads < 0) {
    throw ConfigError(str_cat("threads must be >= 0 (0: all cores) (got ", threads, ")"));
  }
  if (blas_threads < 0) {
    throw ConfigError(str_cat("blas_threads must be >= 0 (0: the BLAS library's default) (got ",
                              blas_threads, ")"));
  }
  if (checkpoint_every_steps < 0) {
    throw ConfigError(
        str_cat("checkpoint_every_steps must be >= 0 (0: off) (got ", checkpoint_every_steps, ")"));
  }
  if (checkpoint_every_epochs < 1) {
    throw ConfigError(
        str_cat("checkpoint_every_epochs must be >= 1 (got ", checkpoint_every_epochs, ")"));
  }
  if (log_every < 1) throw ConfigError(str_cat("log_every must be >= 1 (got ", log_every, ")"));
}

int TrainOptions::resolved_threads() const { return deterministic ? 1 : resolve_threads(threads); }

void ValidationOptions::check() const {
  if (holdout < 1) throw ConfigError(str_cat("holdout must be >= 1 (got ", holdout, ")"));
  if (!(fraction > 0 && fraction < 1)) {
    throw ConfigError(str_cat("fraction must be in (0, 1) (got ", fraction, ")"));
  }
  if (max_pairs < 0)
    throw ConfigError(str_cat("max_pairs must be >= 0 (0: all) (got ", max_pairs, ")"));
  if (every_epochs < 1) {
    throw ConfigError(str_cat("every_epochs must be >= 1 (got ", every_epochs, ")"));
  }
}

SceneWeighting parse_scene_weighting(const std::string& text) {
  if (text == "proportional") return SceneWeighting::kProportional;
  if (text == "balanced") return SceneWeighting::kBalanced;
  throw ConfigError(
      str_cat("scene_weighting must be 'proportional' or 'balanced' (got '", text, "')"));
}

std::string to_string(SceneWeighting weighting) {
  return weighting == SceneWeighting::kBalanced ? "balanced" : "proportional";
}

void PairSelectionOptions::check() const {
  if (!(min_overlap >= 0 && min_overlap <= 1)) {
    throw ConfigError(str_cat("min_overlap must be in [0, 1] (got ", min_overlap, ")"));
  }
  if (!(max_overlap >= min_overlap && max_overlap <= 1)) {
    throw ConfigError(str_cat("max_overlap must be in [min_overlap, 1] = [", min_overlap,
                              ", 1] (got ", max_overlap, ")"));
  }
  if (max_pairs < 0)
    throw ConfigError(str_cat("max_pairs must be >= 0 (0: all) (got ", max_pairs, ")"));
}

}  // namespace rpr
