#include "model/backbone.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include <ATen/autocast_mode.h>

#include "torch_test_util.h"
#include "util/cpu_features.h"
#include "util/error.h"

namespace rpr {
namespace {

using test::TorchTest;
using ::testing::HasSubstr;

std::map<std::string, std::vector<int64_t>> state_shapes(const torch::nn::Module& module) {
  std::map<std::string, std::vector<int64_t>> shapes;
  for (const auto& p : module.named_parameters()) shapes[p.key()] = p.value().sizes().vec();
  for (const auto& b : module.named_buffers()) shapes[b.key()] = b.value().sizes().vec();
  return shapes;
}

int64_t parameter_count(const torch::nn::Module& module) {
  int64_t count = 0;
  for (const auto& p : module.parameters()) count += p.numel();
  return count;
}

using BackboneTest = TorchTest;

// Key counts and parameter counts of torchvision 0.14's resnet18/34/50 state_dict without fc
// (printed by torchvision itself).
TEST_F(BackboneTest, KeysAndSizesMatchTorchvision) {
  struct Expected {
    int depth;
    size_t keys;
    int64_t parameters;
  };
  for (const Expected& e :
       {Expected{18, 120, 11176512}, Expected{34, 216, 21284672}, Expected{50, 318, 23508032}}) {
    BackboneOptions options;
    options.depth = e.depth;
    Backbone backbone(options);
    const auto shapes = state_shapes(*backbone);
    EXPECT_EQ(shapes.size(), e.keys) << "resnet" << e.depth;
    EXPECT_EQ(parameter_count(*backbone), e.parameters) << "resnet" << e.depth;
  }
  Backbone r18(BackboneOptions{});
  const auto s18 = state_shapes(*r18);
  EXPECT_EQ(s18.at("conv1.weight"), (std::vector<int64_t>{64, 3, 7, 7}));
  EXPECT_EQ(s18.at("bn1.running_var"), (std::vector<int64_t>{64}));
  EXPECT_EQ(s18.at("bn1.num_batches_tracked"), (std::vector<int64_t>{}));
  EXPECT_EQ(s18.at("layer2.0.downsample.0.weight"), (std::vector<int64_t>{128, 64, 1, 1}));
  EXPECT_EQ(s18.at("layer4.1.bn2.running_mean"), (std::vector<int64_t>{512}));
  EXPECT_EQ(s18.count("layer1.0.downsample.0.weight"), 0u);  // no shape change in layer1
  EXPECT_EQ(s18.count("fc.weight"), 0u);

  BackboneOptions o50;
  o50.depth = 50;
  const auto s50 = state_shapes(*Backbone(o50));
  EXPECT_EQ(s50.at("layer1.0.downsample.0.weight"), (std::vector<int64_t>{256, 64, 1, 1}));
  EXPECT_EQ(s50.at("layer3.5.conv3.weight"), (std::vector<int64_t>{1024, 256, 1, 1}));
  // v1.5: the stride sits on the 3x3 convolution, which torchvision also names conv2.
  EXPECT_EQ(s50.at("layer2.0.conv2.weight"), (std::vector<int64_t>{128, 128, 3, 3}));
}

TEST_F(BackboneTest, ForwardShapesPerStemAndDepth) {
  const torch::Tensor images = torch::randn({2, 3, 64, 64});
  BackboneOptions options;
  options.width = 8;
  Backbone standard(options);
  EXPECT_EQ(standard->forward(images).sizes().vec(), (std::vector<int64_t>{2, 64, 2, 2}));
  EXPECT_EQ(standard->out_channels(), 64);
  EXPECT_EQ(standard->stride(), 32);

  options.stem = StemType::kLight;
  Backbone light(options);
  EXPECT_EQ(light->forward(images).sizes().vec(), (std::vector<int64_t>{2, 64, 4, 4}));
  EXPECT_EQ(light->stride(), 16);
  EXPECT_EQ(state_shapes(*light).at("conv1.weight"), (std::vector<int64_t>{8, 3, 3, 3}));

  options.stem = StemType::kStandard;
  options.depth = 50;
  Backbone bottleneck(options);
  EXPECT_EQ(bottleneck->out_channels(), 256);
  EXPECT_EQ(bottleneck->forward(torch::randn({1, 3, 48, 80})).sizes().vec(),
            (std::vector<int64_t>{1, 256, 2, 3}));

  // Stage 3's map is twice as fine with half the channels; stage 4 on it is forward().
  light->eval();
  torch::NoGradGuard no_grad;
  const torch::Tensor stage3 = light->through_stage3(images);
  EXPECT_EQ(stage3.sizes().vec(), (std::vector<int64_t>{2, 32, 8, 8}));
  EXPECT_EQ(light->stage_channels(3), 32);
  EXPECT_EQ(bottleneck->stage_channels(3), 128);
  EXPECT_LT((light->stage4(stage3) - light->forward(images)).abs().max().item<double>(), 1e-6);
}

TEST_F(BackboneTest, BackwardReachesEveryParameter) {
  BackboneOptions options;
  options.width = 4;
  options.depth = 34;
  Backbone backbone(options);
  backbone->train();
  backbone->forward(torch::randn({3, 3, 64, 64})).pow(2).mean().backward();
  for (const auto& p : backbone->named_parameters()) {
    ASSERT_TRUE(p.value().grad().defined()) << p.key();
    EXPECT_GT(p.value().grad().abs().sum().item<double>(), 0.0) << p.key();
  }
}

TEST_F(BackboneTest, TorchvisionInitialisation) {
  BackboneOptions options;
  options.width = 16;
  Backbone backbone(options);
  const auto params = backbone->named_parameters();
  // Kaiming normal, fan-out mode: std = sqrt(2 / (out_channels * k * k)).
  const torch::Tensor w = params["layer4.0.conv1.weight"];  // [128, 64, 3, 3]
  const double expected_std = std::sqrt(2.0 / (128 * 9));
  EXPECT_NEAR(w.std().item<double>(), expected_std, 0.05 * expected_std);
  EXPECT_TRUE(torch::equal(params["bn1.weight"], torch::ones({16})));
  EXPECT_TRUE(torch::equal(params["bn1.bias"], torch::zeros({16})));
}

TEST_F(BackboneTest, RejectsBadOptionsAndInputs) {
  BackboneOptions options;
  options.depth = 20;
  try {
    Backbone backbone(options);
    FAIL() << "depth 20 accepted";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("depth must be 18, 34 or 50 (got 20)"));
  }
  options.depth = 18;
  options.width = 0;
  EXPECT_THROW(options.check(), ConfigError);
  EXPECT_THROW(parse_stem_type("tiny"), ConfigError);
  EXPECT_EQ(parse_stem_type(to_string(StemType::kLight)), StemType::kLight);

