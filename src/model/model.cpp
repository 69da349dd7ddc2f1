#include "model/model.h"

#include <nlohmann/json.hpp>

#include <array>

#include "model/checkpoint.h"
#include "util/error.h"

namespace rpr {
namespace {

constexpr int64_t kCheckpointVersion = 1;

}  // namespace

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

std::shared_ptr<torch::nn::Module> Model::module() const {
  if (siamese) return siamese.ptr();
  return naive.ptr();
}

PosePrediction Model::forward(const torch::Tensor& pairs) {
  return siamese ? siamese->forward(pairs) : naive->forward(pairs);
}

PosePrediction Model::decode(const torch::Tensor& d_anchor, const torch::Tensor& d_query) {
  return siamese ? siamese->decode(d_anchor, d_query) : naive->decode(d_anchor, d_query);
}

Model build_model(const ModelOptions& options, PretrainedReport* report) {
  options.check();
  Model model;
  model.options = options;
  if (options.type == ModelType::kNaive) {
    model.naive = NaiveModel();
    return model;
  }
  model.siamese = RprModel(options.siamese);
  if (!options.pretrained.empty()) {
    PretrainedReport loaded =
        load_pretrained_backbone(options.pretrained, *model.siamese->backbone());
    if (report) *report = std::move(loaded);
  }
  return model;
}

void write_model(torch::serialize::OutputArchive& archive, const Model& model) {
  archive.write("rpr_checkpoint", c10::IValue(kCheckpointVersion));
  archive.write("model_options", c10::IValue(model_options_json(model.options)));
  torch::serialize::OutputArchive state;
  write_state(state, *model.module());
  archive.write("model", state);
}

namespace {

ModelOptions read_options(torch::serialize::InputArchive& archive, const std::string& where) {
  c10::IValue version;
  if (!archive.try_read("rpr_checkpoint", version) || !version.isInt()) {
    throw InputError(str_cat(where, ": not an rpr model checkpoint (no 'rpr_checkpoint' entry)"));
  }
  if (version.toInt() != kCheckpointVersion) {
    throw InputError(str_cat(where, ": checkpoint format version ", version.toInt(), ", expected ",
                             kCheckpointVersion));
  }
  c10::IValue text;
  if (!archive.try_read("model_options", text) || !text.isString()) {
    throw InputError(str_cat(where, ": checkpoint has no 'model_options' entry"));
  }
  return model_options_from_json(text.toStringRef(), where);
}

torch::serialize::InputArchive state_archive(torch::serialize::InputArchive& archive,
                                             const std::string& where) {
  torch::serialize::InputArchive state;
  if (!archive.try_read("model", state)) {
    throw InputError(str_cat(where, ": checkpoint has no 'model' entry"));
  }
  return state;
}

}  // namespace

Model read_model(torch::serialize::InputArchive& archive, const std::string& where) {
  ModelOptions options = read_options(archive, where);
  Model model = build_model(options);
  torch::serialize::InputArchive state = state_archive(archive, where);
  read_state(state, *model.module(), where);
  return model;
}

void read_model_state(torch::serialize::InputArchive& archive, Model& model,
                      const std::string& where) {
  const ModelOptions stored = read_options(archive, where);
  torch::serialize::InputArchive state = state_archive(archive, where);
  const StateMismatch mismatch = compare_state(state, *model.module());
  if (!mismatch.empty()) {
    throw InputError(str_cat(where, ": checkpoint of another architecture (checkpoint ",
                             model_options_json(stored), ", model ",
                             model_options_json(model.options), "): ", mismatch.describe()));
  }
  read_state(state, *model.module(), where);
}

void save_model(const std::string& path, const Model& model) {
  torch::serialize::OutputArchive archive;
  write_model(archive, model);
  save_archive(archive, path);
}

Model load_model(const std::string& path) {
  torch::serialize::InputArchive archive = open_archive(path);
  return read_model(archive, path);
}

void load_model_state(const std::string& path, Model& model) {
  torch::serialize::InputArchive archive = open_archive(path);
  read_model_state(archive, model, path);
}

}  // namespace rpr
