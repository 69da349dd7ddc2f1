// The pose decoder's factorised evaluation (project_anchor, project_query, decode_projected)
// against its plain forward() on the gathered descriptors, for every decoder shape the options
// allow (decoder_hidden: none, one or several Linear + activation layers; ReLU or leaky ReLU).
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "model/rpr_model.h"
#include "torch_test_util.h"
#include "util/error.h"

namespace rpr {
namespace {

using test::max_abs_diff;
using test::TorchTest;

using DecoderTest = TorchTest;

torch::Tensor unit_rows(int64_t rows, int64_t dim) {
  const torch::Tensor d = torch::randn({rows, dim});
  return d / d.norm(2, {1}, /*keepdim=*/true);
}

struct DecoderShape {
  int descriptor_dim;
  std::vector<int> hidden;
};

// Equal within float rounding: outputs are O(1) and the two paths sum the same products in
// another order (measured: at most 5e-7), so a bound of 1e-5 relative to the largest output
// magnitude leaves a margin for other BLAS kernels and fails on any wrong index, bias or scale.
TEST_F(DecoderTest, FactorisedPathEqualsForwardForEveryShape) {
  const std::vector<DecoderShape> shapes = {
      {32, {}}, {32, {64}}, {256, {512, 256}}, {16, {24, 12, 8}}, {8, {1}}};
  for (const DecoderShape& shape : shapes) {
    SCOPED_TRACE(::testing::Message() << "D " << shape.descriptor_dim << ", " << shape.hidden.size()
                                      << " hidden layers");
    PoseDecoder decoder(shape.descriptor_dim, shape.hidden);
    // Non-zero head biases, so that a lost or doubled bias shows.
    decoder->set_bias(torch::randn({3}), torch::randn({4}));
    decoder->eval();
    torch::NoGradGuard no_grad;
    // Two full chunks of 4096 pairs and a partial one.
    const int64_t anchors = 13, queries = 7, pairs = 2 * 4096 + 123;
    const torch::Tensor d_anchor = unit_rows(anchors, shape.descriptor_dim);
    const torch::Tensor d_query = unit_rows(queries, shape.descriptor_dim);
    const torch::Tensor anchor_rows = torch::randint(anchors, {pairs}, torch::kInt64);
    const torch::Tensor query_rows = torch::randint(queries, {pairs}, torch::kInt64);

    const torch::Tensor p_anchor = decoder->project_anchor(d_anchor);
    const torch::Tensor p_query = decoder->project_query(d_query);
    const int64_t h = shape.hidden.empty() ? 7 : shape.hidden[0];
    EXPECT_EQ(decoder->projection_dim(), h);
    EXPECT_EQ(p_anchor.sizes().vec(), (std::vector<int64_t>{anchors, h}));
    EXPECT_EQ(p_query.sizes().vec(), (std::vector<int64_t>{queries, h}));

    const PosePrediction factorised =
        decoder->decode_projected(p_anchor, p_query, anchor_rows, query_rows);
    const PosePrediction plain = decoder->forward(d_anchor.index_select(0, anchor_rows),
                                                  d_query.index_select(0, query_rows));
    ASSERT_EQ(factorised.translation.sizes().vec(), (std::vector<int64_t>{pairs, 3}));
    ASSERT_EQ(factorised.rotation.sizes().vec(), (std::vector<int64_t>{pairs, 4}));
    const double scale = 1.0 + std::max(plain.translation.abs().max().item<double>(),
                                        plain.rotation.abs().max().item<double>());
    EXPECT_LT(max_abs_diff(factorised.translation, plain.translation), 1e-5 * scale);
    EXPECT_LT(max_abs_diff(factorised.rotation, plain.rotation), 1e-5 * scale);
    // The outputs vary across pairs, so the comparison is not between constants.
    EXPECT_GT(plain.translation.std().item<double>(), 1e-4);
  }
}

// The decoder by hand: translation = W_t relu(W_1 s [d_a; d_q] + b_1) + b_t, s = sqrt(D), written
// out with elementwise tensor ops.
TEST_F(DecoderTest, DecoderMatchesTheFormula) {
  const int d = 16;
  PoseDecoder decoder(d, std::vector<int>{32});
  decoder->set_bias(torch::randn({3}), torch::randn({4}));
  torch::NoGradGuard no_grad;
  const torch::Tensor d_a = unit_rows(64, d), d_q = unit_rows(64, d);
  auto params = decoder->named_parameters();
  const torch::Tensor z =
      torch::mm(torch::cat({d_a, d_q}, 1) * std::sqrt(double(d)), params["mlp.0.weight"].t()) +
      params["mlp.0.bias"];
  ASSERT_GT((z < 0).sum().item<int64_t>(), 0);  // some units are negative: the clipping matters
  const torch::Tensor hidden = torch::where(z > 0, z, torch::zeros_like(z));
  const torch::Tensor expected =
      torch::mm(hidden, params["translation.weight"].t()) + params["translation.bias"];
  EXPECT_LT(max_abs_diff(decoder->forward(d_a, d_q).translation, expected), 1e-5);
  // Without the clipping the answer differs, so the comparison sees the nonlinearity.
  const torch::Tensor linear =
      torch::mm(z, params["translation.weight"].t()) + params["translation.bias"];
  EXPECT_GT(max_abs_diff(expected, linear), 1e-4);
}

TEST_F(DecoderTest, NoPairsGiveEmptyPredictions) {
  PoseDecoder decoder(16, std::vector<int>{8});
  torch::NoGradGuard no_grad;
  const torch::Tensor p_anchor = decoder->project_anchor(unit_rows(3, 16));
  const torch::Tensor p_query = decoder->project_query(unit_rows(2, 16));
  const torch::Tensor none = torch::empty({0}, torch::kInt64);
  const PosePrediction p = decoder->decode_projected(p_anchor, p_query, none, none);
  EXPECT_EQ(p.translation.sizes().vec(), (std::vector<int64_t>{0, 3}));
  EXPECT_EQ(p.rotation.sizes().vec(), (std::vector<int64_t>{0, 4}));
}

TEST_F(DecoderTest, BadInputsAreErrors) {
  PoseDecoder decoder(16, std::vector<int>{8});
  const torch::Tensor rows = torch::zeros({4}, torch::kInt64);
  EXPECT_THROW(decoder->project_anchor(torch::randn({3, 15})), InputError);
  EXPECT_THROW(decoder->project_query(torch::randn({16})), InputError);
  // In grad mode: the projections carry the weights' gradient, which the gather would drop.
  const torch::Tensor p_grad = decoder->project_anchor(unit_rows(3, 16));
  ASSERT_TRUE(p_grad.requires_grad());
  EXPECT_THROW(decoder->decode_projected(p_grad, p_grad, rows, rows), InputError);

  torch::NoGradGuard no_grad;
  const torch::Tensor p = decoder->project_anchor(unit_rows(3, 16));
  EXPECT_THROW(decoder->decode_projected(p, p, torch::full({4}, 3, torch::kInt64), rows),
               InputError);  // row 3 of 3
  EXPECT_THROW(decoder->decode_projected(p, p, rows, torch::full({4}, -1, torch::kInt64)),
               InputError);
  EXPECT_THROW(decoder->decode_projected(p, p, rows, torch::zeros({5}, torch::kInt64)),
               InputError);  // 4 anchors, 5 queries
  EXPECT_THROW(decoder->decode_projected(p, p, rows.to(torch::kInt32), rows), InputError);
  EXPECT_THROW(decoder->decode_projected(p.narrow(1, 0, 7), p, rows, rows), InputError);
  EXPECT_THROW(decoder->decode_projected(p.to(torch::kFloat64), p, rows, rows), InputError);
}

}  // namespace
}  // namespace rpr