  options.width = 4;
  Backbone backbone(options);
  EXPECT_THROW(backbone->forward(torch::randn({2, 1, 32, 32})), InputError);
}

// ||a - b|| / ||b||.
double relative_error(const torch::Tensor& a, const torch::Tensor& b) {
  return ((a - b).norm() / b.norm()).item<double>();
}

// bfloat16 convolutions (train.precision bf16) give the float backbone's maps to bfloat16's
// precision (8 significant bits: ~0.4% per rounding) and gradients of the same direction, as
// float tensors, and
// leave autocast off after each call, so the decoder after it runs in float.
TEST_F(BackboneTest, Bfloat16ComputeMatchesFloatToItsPrecision) {
  const CpuBf16 cpu = cpu_bf16();
  if (!cpu.native) GTEST_SKIP() << "no bfloat16 instructions here (" << cpu.detail << ")";
  BackboneOptions options;
  options.width = 16;
  options.stem = StemType::kLight;
  Backbone backbone(options);
  backbone->train();
  const torch::Tensor images = torch::randn({4, 3, 48, 64});
  const torch::Tensor direction = torch::randn({4, backbone->out_channels(), 3, 4});
  auto run = [&](torch::ScalarType dtype) {
    backbone->set_compute_dtype(dtype);
    for (auto& p : backbone->parameters()) p.mutable_grad().reset();
    const torch::Tensor stage3 = backbone->through_stage3(images);
    const torch::Tensor map = backbone->forward(images);
    (map * direction).sum().backward();
    std::vector<torch::Tensor> grads;
    for (const auto& p : backbone->parameters()) grads.push_back(p.grad().reshape({-1}));
    return std::make_tuple(stage3, map, torch::cat(grads));
  };
  const auto [s3_f, map_f, grad_f] = run(torch::kFloat);
  const auto [s3_b, map_b, grad_b] = run(torch::kBFloat16);
  EXPECT_FALSE(at::autocast::is_cpu_enabled());
  EXPECT_EQ(s3_b.scalar_type(), torch::kFloat);
  EXPECT_EQ(map_b.scalar_type(), torch::kFloat);
  EXPECT_EQ(grad_b.scalar_type(), torch::kFloat);
  for (const auto& p : backbone->parameters()) EXPECT_EQ(p.scalar_type(), torch::kFloat);
  const double e3 = relative_error(s3_b, s3_f);
  const double e4 = relative_error(map_b, map_f);
  const double eg = relative_error(grad_b, grad_f);
  EXPECT_GT(e4, 0.0) << "bfloat16 gave float's result bit for bit: did it run?";
  EXPECT_LT(e3, 0.03);  // measured 0.021
  EXPECT_LT(e4, 0.06);  // 0.035
  // The gradient of a random direction at initialisation loses more through batch norm's
  // centring (measured 0.32 here; PyTorch's own CPU autocast gives 0.21-0.25 on a like
  // network): it must still point the same way.
  EXPECT_LT(eg, 0.5);
  const double cosine =
      (grad_b * grad_f).sum().item<double>() / (grad_b.norm() * grad_f.norm()).item<double>();
  EXPECT_GT(cosine, 0.9);

  // The weights cast for one call are not reused by the next (autocast's cache is cleared):
  // after an update the bfloat16 map follows the new weights.
  {
    torch::NoGradGuard no_grad;
    backbone->named_parameters()["layer1.0.conv1.weight"].mul_(-2.0);
  }
  backbone->set_compute_dtype(torch::kFloat);
  const torch::Tensor updated_f = backbone->forward(images);
  backbone->set_compute_dtype(torch::kBFloat16);
  const torch::Tensor updated_b = backbone->forward(images);
  EXPECT_GT(relative_error(updated_f, map_f), 0.05);  // the update moved the map
  EXPECT_LT(relative_error(updated_b, updated_f), 0.06);
}

TEST_F(BackboneTest, ComputeTypeIsFloatOrBfloat16) {
  Backbone backbone(BackboneOptions{});
  EXPECT_EQ(backbone->compute_dtype(), torch::kFloat);
  try {
    backbone->set_compute_dtype(torch::kHalf);
    FAIL() << "half accepted";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("compute type must be float or bfloat16"));
  }
  EXPECT_EQ(backbone->compute_dtype(), torch::kFloat);
}

}  // namespace
}  // namespace rpr
