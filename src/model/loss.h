#pragma once
// The pose loss with learned weighting of translation and rotation (SPEC section 5; Kendall &
// Cipolla 2017, "Geometric loss functions for camera pose regression with deep learning").
// Per pair, with the prediction's quaternion normalised and the closer of q and -q taken
// (a rotation has two quaternions):
//   L_t = || t - t_hat ||_2,   L_q = min(|| q - q_hat/||q_hat|| ||_2, || q + q_hat/||q_hat|| ||_2)
// then with mean_t, mean_q the batch means of L_t and L_q:
//   squared form (default): L = alpha^2 + beta^2 + exp(-alpha^2) mean_t + exp(-beta^2) mean_q
//   Kendall's form:         L = s_t + s_q + exp(-s_t) mean_t + exp(-s_q) mean_q
// alpha and beta (s_t and s_q in Kendall's form) are torch parameters of this module (keys
// "alpha" and "beta"): optimise them together with the model's parameters. In the squared form
// alpha = 0 is a stationary point (dL/dalpha = 2 alpha (1 - exp(-alpha^2) mean_t)), so a zero
// initial value keeps that weight fixed at 1; Kendall suggests s_t = 0, s_q = -3 for his form.

#include <torch/torch.h>

#include <string>

#include "model/model_options.h"
#include "model/rpr_model.h"

namespace rpr {

// Everything a trainer logs. All are scalar tensors; total carries the graph for backward(),
// the others are detached.
struct LossOutput {
  torch::Tensor total;        // L
  torch::Tensor translation;  // batch mean of L_t (metres)
  torch::Tensor rotation;     // batch mean of L_q (quaternion distance, in [0, sqrt(2)])
  torch::Tensor alpha;        // current alpha (s_t)
  torch::Tensor beta;         // current beta (s_q)
};

class PoseLossImpl : public torch::nn::Module {
 public:
  explicit PoseLossImpl(const LossOptions& options = {});

  // prediction as from RprModel; t_true [B, 3]; q_true [B, 4] (w, x, y, z), unit norm.
  LossOutput forward(const PosePrediction& prediction, const torch::Tensor& t_true,
                     const torch::Tensor& q_true);

  torch::Tensor alpha() const { return alpha_; }
  torch::Tensor beta() const { return beta_; }
  const LossOptions& options() const { return options_; }

 private:
  LossOptions options_;
  torch::Tensor alpha_;
  torch::Tensor beta_;
};
TORCH_MODULE(PoseLoss);

}  // namespace rpr
