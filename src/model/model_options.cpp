#include "model/model_options.h"

#include <nlohmann/json.hpp>

#include <cmath>

#include "util/error.h"

namespace rpr {

std::string to_string(StemType stem) { return stem == StemType::kStandard ? "standard" : "light"; }

StemType parse_stem_type(const std::string& text) {
  if (text == "standard") return StemType::kStandard;
  if (text == "light") return StemType::kLight;
  throw ConfigError(str_cat("stem must be 'standard' or 'light' (got '", text, "')"));
}

void BackboneOptions::check() const {
  if (depth != 18 && depth != 34 && depth != 50) {
    throw ConfigError(str_cat("depth must be 18, 34 or 50 (got ", depth, ")"));
  }
  if (width < 1 || width > 1024) {
    throw ConfigError(str_cat("width must be in [1, 1024] (got ", width, ")"));
  }
}

std::string to_string(DecoderInput input) {
  return input == DecoderInput::kDescriptors ? "descriptors" : "correlation";
}

DecoderInput parse_decoder_input(const std::string& text) {
  if (text == "descriptors") return DecoderInput::kDescriptors;
  if (text == "correlation") return DecoderInput::kCorrelation;
  throw ConfigError(
      str_cat("decoder_input must be 'descriptors' or 'correlation' (got '", text, "')"));
}

void RprModelOptions::check() const {
  try {
    backbone.check();
  } catch (const ConfigError& e) {
    throw ConfigError(str_cat("backbone.", e.what()));
  }
  if (descriptor_dim < 1 || descriptor_dim > 65536) {
    throw ConfigError(str_cat("descriptor_dim must be in [1, 65536] (got ", descriptor_dim, ")"));
  }
  for (size_t i = 0; i < pool_grid.size(); ++i) {
    if (pool_grid[i] < 1 || pool_grid[i] > 16) {
      throw ConfigError(str_cat("pool_grid[", i, "] must be in [1, 16] (got ", pool_grid[i], ")"));
    }
  }
  if (correlation_dim < 1 || correlation_dim > 4096) {
    throw ConfigError(str_cat("correlation_dim must be in [1, 4096] (got ", correlation_dim, ")"));
  }
  if (correlation_context < 0 || correlation_context > 1024) {
    throw ConfigError(
        str_cat("correlation_context must be in [0, 1024] (got ", correlation_context, ")"));
  }
  if (correlation_stage != 3 && correlation_stage != 4) {
    throw ConfigError(str_cat("correlation_stage must be 3 or 4 (got ", correlation_stage, ")"));
  }
  for (size_t i = 0; i < correlation_grid.size(); ++i) {
    if (correlation_grid[i] < 1 || correlation_grid[i] > 32) {
      throw ConfigError(
          str_cat("correlation_grid[", i, "] must be in [1, 32] (got ", correlation_grid[i], ")"));
    }
  }
  for (size_t i = 0; i < decoder_hidden.size(); ++i) {
    if (decoder_hidden[i] < 1 || decoder_hidden[i] > 65536) {
      throw ConfigError(
          str_cat("decoder_hidden[", i, "] must be in [1, 65536] (got ", decoder_hidden[i], ")"));
    }
  }
}

std::string to_string(ModelType type) { return type == ModelType::kSiamese ? "siamese" : "naive"; }

ModelType parse_model_type(const std::string& text) {
  if (text == "siamese") return ModelType::kSiamese;
  if (text == "naive") return ModelType::kNaive;
  throw ConfigError(str_cat("type must be 'siamese' or 'naive' (got '", text, "')"));
}

void ModelOptions::check() const {
  if (type == ModelType::kSiamese) siamese.check();
  if (type == ModelType::kNaive && !pretrained.empty()) {
    throw ConfigError("pretrained must be empty for the naive model (it has no backbone)");
  }
}

std::string model_options_json(const ModelOptions& options) {
  nlohmann::json json;
  json["type"] = to_string(options.type);
  if (options.type == ModelType::kSiamese) {
    const RprModelOptions& s = options.siamese;
    json["backbone"] = {{"depth", s.backbone.depth},
                        {"width", s.backbone.width},
                        {"stem", to_string(s.backbone.stem)}};
    json["descriptor_dim"] = s.descriptor_dim;
    json["pool_grid"] = s.pool_grid;
    json["decoder_hidden"] = s.decoder_hidden;
    // Only with the correlation decoder, so that the descriptor decoder's options read as
    // before (and match the checkpoints written before decoder_input existed).
    if (s.decoder_input == DecoderInput::kCorrelation) {
      json["decoder_input"] = to_string(s.decoder_input);
      json["correlation_dim"] = s.correlation_dim;
      json["correlation_grid"] = s.correlation_grid;
      json["correlation_stage"] = s.correlation_stage;
      json["correlation_context"] = s.correlation_context;
    }
  }
  return json.dump();
}

ModelOptions model_options_from_json(const std::string& text, const std::string& where) {
  ModelOptions options;
  try {
    const nlohmann::json json = nlohmann::json::parse(text);
    options.type = parse_model_type(json.at("type").get<std::string>());
    if (options.type == ModelType::kSiamese) {
      RprModelOptions& s = options.siamese;
      const nlohmann::json& backbone = json.at("backbone");
      s.backbone.depth = backbone.at("depth").get<int>();
      s.backbone.width = backbone.at("width").get<int>();
      s.backbone.stem = parse_stem_type(backbone.at("stem").get<std::string>());
      s.descriptor_dim = json.at("descriptor_dim").get<int>();
      // Checkpoints written before the pooling grid existed pooled globally.
      if (json.contains("pool_grid")) s.pool_grid = json.at("pool_grid").get<std::array<int, 2>>();
      s.decoder_hidden = json.at("decoder_hidden").get<std::vector<int>>();
      // Options of experiments that were removed (CHANGELOG.md): a model trained with one
      // cannot be rebuilt, so it is refused by name rather than loaded as something else.
      for (const char* removed : {"decoder_activation", "correlation_flow"}) {
        if (json.contains(removed)) {
          throw ConfigError(str_cat("'", removed, "' was removed in rpr 0.2 (CHANGELOG.md); ",
                                    "this model was trained with it and cannot be loaded"));
        }
      }
      if (json.contains("decoder_input")) {
        s.decoder_input = parse_decoder_input(json.at("decoder_input").get<std::string>());
        s.correlation_dim = json.at("correlation_dim").get<int>();
        s.correlation_grid = json.at("correlation_grid").get<std::array<int, 2>>();
        s.correlation_stage = json.at("correlation_stage").get<int>();
        // Written by every correlation model since the context channels exist; none before.
        if (json.contains("correlation_context")) {
          s.correlation_context = json.at("correlation_context").get<int>();
        }
      }
    }
    options.check();
  } catch (const nlohmann::json::exception& e) {
    throw InputError(str_cat(where, ": malformed model options '", text, "' (", e.what(), ")"));
  } catch (const ConfigError& e) {
    throw InputError(str_cat(where, ": invalid model options '", text, "' (", e.what(), ")"));
  }
  return options;
}

std::string to_string(LossForm form) { return form == LossForm::kSquared ? "squared" : "kendall"; }

LossForm parse_loss_form(const std::string& text) {
  if (text == "squared") return LossForm::kSquared;
  if (text == "kendall") return LossForm::kKendall;
  throw ConfigError(str_cat("form must be 'squared' or 'kendall' (got '", text, "')"));
}

void LossOptions::check() const {
  if (!std::isfinite(init_alpha) || std::abs(init_alpha) > 20) {
    throw ConfigError(
        str_cat("init_alpha must be finite with |init_alpha| <= 20 (got ", init_alpha, ")"));
  }
  if (!std::isfinite(init_beta) || std::abs(init_beta) > 20) {
    throw ConfigError(
        str_cat("init_beta must be finite with |init_beta| <= 20 (got ", init_beta, ")"));
  }
}

}  // namespace rpr
