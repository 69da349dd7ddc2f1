// Pretrained torchvision weights: torchvision (Python, Debian's python3-torchvision) and our
// C++ backbone give the same feature maps on the same input, after the weights went through
// tools/export_torchvision_backbone.py. Skipped when /usr/bin/python3 cannot import torchvision.
#include "model/pretrained.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <torch/script.h>

#include <cstdlib>
#include <fstream>
#include <memory>

#include "model/model.h"
#include "test_util.h"
#include "torch_test_util.h"
#include "util/error.h"

namespace rpr {
namespace {

using test::TempDir;
using ::testing::HasSubstr;

constexpr char kPython[] = "/usr/bin/python3";
const std::vector<int64_t> kInputShape = {2, 3, 96, 64};

void write_floats(const std::string& path, const torch::Tensor& tensor) {
  const torch::Tensor t = tensor.contiguous().to(torch::kFloat32);
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(t.data_ptr<float>()),
            static_cast<std::streamsize>(t.numel() * sizeof(float)));
}

torch::Tensor read_floats(const std::string& path, const std::vector<int64_t>& shape) {
  torch::Tensor t = torch::empty(shape, torch::kFloat32);
  std::ifstream in(path, std::ios::binary);
  in.read(reinterpret_cast<char*>(t.data_ptr<float>()),
          static_cast<std::streamsize>(t.numel() * sizeof(float)));
  EXPECT_TRUE(in.good()) << "cannot read " << t.numel() << " floats from " << path;
  return t;
}

// The Python side: torchvision ResNets with randomised BatchNorm statistics and affine
// parameters (so that buffers matter), exported with the tool, and their layer4 feature maps.
constexpr char kReferenceScript[] = R"PY(
import sys
import numpy as np
import torch
import torchvision
out_dir, tools_dir = sys.argv[1], sys.argv[2]
sys.path.insert(0, tools_dir)
from export_torchvision_backbone import export_backbone
torch.manual_seed(0)
x = torch.from_numpy(np.fromfile(out_dir + "/input.bin", dtype=np.float32).reshape(2, 3, 96, 64))
for arch in ("resnet18", "resnet50"):
    m = getattr(torchvision.models, arch)(weights=None)
    with torch.no_grad():
        for mod in m.modules():
            if isinstance(mod, torch.nn.BatchNorm2d):
                mod.running_mean.uniform_(-0.5, 0.5)
                mod.running_var.uniform_(0.5, 2.0)
                mod.weight.uniform_(0.5, 1.5)
                mod.bias.uniform_(-0.2, 0.2)
    export_backbone(m, out_dir + "/" + arch + ".pt")
    with torch.no_grad():
        f = m.maxpool(m.relu(m.bn1(m.conv1(x))))
        f = m.layer4(m.layer3(m.layer2(m.layer1(f))))
    f.numpy().astype(np.float32).tofile(out_dir + "/" + arch + ".out")
)PY";

