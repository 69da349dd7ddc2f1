#include "model/backbone.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "torch_test_util.h"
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

}  // namespace
}  // namespace rpr
