#include "model/loss.h"

#include <cmath>

#include "util/error.h"

namespace rpr {
namespace {

const LossOptions& checked(const LossOptions& options) {
  options.check();
  return options;
}

}  // namespace

PoseLossImpl::PoseLossImpl(const LossOptions& options)
    : options_(checked(options)),
      alpha_(register_parameter("alpha", torch::tensor(static_cast<float>(options.init_alpha)))),
      beta_(register_parameter("beta", torch::tensor(static_cast<float>(options.init_beta)))) {}

LossOutput PoseLossImpl::forward(const PosePrediction& prediction, const torch::Tensor& t_true,
                                 const torch::Tensor& q_true) {
  const torch::Tensor& t_hat = prediction.translation;
  const torch::Tensor& q_hat = prediction.rotation;
  const int64_t b = t_hat.dim() == 2 ? t_hat.size(0) : -1;
  if (b < 1 || t_hat.size(1) != 3 || !q_hat.sizes().equals({b, 4}) ||
      !t_true.sizes().equals({b, 3}) || !q_true.sizes().equals({b, 4})) {
    throw InputError(
        str_cat("loss: expected predictions [B, 3], [B, 4] and labels [B, 3], [B, 4]"
                " with B >= 1, got ",
                t_hat.sizes(), ", ", q_hat.sizes(), ", ", t_true.sizes(), ", ", q_true.sizes()));
  }
  const torch::Tensor l_t = (t_true - t_hat).norm(2, {1}).mean();
  const torch::Tensor q_unit = normalize_quaternion(q_hat);
  const torch::Tensor l_q =
      torch::minimum((q_true - q_unit).norm(2, {1}), (q_true + q_unit).norm(2, {1})).mean();
  torch::Tensor total;
  if (options_.form == LossForm::kSquared) {
    const torch::Tensor a2 = alpha_ * alpha_;
    const torch::Tensor b2 = beta_ * beta_;
    total = a2 + b2 + torch::exp(-a2) * l_t + torch::exp(-b2) * l_q;
  } else {
    total = alpha_ + beta_ + torch::exp(-alpha_) * l_t + torch::exp(-beta_) * l_q;
  }
  return {total, l_t.detach(), l_q.detach(), alpha_.detach().clone(), beta_.detach().clone()};
}

}  // namespace rpr
