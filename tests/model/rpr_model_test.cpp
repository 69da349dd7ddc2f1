#include "model/rpr_model.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "torch_test_util.h"
#include "util/error.h"

namespace rpr {
namespace {

using test::max_abs_diff;
using test::tiny_model_options;
using test::TorchTest;

using RprModelTest = TorchTest;

TEST_F(RprModelTest, ForwardShapesAndUnitDescriptors) {
  RprModel model(tiny_model_options());
  const torch::Tensor pairs = torch::randn({3, 2, 3, 64, 64});
  const PosePrediction pred = model->forward(pairs);
  EXPECT_EQ(pred.translation.sizes().vec(), (std::vector<int64_t>{3, 3}));
  EXPECT_EQ(pred.rotation.sizes().vec(), (std::vector<int64_t>{3, 4}));

  const torch::Tensor d = model->descriptor(torch::randn({5, 3, 64, 64}));
  EXPECT_EQ(d.sizes().vec(), (std::vector<int64_t>{5, 32}));
  const torch::Tensor norms = d.norm(2, {1});
  EXPECT_LT(max_abs_diff(norms, torch::ones({5})), 1e-5);

  const torch::Tensor q = normalize_quaternion(torch::tensor({{0.0f, 3.0f, 0.0f, 4.0f}}));
  EXPECT_LT(max_abs_diff(q, torch::tensor({{0.0f, 0.6f, 0.0f, 0.8f}})), 1e-7);
}

TEST_F(RprModelTest, OneParameterSetForBothBranches) {
  RprModel model(tiny_model_options());
  size_t backbone = 0, descriptor = 0, decoder = 0;
  for (const auto& p : model->named_parameters()) {
    const std::string& key = p.key();
    if (key.rfind("backbone.", 0) == 0)
      ++backbone;
    else if (key.rfind("descriptor.", 0) == 0)
      ++descriptor;
    else if (key.rfind("decoder.", 0) == 0)
      ++decoder;
    else
      ADD_FAILURE() << "unexpected parameter " << key;
  }
  EXPECT_EQ(backbone, model->backbone()->parameters().size());
  EXPECT_EQ(backbone, 60u);  // ResNet-18 without fc: 20 convs + 20 BNs x 2
  EXPECT_EQ(descriptor, 2u);
  EXPECT_EQ(decoder, 6u);  // mlp.0, translation, rotation: weight + bias each
}

// In eval mode (no batch statistics) a pair's prediction is the decoder on the two images'
// descriptors, and the backbone's gradient is the sum of the gradients through the anchor
// branch and through the query branch: one set of weights receives both.
TEST_F(RprModelTest, SharedWeightsGetGradientsFromBothBranches) {
  RprModel model(tiny_model_options());
  model->eval();
  const torch::Tensor pairs = torch::randn({2, 2, 3, 64, 64});
  const torch::Tensor anchors = pairs.select(1, 0);
  const torch::Tensor queries = pairs.select(1, 1);
  const torch::Tensor weight = model->backbone()->named_parameters()["layer1.0.conv1.weight"];
  auto objective = [](const PosePrediction& p) {
    return p.translation.sum() + p.rotation.pow(2).sum();
  };

  const PosePrediction joint = model->forward(pairs);
  const PosePrediction separate =
      model->decode(model->descriptor(anchors), model->descriptor(queries));
  EXPECT_LT(max_abs_diff(joint.translation, separate.translation), 1e-5);
  EXPECT_LT(max_abs_diff(joint.rotation, separate.rotation), 1e-5);

  model->zero_grad();
  objective(joint).backward();
  const torch::Tensor both = weight.grad().clone();

  model->zero_grad();
  objective(model->decode(model->descriptor(anchors), model->descriptor(queries).detach()))
      .backward();
  const torch::Tensor through_anchor = weight.grad().clone();

  model->zero_grad();
  objective(model->decode(model->descriptor(anchors).detach(), model->descriptor(queries)))
      .backward();
  const torch::Tensor through_query = weight.grad().clone();

  EXPECT_GT(through_anchor.abs().sum().item<double>(), 0.0);
  EXPECT_GT(through_query.abs().sum().item<double>(), 0.0);
  EXPECT_LT(max_abs_diff(both, through_anchor + through_query),
            1e-4 * both.abs().max().item<double>());
}

TEST_F(RprModelTest, TrainModeBackwardReachesEveryParameter) {
  RprModel model(tiny_model_options());
  model->train();
  const PosePrediction pred = model->forward(torch::randn({2, 2, 3, 64, 64}));
  (pred.translation.pow(2).sum() + normalize_quaternion(pred.rotation).select(1, 1).sum())
      .backward();
  for (const auto& p : model->named_parameters()) {
    ASSERT_TRUE(p.value().grad().defined()) << p.key();
    EXPECT_GT(p.value().grad().abs().sum().item<double>(), 0.0) << p.key();
  }
}

TEST_F(RprModelTest, AnchorAndQueryAreNotInterchangeable) {
  RprModel model(tiny_model_options());
  model->eval();
  const torch::Tensor pairs = torch::randn({2, 2, 3, 64, 64});
  const torch::Tensor swapped = pairs.flip({1});
  const PosePrediction a = model->forward(pairs);
  const PosePrediction b = model->forward(swapped);
  EXPECT_GT(max_abs_diff(a.translation, b.translation), 1e-6);
  // Row order is the pair order: pair 1 alone gives row 1 of the batch.
  const PosePrediction one = model->forward(pairs.slice(0, 1, 2));
  EXPECT_LT(max_abs_diff(one.translation, a.translation.slice(0, 1, 2)), 1e-5);
}

TEST_F(RprModelTest, DecoderStartsNearIdentityAndTakesBiases) {
  PoseDecoder decoder(8, std::vector<int>{});
  {
    torch::NoGradGuard no_grad;
    for (auto& p : decoder->named_parameters()) {
      if (p.key().find("weight") != std::string::npos) p.value().zero_();
    }
  }
  const torch::Tensor d = torch::nn::functional::normalize(torch::randn({2, 8}));
  PosePrediction pred = decoder->forward(d, d);
  EXPECT_LT(max_abs_diff(pred.rotation, torch::tensor({1.0f, 0.0f, 0.0f, 0.0f}).expand({2, 4})),
            1e-7);
  EXPECT_LT(max_abs_diff(pred.translation, torch::zeros({2, 3})), 1e-7);
  decoder->set_bias(torch::tensor({1.0f, 2.0f, 3.0f}), torch::tensor({0.0f, 0.0f, 1.0f, 0.0f}));
  pred = decoder->forward(d, d);
  EXPECT_LT(max_abs_diff(pred.translation, torch::tensor({1.0f, 2.0f, 3.0f}).expand({2, 3})), 1e-7);
}

// The grid descriptor against a second computation: the backbone's map cut into its cells by
// hand (a 64 x 96 input gives a 2 x 3 map at output stride 32, so a 2 x 3 grid is one feature
// vector per cell), flattened channel-major and sent through the descriptor layer.
TEST_F(RprModelTest, GridPoolingKeepsTheLayoutOfTheFeatureMap) {
  RprModelOptions options = tiny_model_options();
  options.pool_grid = {2, 3};
  RprModel model(options);
  model->eval();
  torch::NoGradGuard no_grad;
  const torch::Tensor images = torch::randn({2, 3, 64, 96});
  const torch::Tensor map = model->backbone()->forward(images);
  ASSERT_EQ(map.sizes().vec(), (std::vector<int64_t>{2, 64, 2, 3}));
  std::vector<float> flat;
  for (int64_t n = 0; n < 2; ++n) {
    for (int64_t c = 0; c < 64; ++c) {
      for (int64_t r = 0; r < 2; ++r) {
        for (int64_t k = 0; k < 3; ++k) flat.push_back(map[n][c][r][k].item<float>());
      }
    }
  }
  const torch::Tensor features = torch::tensor(flat).reshape({2, 64 * 6});
  torch::nn::Linear layer = nullptr;
  for (const auto& child : model->named_children()) {
    if (child.key() == "descriptor")
      layer = std::dynamic_pointer_cast<torch::nn::LinearImpl>(child.value());
  }
  ASSERT_TRUE(layer);
  EXPECT_EQ(layer->weight.size(1), 64 * 6);
  const torch::Tensor projected = layer(features);
  const torch::Tensor expected = projected / projected.norm(2, {1}, true);
  EXPECT_LT(max_abs_diff(model->descriptor(images), expected), 1e-5);

  // A coarser grid than the map averages neighbouring cells; global pooling is the 1 x 1 grid.
  options.pool_grid = {1, 1};
  RprModel global(options);
  global->eval();
  EXPECT_EQ(global->descriptor(images).size(1), 32);
  options.pool_grid = {4, 4};  // finer than the 2 x 3 map: adaptive pooling repeats cells
  RprModel fine(options);
  fine->eval();
  EXPECT_EQ(fine->descriptor(images).sizes().vec(), (std::vector<int64_t>{2, 32}));
}

TEST_F(RprModelTest, RejectsBadOptionsAndShapes) {
  RprModelOptions options = tiny_model_options();
  options.descriptor_dim = 0;
  EXPECT_THROW(options.check(), ConfigError);
  options = tiny_model_options();
  options.decoder_hidden = {16, -1};
  try {
    options.check();
    FAIL() << "negative hidden width accepted";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("decoder_hidden[1]"));
  }
  options = tiny_model_options();
  options.backbone.depth = 101;
  try {
    options.check();
    FAIL() << "depth 101 accepted";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("backbone.depth"));
  }
  options = tiny_model_options();
  options.pool_grid = {2, 0};
  try {
    options.check();
    FAIL() << "pool grid 2 x 0 accepted";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("pool_grid[1]"));
  }

  RprModel model(tiny_model_options());
  EXPECT_THROW(model->forward(torch::randn({2, 3, 64, 64})), InputError);
  EXPECT_THROW(model->forward(torch::randn({2, 3, 3, 64, 64})), InputError);
  EXPECT_THROW(model->decode(torch::randn({2, 32}), torch::randn({3, 32})), InputError);
  EXPECT_THROW(model->decode(torch::randn({2, 16}), torch::randn({2, 16})), InputError);
}

