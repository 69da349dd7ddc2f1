#pragma once
// The model as a whole: its type (the Siamese regressor or the naive model), its architecture
// options, building it (with the optional pretrained backbone) and its checkpoint file, which
// stores the architecture beside the state so that evaluation rebuilds the model from the file
// alone.
//
// Checkpoint layout (a torch::serialize archive, readable with torch::serialize::InputArchive):
//   "rpr_checkpoint"  int, format version (1)
//   "model_options"   string, JSON with the config's key names, e.g.
//                     {"type":"siamese","backbone":{"depth":18,"width":64,"stem":"standard"},
//                      "descriptor_dim":256,"decoder_hidden":[512,256]}
//   "model"           nested archive: every parameter and buffer by its dotted name
// A trainer's checkpoint can hold these entries next to its own (optimizer, step, RNG) by
// calling write_model() / read_model() on its archive; evaluation then reads the model from the
// trainer's checkpoint with load_model(). The loss's learned alpha and beta (PoseLoss) are not
// part of the model: the trainer writes them with write_state() (model/checkpoint.h) into an
// archive of its own, e.g. archive.write("loss", loss_archive).

#include <torch/torch.h>

#include <memory>
#include <string>

#include "model/model_options.h"
#include "model/naive_model.h"
#include "model/pretrained.h"
#include "model/rpr_model.h"

namespace rpr {

// A built model: exactly one of `siamese` and `naive` is set, as options.type says.
struct Model {
  ModelOptions options;
  RprModel siamese{nullptr};
  NaiveModel naive{nullptr};

  // The set module (for parameters(), train(), eval(), to()).
  std::shared_ptr<torch::nn::Module> module() const;
  // Dispatch to the set module's forward(pairs) / decode(d_anchor, d_query).
  PosePrediction forward(const torch::Tensor& pairs);
  PosePrediction decode(const torch::Tensor& d_anchor, const torch::Tensor& d_query);
};

// Builds the model with torch's current RNG (call torch::manual_seed first). With
// options.pretrained set, loads it into the backbone and fills *report (when given).
Model build_model(const ModelOptions& options, PretrainedReport* report = nullptr);

// Writes the three checkpoint entries above into `archive`.
void write_model(torch::serialize::OutputArchive& archive, const Model& model);
// Rebuilds the model from the archive's entries. Throws InputError naming `where` when an entry
// is missing or the state does not match the stored architecture.
Model read_model(torch::serialize::InputArchive& archive, const std::string& where);
// Loads the archive's state into an existing model. Throws InputError naming `where`, the
// stored and the model's architecture, and the mismatched keys and shapes when they differ.
void read_model_state(torch::serialize::InputArchive& archive, Model& model,
                      const std::string& where);

// The same for a checkpoint file of its own (written atomically).
void save_model(const std::string& path, const Model& model);
Model load_model(const std::string& path);
void load_model_state(const std::string& path, Model& model);

}  // namespace rpr
