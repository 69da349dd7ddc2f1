#include "model/model.h"

#include <nlohmann/json.hpp>

#include <array>

#include "model/checkpoint.h"
#include "util/error.h"

namespace rpr {
namespace {

constexpr int64_t kCheckpointVersion = 1;

}  // namespace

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
