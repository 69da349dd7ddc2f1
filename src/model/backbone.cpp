#include "model/backbone.h"

#include <ATen/autocast_mode.h>

#include <array>

#include "util/error.h"

namespace rpr {
namespace {

namespace nn = torch::nn;

// libtorch's CPU autocast for one scope, as Python's `with torch.autocast("cpu", dtype)`: the
// state is per thread; on leaving the outermost scope the cache of weights cast for it is
// cleared, so the next step casts the updated weights again.
class CpuAutocast {
 public:
  explicit CpuAutocast(torch::ScalarType dtype)
      : was_enabled_(at::autocast::is_cpu_enabled()),
        previous_dtype_(at::autocast::get_autocast_cpu_dtype()) {
    at::autocast::set_cpu_enabled(true);
    at::autocast::set_autocast_cpu_dtype(dtype);
    at::autocast::increment_nesting();
  }
  ~CpuAutocast() {
    if (at::autocast::decrement_nesting() == 0) at::autocast::clear_cache();
    at::autocast::set_cpu_enabled(was_enabled_);
    at::autocast::set_autocast_cpu_dtype(previous_dtype_);
  }
  CpuAutocast(const CpuAutocast&) = delete;
  CpuAutocast& operator=(const CpuAutocast&) = delete;

 private:
  bool was_enabled_;
  torch::ScalarType previous_dtype_;
};

nn::Conv2d conv(int in, int out, int kernel, int stride) {
  return nn::Conv2d(
      nn::Conv2dOptions(in, out, kernel).stride(stride).padding(kernel / 2).bias(false));
}

// torchvision's downsample: 1x1 conv + BN, only where the residual's shape changes.
nn::Sequential make_downsample(int in_channels, int out_channels, int stride) {
  if (stride == 1 && in_channels == out_channels) return nullptr;
  return nn::Sequential(conv(in_channels, out_channels, 1, stride), nn::BatchNorm2d(out_channels));
}

std::array<int, 4> blocks_per_stage(int depth) {
  if (depth == 18) return {2, 2, 2, 2};
  return {3, 4, 6, 3};  // 34 and 50
}

int expansion(int depth) {
  return depth == 50 ? BottleneckImpl::kExpansion : BasicBlockImpl::kExpansion;
}

// Stage `stage` (0..3) of the ResNet: its blocks, named "0", "1", ... as in torchvision.
nn::Sequential make_stage(const BackboneOptions& options, int stage) {
  const int exp = expansion(options.depth);
  const int planes = options.width << stage;
  int in_channels = stage == 0 ? options.width : (options.width << (stage - 1)) * exp;
  nn::Sequential layer;
  for (int i = 0; i < blocks_per_stage(options.depth)[stage]; ++i) {
    const int stride = (i == 0 && stage > 0) ? 2 : 1;
    if (options.depth == 50) {
      layer->push_back(Bottleneck(in_channels, planes, stride));
    } else {
      layer->push_back(BasicBlock(in_channels, planes, stride));
    }
    in_channels = planes * exp;
  }
  return layer;
}

const BackboneOptions& checked(const BackboneOptions& options) {
  options.check();
  return options;
}

}  // namespace

BasicBlockImpl::BasicBlockImpl(int in_channels, int planes, int stride)
    : conv1_(register_module("conv1", conv(in_channels, planes, 3, stride))),
      bn1_(register_module("bn1", nn::BatchNorm2d(planes))),
      conv2_(register_module("conv2", conv(planes, planes, 3, 1))),
      bn2_(register_module("bn2", nn::BatchNorm2d(planes))),
      downsample_(make_downsample(in_channels, planes * kExpansion, stride)) {
  // Optional submodule: registered only where it exists, so the keys match torchvision's.
  if (downsample_) register_module("downsample", downsample_);
}

torch::Tensor BasicBlockImpl::forward(const torch::Tensor& x) {
  torch::Tensor out = torch::relu(bn1_(conv1_(x)));
  out = bn2_(conv2_(out));
  out += downsample_ ? downsample_->forward(x) : x;
  return torch::relu(out);
}

BottleneckImpl::BottleneckImpl(int in_channels, int planes, int stride)
    : conv1_(register_module("conv1", conv(in_channels, planes, 1, 1))),
      bn1_(register_module("bn1", nn::BatchNorm2d(planes))),
      conv2_(register_module("conv2", conv(planes, planes, 3, stride))),
      bn2_(register_module("bn2", nn::BatchNorm2d(planes))),
      conv3_(register_module("conv3", conv(planes, planes * kExpansion, 1, 1))),
      bn3_(register_module("bn3", nn::BatchNorm2d(planes * kExpansion))),
      downsample_(make_downsample(in_channels, planes * kExpansion, stride)) {
  if (downsample_) register_module("downsample", downsample_);
}

torch::Tensor BottleneckImpl::forward(const torch::Tensor& x) {
  torch::Tensor out = torch::relu(bn1_(conv1_(x)));
  out = torch::relu(bn2_(conv2_(out)));
  out = bn3_(conv3_(out));
  out += downsample_ ? downsample_->forward(x) : x;
  return torch::relu(out);
}

BackboneImpl::BackboneImpl(const BackboneOptions& options)
    : options_(checked(options)),
      out_channels_(options.width * 8 * expansion(options.depth)),
      conv1_(register_module("conv1", options.stem == StemType::kStandard
                                          ? conv(3, options.width, 7, 2)
                                          : conv(3, options.width, 3, 2))),
      bn1_(register_module("bn1", nn::BatchNorm2d(options.width))),
      layer1_(register_module("layer1", make_stage(options, 0))),
      layer2_(register_module("layer2", make_stage(options, 1))),
      layer3_(register_module("layer3", make_stage(options, 2))),
      layer4_(register_module("layer4", make_stage(options, 3))) {
  torch::NoGradGuard no_grad;
  for (const auto& module : modules(/*include_self=*/false)) {
    if (auto* c = module->as<nn::Conv2d>()) {
      nn::init::kaiming_normal_(c->weight, 0.0, torch::kFanOut, torch::kReLU);
    }
  }
}

void BackboneImpl::set_compute_dtype(torch::ScalarType dtype) {
  if (dtype != torch::kFloat && dtype != torch::kBFloat16) {
    throw ConfigError(
        str_cat("backbone: compute type must be float or bfloat16 (got ", dtype, ")"));
  }
  compute_dtype_ = dtype;
}

torch::Tensor BackboneImpl::forward(const torch::Tensor& images) {
  if (compute_dtype_ == torch::kFloat) return stage4(through_stage3(images));
  const CpuAutocast autocast(compute_dtype_);
  return layer4_->forward(stage3_of(images)).to(torch::kFloat);
}

torch::Tensor BackboneImpl::through_stage3(const torch::Tensor& images) {
  if (compute_dtype_ == torch::kFloat) return stage3_of(images);
  const CpuAutocast autocast(compute_dtype_);
  return stage3_of(images).to(torch::kFloat);
}

torch::Tensor BackboneImpl::stage4(const torch::Tensor& stage3_map) {
  if (compute_dtype_ == torch::kFloat) return layer4_->forward(stage3_map);
  const CpuAutocast autocast(compute_dtype_);
  return layer4_->forward(stage3_map).to(torch::kFloat);
}

torch::Tensor BackboneImpl::stage3_of(const torch::Tensor& images) {
  if (images.dim() != 4 || images.size(1) != 3) {
    throw InputError(str_cat("backbone: expected images [N, 3, H, W], got ", images.sizes()));
  }
  torch::Tensor x = torch::relu(bn1_(conv1_(images)));
  if (options_.stem == StemType::kStandard) x = torch::max_pool2d(x, 3, 2, 1);
  x = layer1_->forward(x);
  x = layer2_->forward(x);
  return layer3_->forward(x);
}

int BackboneImpl::stride() const { return options_.stem == StemType::kStandard ? 32 : 16; }

}  // namespace rpr
