#include "model/naive_model.h"

#include "data/pose_codec.h"
#include "geometry/rotation.h"
#include "util/error.h"

namespace rpr {

PoseTensors pose_tensors(const std::vector<Rigid3>& anchor_from_query) {
  const int64_t n = static_cast<int64_t>(anchor_from_query.size());
  torch::Tensor rows = torch::empty({n, kPoseValues}, torch::kFloat32);
  float* data = rows.data_ptr<float>();
  for (int64_t i = 0; i < n; ++i) {
    encode_pose(anchor_from_query[static_cast<size_t>(i)], data + i * kPoseValues);
  }
  return {rows.narrow(1, kTranslationOffset, 3).contiguous(),
          rows.narrow(1, kRotationOffset, 4).contiguous()};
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
  // Float labels are read as they are (each value converted to double, as a float64 copy of
  // the tensor would hold, without the copy: 32 bytes a pair).
  const bool single = rotation.scalar_type() == torch::kFloat32;
  const torch::Tensor q =
      single ? rotation.contiguous() : rotation.to(torch::kFloat64).contiguous();
  std::vector<Eigen::Quaterniond> rotations(static_cast<size_t>(n));
  const auto read = [&](const auto& qa) {
    for (int64_t i = 0; i < n; ++i) {
      rotations[static_cast<size_t>(i)] =
          Eigen::Quaterniond(qa[i][0], qa[i][1], qa[i][2], qa[i][3]);
    }
  };
  if (single) {
    read(q.accessor<float, 2>());
  } else {
    read(q.accessor<double, 2>());
  }
  const Eigen::Quaterniond mean_q = chordal_mean(rotations);
  translation_.copy_(translation.to(torch::kFloat64).mean(0));
  rotation_.copy_(torch::tensor({mean_q.w(), mean_q.x(), mean_q.y(), mean_q.z()}));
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