class PretrainedTest : public test::TorchTest {
 protected:
  static void SetUpTestSuite() {
    const std::string probe = std::string(kPython) + " -c 'import torchvision' > /dev/null 2>&1";
    if (std::system(probe.c_str()) != 0) return;
    dir_ = new TempDir;
    torch::manual_seed(7);
    write_floats(dir_->file("input.bin"), torch::randn(kInputShape));
    test::write_file(dir_->file("reference.py"), kReferenceScript);
    const std::string command = std::string(kPython) + " " + dir_->file("reference.py") + " " +
                                dir_->path() + " " + test::source_dir() + "/tools > " +
                                dir_->file("python.log") + " 2>&1";
    python_ok_ = std::system(command.c_str()) == 0;
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  void SetUp() override {
    test::TorchTest::SetUp();
    if (dir_ == nullptr) GTEST_SKIP() << kPython << " cannot import torchvision";
    ASSERT_TRUE(python_ok_) << "the reference script failed; see " << dir_->file("python.log");
  }

  static TempDir* dir_;
  static bool python_ok_;
};

TempDir* PretrainedTest::dir_ = nullptr;
bool PretrainedTest::python_ok_ = false;

void expect_same_features(const std::string& dir, int depth, int64_t channels) {
  BackboneOptions options;
  options.depth = depth;
  Backbone backbone(options);
  const std::string file = dir + "/resnet" + std::to_string(depth) + ".pt";
  const PretrainedReport report = load_pretrained_backbone(file, *backbone);
  EXPECT_TRUE(report.missing.empty()) << report.missing.size() << " missing";
  EXPECT_EQ(report.unused, (std::vector<std::string>{"fc.bias", "fc.weight"}));
  EXPECT_EQ(report.loaded.size(), depth == 18 ? 120u : 318u);

  backbone->eval();
  torch::NoGradGuard no_grad;
  const torch::Tensor input = read_floats(dir + "/input.bin", kInputShape);
  const torch::Tensor ours = backbone->forward(input);
  const torch::Tensor theirs =
      read_floats(dir + "/resnet" + std::to_string(depth) + ".out", {2, channels, 3, 2});
  ASSERT_EQ(ours.sizes(), theirs.sizes());
  const double scale = theirs.abs().max().item<double>();
  ASSERT_GT(scale, 0.0);
  EXPECT_LT(test::max_abs_diff(ours, theirs), 1e-4 * scale) << "feature scale " << scale;
  // A different input gives different features (the comparison is not vacuous).
  EXPECT_GT(test::max_abs_diff(backbone->forward(input.flip({0})), theirs), 1e-2 * scale);
}

TEST_F(PretrainedTest, ResNet18MatchesTorchvision) { expect_same_features(dir_->path(), 18, 512); }

TEST_F(PretrainedTest, ResNet50MatchesTorchvision) { expect_same_features(dir_->path(), 50, 2048); }

TEST_F(PretrainedTest, BuildModelLoadsPretrainedBackbone) {
  ModelOptions options;
  options.pretrained = dir_->file("resnet18.pt");
  PretrainedReport report;
  Model model = build_model(options, &report);
  EXPECT_EQ(report.path, options.pretrained);
  EXPECT_EQ(report.loaded.size(), 120u);
  torch::jit::Module file = torch::jit::load(options.pretrained);
  torch::Tensor expected;
  for (const auto& p : file.named_parameters()) {
    if (p.name == "layer3.1.conv2.weight") expected = p.value;
  }
  ASSERT_TRUE(expected.defined());
  EXPECT_TRUE(
      torch::equal(model.siamese->named_parameters()["backbone.layer3.1.conv2.weight"], expected));
}

TEST_F(PretrainedTest, WrongWidthListsShapes) {
  BackboneOptions options;
  options.width = 32;
  Backbone backbone(options);
  const torch::Tensor before = backbone->named_parameters()["layer1.0.conv1.weight"].clone();
  try {
    load_pretrained_backbone(dir_->file("resnet18.pt"), *backbone);
    FAIL() << "width-64 weights loaded into a width-32 backbone";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("resnet18.pt: pretrained weights do not fit the backbone"));
    EXPECT_THAT(e.what(), HasSubstr("conv1.weight: file [64, 3, 7, 7], backbone [32, 3, 7, 7]"));
  }
  EXPECT_TRUE(torch::equal(backbone->named_parameters()["layer1.0.conv1.weight"], before));
}

TEST(PretrainedFileTest, NotTorchScriptNamesTheFile) {
  TempDir dir;
  test::write_file(dir.file("weights.pt"), "not a model");
  Backbone backbone(BackboneOptions{});
  try {
    load_pretrained_backbone(dir.file("weights.pt"), *backbone);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("weights.pt: not a TorchScript module"));
    EXPECT_THAT(e.what(), HasSubstr("export_torchvision_backbone.py"));
  }
  EXPECT_THROW(load_pretrained_backbone(dir.file("missing.pt"), *backbone), InputError);
}

}  // namespace
}  // namespace rpr