// tiny_model_options() with the correlation decoder: 8 channels per cell on a 2 x 3 grid (the
// map of a 64 x 96 input at output stride 32).
RprModelOptions tiny_correlation_options() {
  RprModelOptions options = tiny_model_options();
  options.decoder_input = DecoderInput::kCorrelation;
  options.correlation_dim = 8;
  options.correlation_grid = {2, 3};
  return options;
}

// For both correlated stages (the 64 x 96 input's stage 3 map is 4 x 6, its stage 4 map 2 x 3),
// with and without context channels.
TEST_F(RprModelTest, CorrelationCodesAndForwardMatchTheCachedPath) {
  for (const int stage : {4, 3}) {
    SCOPED_TRACE(stage);
    RprModelOptions options = tiny_correlation_options();
    options.correlation_stage = stage;
    const int64_t x = stage == 3 ? 2 : 0;
    options.correlation_context = static_cast<int>(x);
    options.correlation_grid = stage == 4 ? std::array<int, 2>{2, 3} : std::array<int, 2>{4, 6};
    const int64_t g = options.correlation_grid[0] * options.correlation_grid[1];
    RprModel model(options);
    model->eval();
    torch::NoGradGuard no_grad;
    const torch::Tensor pairs = torch::randn({3, 2, 3, 64, 96});
    const torch::Tensor anchors = pairs.select(1, 0).contiguous();
    const torch::Tensor queries = pairs.select(1, 1).contiguous();
    ASSERT_EQ(model->code_dim(), 32 + (8 + x) * g);
    const torch::Tensor ca = model->encode(anchors);
    const torch::Tensor cq = model->encode(queries);
    ASSERT_EQ(ca.sizes().vec(), (std::vector<int64_t>{3, 32 + (8 + x) * g}));
    // The first D columns are the retrieval descriptor; each cell's feature has unit norm.
    EXPECT_LT(max_abs_diff(ca.narrow(1, 0, 32), model->descriptor(anchors)), 1e-6);
    const torch::Tensor cells = ca.narrow(1, 32, 8 * g).view({3, g, 8}).norm(2, {2});
    EXPECT_LT(max_abs_diff(cells, torch::ones({3, g})), 1e-5);
    const PosePrediction cached = model->decode(ca, cq);
    const PosePrediction full = model->forward(pairs);
    EXPECT_LT(max_abs_diff(cached.translation, full.translation), 1e-5);
    EXPECT_LT(max_abs_diff(cached.rotation, full.rotation), 1e-5);
    EXPECT_GT(max_abs_diff(full.translation, model->forward(pairs.flip({1})).translation), 1e-6);
  }
  RprModelOptions options = tiny_correlation_options();
  options.correlation_stage = 2;
  try {
    options.check();
    FAIL() << "correlation stage 2 accepted";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("correlation_stage must be 3 or 4"));
  }
}

