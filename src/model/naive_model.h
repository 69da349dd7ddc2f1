#pragma once
// The naive model (SPEC section 6): predicts the mean training label for every pair. It is a
// model type of its own, "fit" from the training labels and saved and loaded like any
// checkpoint (model/model.h), with the same forward() and decode() as RprModel so that
// everything that evaluates a model can evaluate it.
//   mean translation: the arithmetic mean t_bar of the labels' translations.
//   mean rotation: the chordal L2 mean (geometry/rotation.h's chordal_mean), w >= 0, stored as
//     (w, x, y, z).

#include <torch/torch.h>

#include <vector>

#include "geometry/rigid3.h"
#include "model/rpr_model.h"

namespace rpr {

// Labels as tensors: translations [N, 3] and rotations [N, 4] (w, x, y, z, sign w >= 0),
// float32.
struct PoseTensors {
  torch::Tensor translation;
  torch::Tensor rotation;
};
PoseTensors pose_tensors(const std::vector<Rigid3>& anchor_from_query);

// Buffers (checkpoint keys) "translation" [3] and "rotation" [4]; no parameters. Before fit()
// it predicts the identity pose.
class NaiveModelImpl : public torch::nn::Module {
 public:
  NaiveModelImpl();

  // Sets the prediction to the mean of the labels: translation [N, 3], rotation [N, 4]
  // (w, x, y, z, any sign), N >= 1. Throws InputError for an empty set or wrong shapes.
  void fit(const torch::Tensor& translation, const torch::Tensor& rotation);
  void fit(const std::vector<Rigid3>& anchor_from_query);

  // pairs [B, 2, 3, H, W] (only B is used) -> the mean label for each of the B pairs.
  PosePrediction forward(const torch::Tensor& pairs);
  // d_anchor, d_query [B, D] (only B is used) -> the mean label for each of the B pairs.
  PosePrediction decode(const torch::Tensor& d_anchor, const torch::Tensor& d_query);
  // The mean label for `count` pairs.
  PosePrediction predict(int64_t count) const;

  torch::Tensor translation() const { return translation_; }  // [3]
  torch::Tensor rotation() const { return rotation_; }        // [4] (w, x, y, z), unit

 private:
  torch::Tensor translation_;
  torch::Tensor rotation_;
};
TORCH_MODULE(NaiveModel);

}  // namespace rpr
