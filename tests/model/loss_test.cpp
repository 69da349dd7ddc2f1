#include "model/loss.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "torch_test_util.h"
#include "util/error.h"

namespace rpr {
namespace {

using test::max_abs_diff;
using test::TorchTest;

using LossTest = TorchTest;

// Two pairs worked by hand:
//   pair 0: t_hat = (1, 2, 2), t = 0                    -> L_t = 3
//           q_hat = (2, 0, 0, 0) -> (1, 0, 0, 0), q = (-1, 0, 0, 0): the same rotation, L_q = 0
//           (|q - q_hat| would be 2: the loss must take -q)
//   pair 1: t_hat = 0, t = (3, 4, 0)                    -> L_t = 5
//           q_hat = (0, 0, 0, 3) -> (0, 0, 0, 1), q = (1/sqrt2, 0, 0, 1/sqrt2):
//           |q - q_hat|^2 = 1/2 + (1/sqrt2 - 1)^2 = 2 - sqrt2, |q + q_hat|^2 = 2 + sqrt2
//   mean L_t = 4, mean L_q = sqrt(2 - sqrt2) / 2
struct HandPairs {
  torch::Tensor t_hat = torch::tensor({{1.0f, 2.0f, 2.0f}, {0.0f, 0.0f, 0.0f}}).requires_grad_();
  torch::Tensor q_hat = torch::tensor({{2.0f, 0.0f, 0.0f, 0.0f}, {0.0f, 0.0f, 0.0f, 3.0f}});
  torch::Tensor t = torch::tensor({{0.0f, 0.0f, 0.0f}, {3.0f, 4.0f, 0.0f}});
  float h = static_cast<float>(1.0 / std::sqrt(2.0));
  torch::Tensor q = torch::tensor({{-1.0f, 0.0f, 0.0f, 0.0f}, {h, 0.0f, 0.0f, h}});
  double mean_t = 4.0;
  double mean_q = std::sqrt(2.0 - std::sqrt(2.0)) / 2.0;
};

TEST_F(LossTest, SquaredFormOnHandWorkedValues) {
  HandPairs in;
  LossOptions options;
  options.init_alpha = 0.5;
  options.init_beta = -1.0;
  PoseLoss loss(options);
  const LossOutput out = loss->forward({in.t_hat, in.q_hat}, in.t, in.q);
  const double a = 0.5, b = -1.0;
  EXPECT_NEAR(out.translation.item<double>(), in.mean_t, 1e-6);
  EXPECT_NEAR(out.rotation.item<double>(), in.mean_q, 1e-6);
  EXPECT_NEAR(out.alpha.item<double>(), a, 1e-7);
  EXPECT_NEAR(out.beta.item<double>(), b, 1e-7);
  const double expected =
      a * a + b * b + std::exp(-a * a) * in.mean_t + std::exp(-b * b) * in.mean_q;
  EXPECT_NEAR(out.total.item<double>(), expected, 1e-5);

  out.total.backward();
  // dL/dalpha = 2 alpha - 2 alpha exp(-alpha^2) L_t, likewise for beta with L_q.
  EXPECT_NEAR(loss->alpha().grad().item<double>(), 2 * a - 2 * a * std::exp(-a * a) * in.mean_t,
              1e-5);
  EXPECT_NEAR(loss->beta().grad().item<double>(), 2 * b - 2 * b * std::exp(-b * b) * in.mean_q,
              1e-5);
  // dL/dt_hat_0 = exp(-alpha^2) (t_hat_0 - t_0) / |t_hat_0 - t_0| / B.
  const float w = static_cast<float>(std::exp(-a * a) / 3.0 / 2.0);
  EXPECT_LT(max_abs_diff(in.t_hat.grad()[0], torch::tensor({1.0f, 2.0f, 2.0f}) * w), 1e-6);
}

TEST_F(LossTest, KendallFormOnHandWorkedValues) {
  HandPairs in;
  LossOptions options;
  options.form = LossForm::kKendall;
  options.init_alpha = 0.5;  // s_t
  options.init_beta = -1.0;  // s_q
  PoseLoss loss(options);
  const LossOutput out = loss->forward({in.t_hat, in.q_hat}, in.t, in.q);
  const double s_t = 0.5, s_q = -1.0;
  EXPECT_NEAR(out.total.item<double>(),
              s_t + s_q + std::exp(-s_t) * in.mean_t + std::exp(-s_q) * in.mean_q, 1e-5);
  out.total.backward();
  EXPECT_NEAR(loss->alpha().grad().item<double>(), 1 - std::exp(-s_t) * in.mean_t, 1e-5);
  EXPECT_NEAR(loss->beta().grad().item<double>(), 1 - std::exp(-s_q) * in.mean_q, 1e-5);
}

TEST_F(LossTest, QuaternionSignDoesNotMatter) {
  const torch::Tensor q_hat = torch::randn({16, 4}) * 3;
  const torch::Tensor q = torch::nn::functional::normalize(
      torch::randn({16, 4}), torch::nn::functional::NormalizeFuncOptions().dim(1));
  const torch::Tensor t = torch::zeros({16, 3});
  PoseLoss loss;
  const double plus = loss->forward({t, q_hat}, t, q).rotation.item<double>();
  const double minus = loss->forward({t, q_hat}, t, -q).rotation.item<double>();
  const double flipped = loss->forward({t, -q_hat}, t, q).rotation.item<double>();
  EXPECT_NEAR(plus, minus, 1e-6);
  EXPECT_NEAR(plus, flipped, 1e-6);
  // Independent: per row, the distance to the nearer of the two unit quaternions.
  const torch::Tensor unit = q_hat / q_hat.norm(2, {1}, true);
  double sum = 0;
  for (int i = 0; i < 16; ++i) {
    sum += std::min((q[i] - unit[i]).norm().item<double>(), (q[i] + unit[i]).norm().item<double>());
  }
  EXPECT_NEAR(plus, sum / 16, 1e-6);
  EXPECT_LE(plus, std::sqrt(2.0) + 1e-6);
}

TEST_F(LossTest, PerfectPredictionHasZeroErrorAndFiniteGradients) {
  const torch::Tensor t = torch::randn({4, 3});
  const torch::Tensor q = torch::nn::functional::normalize(
      torch::randn({4, 4}), torch::nn::functional::NormalizeFuncOptions().dim(1));
  const torch::Tensor t_hat = t.clone().requires_grad_();
  const torch::Tensor q_hat = (q * 2).requires_grad_();
  PoseLoss loss;
  const LossOutput out = loss->forward({t_hat, q_hat}, t, q);
  EXPECT_NEAR(out.translation.item<double>(), 0.0, 1e-7);
  EXPECT_NEAR(out.rotation.item<double>(), 0.0, 1e-6);
  EXPECT_NEAR(out.total.item<double>(), 2.0, 1e-6);  // alpha^2 + beta^2 at the defaults 1, 1
  out.total.backward();
  EXPECT_TRUE(torch::isfinite(t_hat.grad()).all().item<bool>());
  EXPECT_TRUE(torch::isfinite(q_hat.grad()).all().item<bool>());
}

TEST_F(LossTest, LossParametersAreTrainable) {
  PoseLoss loss;
  const auto params = loss->named_parameters();
  ASSERT_EQ(params.size(), 2u);
  EXPECT_TRUE(params.contains("alpha"));
  EXPECT_TRUE(params.contains("beta"));
  // With L_t = 4 > 1 the optimal alpha^2 is log(L_t): Adam moves alpha there.
  HandPairs in;
  torch::optim::Adam adam(loss->parameters(), torch::optim::AdamOptions(0.05));
  for (int i = 0; i < 400; ++i) {
    adam.zero_grad();
    loss->forward({in.t_hat.detach(), in.q_hat}, in.t, in.q).total.backward();
    adam.step();
  }
  EXPECT_NEAR(std::pow(loss->alpha().item<double>(), 2), std::log(in.mean_t), 0.02);
}

TEST_F(LossTest, RejectsBadOptionsAndShapes) {
  LossOptions options;
  options.init_beta = std::nan("");
  try {
    options.check();
    FAIL() << "NaN accepted";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("init_beta"));
  }
  EXPECT_THROW(parse_loss_form("l1"), ConfigError);
  EXPECT_EQ(parse_loss_form(to_string(LossForm::kKendall)), LossForm::kKendall);
  PoseLoss loss;
  EXPECT_THROW(loss->forward({torch::zeros({2, 3}), torch::zeros({2, 4})}, torch::zeros({3, 3}),
                             torch::zeros({3, 4})),
               InputError);
  EXPECT_THROW(loss->forward({torch::zeros({2, 3}), torch::zeros({2, 3})}, torch::zeros({2, 3}),
                             torch::zeros({2, 4})),
               InputError);
}

}  // namespace
}  // namespace rpr
