#pragma once
// Helpers for the model tests: a fixture that fixes torch's thread count and seed, and tiny
// model options that keep every test fast.

#include <gtest/gtest.h>
#include <torch/torch.h>

#include "model/rpr_model.h"

namespace rpr::test {

// One torch thread (deterministic, no oversubscription when ctest runs tests in parallel) and a
// fixed torch seed before each test.
class TorchTest : public ::testing::Test {
 protected:
  void SetUp() override {
    torch::set_num_threads(1);
    torch::manual_seed(1234);
  }
};

// A ResNet-18 of width 8 with a 32-d descriptor and a one-layer decoder.
inline RprModelOptions tiny_model_options() {
  RprModelOptions options;
  options.backbone.depth = 18;
  options.backbone.width = 8;
  options.descriptor_dim = 32;
  options.decoder_hidden = {64};
  return options;
}

// Max |a - b| over all elements.
inline double max_abs_diff(const torch::Tensor& a, const torch::Tensor& b) {
  return (a - b).abs().max().item<double>();
}

}  // namespace rpr::test
