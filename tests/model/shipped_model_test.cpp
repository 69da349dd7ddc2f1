// The model shipped in the repository (models/synth_multiroom.pt, docs/model.md "The shipped
// model") is usable for retrieval as well as for decoding: its retrieval descriptors of different
// images are unit vectors that differ (rpr reloc refuses a zero descriptor), and it holds no
// subnormal float, which costs a microcode assist per operation on Intel CPUs when read without
// util/float_env.h's flush. Both failed for the file trained before the trainer's fix for
// parameters the loss does not reach (stage 4 and the descriptor head decayed to ~1e-38).
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <cmath>
#include <limits>

#include "model/model.h"
#include "test_util.h"

namespace rpr {
namespace {

std::string shipped_model() { return test::source_dir() + "/models/synth_multiroom.pt"; }

TEST(ShippedModel, HoldsNoSubnormalFloat) {
  Model model = load_model(shipped_model());
  ASSERT_TRUE(model.siamese);
  const float tiny = std::numeric_limits<float>::min();
  int64_t tensors = 0;
  for (const auto& item : model.module()->named_parameters()) {
    const torch::Tensor a = item.value().abs();
    EXPECT_EQ(((a > 0) & (a < tiny)).sum().item<int64_t>(), 0) << item.key();
    ++tensors;
  }
  EXPECT_GT(tensors, 50);
}

TEST(ShippedModel, GivesDistinctUnitDescriptors) {
  Model model = load_model(shipped_model());
  ASSERT_TRUE(model.siamese);
  model.siamese->eval();
  torch::NoGradGuard no_grad;
  // Four images at the model's input size (96 x 72): a horizontal ramp, a vertical ramp, a
  // checkerboard and noise, normalised like the eval transform's output (zero mean, unit scale).
  torch::manual_seed(5);
  const torch::Tensor x = torch::linspace(-1, 1, 96).view({1, 1, 1, 96}).expand({1, 3, 72, 96});
  const torch::Tensor y = torch::linspace(-1, 1, 72).view({1, 1, 72, 1}).expand({1, 3, 72, 96});
  const torch::Tensor checker = (torch::arange(96).view({1, 96}).div(8, "floor") +
                                 torch::arange(72).view({72, 1}).div(8, "floor"))
                                    .remainder(2)
                                    .mul(2)
                                    .sub(1)
                                    .to(torch::kFloat32)
                                    .view({1, 1, 72, 96})
                                    .expand({1, 3, 72, 96});
  const torch::Tensor images = torch::cat({x, y, checker, torch::randn({1, 3, 72, 96})});
  const torch::Tensor d = model.siamese->descriptor(images.contiguous());
  ASSERT_EQ(d.size(0), 4);
  const torch::Tensor norms = d.norm(2, 1);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(norms[i].item<double>(), 1.0, 1e-4) << "image " << i;
  const torch::Tensor cosines = d.matmul(d.t());
  for (int i = 0; i < 4; ++i) {
    for (int j = i + 1; j < 4; ++j) {
      EXPECT_LT(cosines[i][j].item<double>(), 0.999) << "images " << i << " and " << j;
    }
  }
}

}  // namespace
}  // namespace rpr
