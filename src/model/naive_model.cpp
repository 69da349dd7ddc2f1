#include "model/naive_model.h"

#include "util/error.h"

namespace rpr {

PoseTensors pose_tensors(const std::vector<Rigid3>& anchor_from_query) {
  const int64_t n = static_cast<int64_t>(anchor_from_query.size());
  torch::Tensor t = torch::empty({n, 3}, torch::kFloat32);
  torch::Tensor q = torch::empty({n, 4}, torch::kFloat32);
  auto ta = t.accessor<float, 2>();
  auto qa = q.accessor<float, 2>();
  for (int64_t i = 0; i < n; ++i) {
    const Rigid3& pose = anchor_from_query[static_cast<size_t>(i)];
    const Eigen::Vector4d wxyz = pose.quaternion_wxyz();
    for (int k = 0; k < 3; ++k) ta[i][k] = static_cast<float>(pose.translation[k]);
    for (int k = 0; k < 4; ++k) qa[i][k] = static_cast<float>(wxyz[k]);
  }
  return {t, q};
}

NaiveModelImpl::NaiveModelImpl()
    : translation_(register_buffer("translation", torch::zeros({3}))),
      rotation_(register_buffer("rotation", torch::tensor({1.0f, 0.0f, 0.0f, 0.0f}))) {}

void NaiveModelImpl::fit(const torch::Tensor& translation, const torch::Tensor& rotation) {
  const int64_t n = translation.dim() == 2 ? translation.size(0) : 0;
  if (n < 1 || translation.size(1) != 3 || !rotation.sizes().equals({n, 4})) {
    throw InputError(str_cat("naive model: expected labels [N, 3] and [N, 4] with N >= 1, got ",
                             translation.sizes(), " and ", rotation.sizes()));
  }
  torch::NoGradGuard no_grad;
  const torch::Tensor q = rotation.to(torch::kFloat64);
  const torch::Tensor m = q.t().matmul(q);                         // sum_i q_i q_i^T, 4x4
  const auto [eigenvalues, eigenvectors] = torch::linalg_eigh(m);  // ascending eigenvalues
  torch::Tensor mean_q = eigenvectors.select(1, 3);
  if (mean_q[0].item<double>() < 0) mean_q = -mean_q;
  mean_q = mean_q / mean_q.norm();
  translation_.copy_(translation.to(torch::kFloat64).mean(0));
  rotation_.copy_(mean_q);
}

void NaiveModelImpl::fit(const std::vector<Rigid3>& anchor_from_query) {
  const PoseTensors labels = pose_tensors(anchor_from_query);
  fit(labels.translation, labels.rotation);
}

PosePrediction NaiveModelImpl::predict(int64_t count) const {
  return {translation_.unsqueeze(0).expand({count, 3}).clone(),
          rotation_.unsqueeze(0).expand({count, 4}).clone()};
}

PosePrediction NaiveModelImpl::forward(const torch::Tensor& pairs) {
  if (pairs.dim() != 5 || pairs.size(1) != 2) {
    throw InputError(
        str_cat("naive model: expected image pairs [B, 2, 3, H, W], got ", pairs.sizes()));
  }
  return predict(pairs.size(0));
}

PosePrediction NaiveModelImpl::decode(const torch::Tensor& d_anchor, const torch::Tensor& d_query) {
  if (d_anchor.dim() != 2 || d_anchor.size(0) != d_query.size(0)) {
    throw InputError(str_cat("naive model: expected two descriptor tensors [B, D], got ",
                             d_anchor.sizes(), " and ", d_query.sizes()));
  }
  return predict(d_anchor.size(0));
}

}  // namespace rpr
