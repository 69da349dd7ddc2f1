#pragma once
// ResNet backbones (He et al. 2016, "Deep Residual Learning for Image Recognition"), our own
// libtorch implementation whose parameter and buffer names are exactly torchvision's
// state_dict keys (conv1, bn1, layer1.0.conv1, layer1.0.downsample.0, ..., without the
// classifier `fc`), so torchvision's ImageNet weights load into it (model/pretrained.h).
// Bottleneck puts the stride on its 3x3 convolution, as torchvision does ("ResNet v1.5").
// Images are float [N, 3, H, W]; the backbone returns the last stage's feature map.

#include <torch/torch.h>

#include <string>

#include "model/model_options.h"

namespace rpr {

// conv3x3 -> BN -> ReLU -> conv3x3 -> BN, plus the (downsampled) input, ReLU. Expansion 1.
class BasicBlockImpl : public torch::nn::Module {
 public:
  static constexpr int kExpansion = 1;
  BasicBlockImpl(int in_channels, int planes, int stride);
  torch::Tensor forward(const torch::Tensor& x);

 private:
  torch::nn::Conv2d conv1_;
  torch::nn::BatchNorm2d bn1_;
  torch::nn::Conv2d conv2_;
  torch::nn::BatchNorm2d bn2_;
  torch::nn::Sequential downsample_{nullptr};  // 1x1 conv + BN where shape changes, else empty
};
TORCH_MODULE(BasicBlock);

// conv1x1 -> BN -> ReLU -> conv3x3 (stride) -> BN -> ReLU -> conv1x1 (x4) -> BN, plus the
// (downsampled) input, ReLU. Expansion 4.
class BottleneckImpl : public torch::nn::Module {
 public:
  static constexpr int kExpansion = 4;
  BottleneckImpl(int in_channels, int planes, int stride);
  torch::Tensor forward(const torch::Tensor& x);

 private:
  torch::nn::Conv2d conv1_;
  torch::nn::BatchNorm2d bn1_;
  torch::nn::Conv2d conv2_;
  torch::nn::BatchNorm2d bn2_;
  torch::nn::Conv2d conv3_;
  torch::nn::BatchNorm2d bn3_;
  torch::nn::Sequential downsample_{nullptr};
};
TORCH_MODULE(Bottleneck);

// The ResNet without its pooling and classifier. Weights are initialised as torchvision does
// (Kaiming-normal fan-out convolutions, BN weight 1 and bias 0).
class BackboneImpl : public torch::nn::Module {
 public:
  explicit BackboneImpl(const BackboneOptions& options = {});

  // images [N, 3, H, W] float -> feature map [N, out_channels(), H / s, W / s] (s = stride(),
  // rounded up per layer as convolutions do).
  torch::Tensor forward(const torch::Tensor& images);
  // The map after stage 3 (output stride stride() / 2), and stage 4 on it:
  // forward(x) == stage4(through_stage3(x)).
  torch::Tensor through_stage3(const torch::Tensor& images);
  torch::Tensor stage4(const torch::Tensor& stage3_map);
  // Channels of stage k's map (1..4; 4: out_channels()).
  int stage_channels(int stage) const { return out_channels_ >> (4 - stage); }

  // Channels of the feature map: 8 * width (BasicBlock) or 32 * width (Bottleneck).
  int out_channels() const { return out_channels_; }
  // Output stride: 32 with the standard stem, 16 with the light one.
  int stride() const;
  const BackboneOptions& options() const { return options_; }

  // The precision of the convolutions: torch::kFloat (default) or torch::kBFloat16, where they
  // run under libtorch's CPU autocast (convolutions in bfloat16 on float weights, whose
  // gradients stay float; batch norm and ReLU on the bfloat16 maps) and each method above
  // returns its map as float. For training on CPUs with bfloat16 instructions
  // (train.precision); not saved with the weights. Throws ConfigError for another type.
  void set_compute_dtype(torch::ScalarType dtype);
  torch::ScalarType compute_dtype() const { return compute_dtype_; }

 private:
  BackboneOptions options_;
  torch::ScalarType compute_dtype_ = torch::kFloat;
  // Stem and stages 1-3 in the current precision (through_stage3 without the cast).
  torch::Tensor stage3_of(const torch::Tensor& images);
  int out_channels_ = 0;
  torch::nn::Conv2d conv1_;
  torch::nn::BatchNorm2d bn1_;
  torch::nn::Sequential layer1_;
  torch::nn::Sequential layer2_;
  torch::nn::Sequential layer3_;
  torch::nn::Sequential layer4_;
};
TORCH_MODULE(Backbone);

}  // namespace rpr