// The decoder reads only the cosines between the two images' cells: one rotation of the feature
// space applied to every cell of both images leaves the pose unchanged, while moving one cell's
// feature changes it. (The descriptor decoder's MLP would see the rotation.)
TEST_F(RprModelTest, CorrelationDecoderSeesOnlyCosinesBetweenCells) {
  RprModelOptions options = tiny_correlation_options();
  RprModel model(options);
  model->eval();
  torch::NoGradGuard no_grad;
  CorrelationDecoder decoder = model->correlation();
  ASSERT_TRUE(decoder);
  EXPECT_FALSE(model->decoder());
  const int64_t k = 8, g = 6;
  // Codes are cell-major: [4, g cells, k channels], each cell a unit vector.
  const auto unit_cells = [&](const torch::Tensor& x) {
    return torch::nn::functional::normalize(x, torch::nn::functional::NormalizeFuncOptions().dim(2))
        .flatten(1);
  };
  const torch::Tensor a = unit_cells(torch::randn({4, g, k}));
  const torch::Tensor q = unit_cells(torch::randn({4, g, k}));
  const torch::Tensor rotation = std::get<0>(torch::linalg_qr(torch::randn({k, k})));
  const auto rotate = [&](const torch::Tensor& c) {
    return torch::matmul(c.view({4, g, k}), rotation.t()).flatten(1);
  };
  const PosePrediction p = decoder->forward(a, q);
  const PosePrediction rotated = decoder->forward(rotate(a), rotate(q));
  EXPECT_LT(max_abs_diff(p.translation, rotated.translation), 1e-5);
  EXPECT_LT(max_abs_diff(p.rotation, rotated.rotation), 1e-5);
  torch::Tensor moved = a.clone().view({4, g, k});
  moved.select(1, 0).copy_(q.view({4, g, k}).select(1, 4));
  EXPECT_GT(max_abs_diff(p.translation, decoder->forward(moved.flatten(1), q).translation), 1e-6);

  // The parameters: no descriptor decoder; the heads' biases are settable as before.
  size_t project = 0;
  for (const auto& named : model->named_parameters()) {
    if (named.key().rfind("decoder.project.", 0) == 0) ++project;
    if (named.key() == "decoder.mlp.0.weight") {
      EXPECT_EQ(named.value().size(1), 64 * g);
    }
  }
  EXPECT_EQ(project, 2u);
  model->set_decoder_bias(torch::tensor({1.0f, 2.0f, 3.0f}),
                          torch::tensor({0.0f, 1.0f, 0.0f, 0.0f}));
  for (auto& named : decoder->named_parameters()) {
    if (named.key().find("weight") != std::string::npos) named.value().zero_();
  }
  const PosePrediction biased = decoder->forward(a, q);
  EXPECT_LT(max_abs_diff(biased.translation, torch::tensor({1.0f, 2.0f, 3.0f}).expand({4, 3})),
            1e-7);

  options.correlation_grid = {2, 33};
  try {
    options.check();
    FAIL() << "correlation grid 2 x 33 accepted";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("correlation_grid[1]"));
  }
  options = tiny_correlation_options();
  options.correlation_dim = 0;
  EXPECT_THROW(options.check(), ConfigError);
  options = tiny_correlation_options();
  options.correlation_context = -1;
  EXPECT_THROW(options.check(), ConfigError);
  EXPECT_THROW(parse_decoder_input("corr"), ConfigError);
  EXPECT_THROW(model->decode(torch::randn({2, 32}), torch::randn({2, 32})), InputError);
}

}  // namespace
}  // namespace rpr
