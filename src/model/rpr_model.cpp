#include "model/rpr_model.h"

#include <cmath>

#include "util/error.h"

namespace rpr {
namespace {

namespace nn = torch::nn;

nn::Sequential make_mlp(int in, const std::vector<int>& hidden) {
  nn::Sequential mlp;
  for (int width : hidden) {
    mlp->push_back(nn::Linear(in, width));
    mlp->push_back(nn::ReLU());
    in = width;
  }
  return mlp;
}

int mlp_out(int in, const std::vector<int>& hidden) { return hidden.empty() ? in : hidden.back(); }

const RprModelOptions& checked(const RprModelOptions& options) {
  options.check();
  return options;
}

}  // namespace

void RprModelOptions::check() const {
  try {
    backbone.check();
  } catch (const ConfigError& e) {
    throw ConfigError(str_cat("backbone.", e.what()));
  }
  if (descriptor_dim < 1 || descriptor_dim > 65536) {
    throw ConfigError(str_cat("descriptor_dim must be in [1, 65536] (got ", descriptor_dim, ")"));
  }
  for (size_t i = 0; i < decoder_hidden.size(); ++i) {
    if (decoder_hidden[i] < 1 || decoder_hidden[i] > 65536) {
      throw ConfigError(
          str_cat("decoder_hidden[", i, "] must be in [1, 65536] (got ", decoder_hidden[i], ")"));
    }
  }
}

torch::Tensor normalize_quaternion(const torch::Tensor& rotation) {
  return rotation / rotation.norm(2, {-1}, /*keepdim=*/true).clamp_min(1e-12);
}

PoseDecoderImpl::PoseDecoderImpl(int descriptor_dim, const std::vector<int>& hidden)
    : descriptor_dim_(descriptor_dim),
      mlp_(register_module("mlp", make_mlp(2 * descriptor_dim, hidden))),
      translation_(
          register_module("translation", nn::Linear(mlp_out(2 * descriptor_dim, hidden), 3))),
      rotation_(register_module("rotation", nn::Linear(mlp_out(2 * descriptor_dim, hidden), 4))) {
  torch::NoGradGuard no_grad;
  translation_->bias.zero_();
  rotation_->bias.copy_(torch::tensor({1.0f, 0.0f, 0.0f, 0.0f}));
}

PosePrediction PoseDecoderImpl::forward(const torch::Tensor& d_anchor,
                                        const torch::Tensor& d_query) {
  if (d_anchor.dim() != 2 || d_anchor.size(1) != descriptor_dim_ ||
      !d_anchor.sizes().equals(d_query.sizes())) {
    throw InputError(str_cat("decoder: expected two descriptor tensors [B, ", descriptor_dim_,
                             "], got ", d_anchor.sizes(), " and ", d_query.sizes()));
  }
  const double scale = std::sqrt(static_cast<double>(descriptor_dim_));
  torch::Tensor x = torch::cat({d_anchor, d_query}, 1) * scale;
  if (!mlp_->is_empty()) x = mlp_->forward(x);
  return {translation_(x), rotation_(x)};
}

void PoseDecoderImpl::set_bias(const torch::Tensor& translation, const torch::Tensor& rotation) {
  torch::NoGradGuard no_grad;
  translation_->bias.copy_(translation.reshape({3}));
  rotation_->bias.copy_(rotation.reshape({4}));
}

RprModelImpl::RprModelImpl(const RprModelOptions& options)
    : options_(checked(options)),
      backbone_(register_module("backbone", Backbone(options.backbone))),
      descriptor_(register_module("descriptor",
                                  nn::Linear(backbone_->out_channels(), options.descriptor_dim))),
      decoder_(register_module("decoder",
                               PoseDecoder(options.descriptor_dim, options.decoder_hidden))) {}

torch::Tensor RprModelImpl::descriptor(const torch::Tensor& images) {
  torch::Tensor features = backbone_->forward(images).mean({2, 3});  // global average pooling
  return torch::nn::functional::normalize(
      descriptor_(features), torch::nn::functional::NormalizeFuncOptions().p(2).dim(1));
}

PosePrediction RprModelImpl::forward(const torch::Tensor& pairs) {
  if (pairs.dim() != 5 || pairs.size(1) != 2 || pairs.size(2) != 3) {
    throw InputError(str_cat("model: expected image pairs [B, 2, 3, H, W], got ", pairs.sizes()));
  }
  const int64_t b = pairs.size(0);
  // [B, 2, 3, H, W] -> [2B, 3, H, W]: rows 2i and 2i+1 are pair i's anchor and query.
  torch::Tensor d = descriptor(pairs.reshape({2 * b, 3, pairs.size(3), pairs.size(4)}));
  d = d.view({b, 2, -1});
  return decoder_->forward(d.select(1, 0), d.select(1, 1));
}

PosePrediction RprModelImpl::decode(const torch::Tensor& d_anchor, const torch::Tensor& d_query) {
  return decoder_->forward(d_anchor, d_query);
}

}  // namespace rpr
