#include "model/checkpoint.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <array>

#include "model/model.h"
#include "test_util.h"
#include "torch_test_util.h"
#include "util/error.h"

namespace rpr {
namespace {

using test::TempDir;
using test::tiny_model_options;
using test::TorchTest;
using ::testing::HasSubstr;
using ::testing::Not;

using CheckpointTest = TorchTest;

ModelOptions tiny_options() {
  ModelOptions options;
  options.siamese = tiny_model_options();
  return options;
}

// A trained-looking model: a few train-mode forwards move the BN running statistics away from
// their initial values, so the buffers matter for the round trip.
Model warmed_model(const ModelOptions& options) {
  Model model = build_model(options);
  model.module()->train();
  torch::NoGradGuard no_grad;
  for (int i = 0; i < 3; ++i) model.forward(torch::randn({2, 2, 3, 64, 64}) * 2 + 0.5);
  model.module()->eval();
  return model;
}

TEST_F(CheckpointTest, RoundTripReproducesOutputsExactly) {
  TempDir dir;
  ModelOptions options = tiny_options();
  options.siamese.backbone.stem = StemType::kLight;
  options.siamese.decoder_hidden = {48, 24};
  Model model = warmed_model(options);
  save_model(dir.file("model.pt"), model);

  torch::manual_seed(99);  // a different initialisation: only the file can make them equal
  Model loaded = load_model(dir.file("model.pt"));
  loaded.module()->eval();
  EXPECT_EQ(model_options_json(loaded.options), model_options_json(options));
  ASSERT_TRUE(loaded.siamese);

  const torch::Tensor pairs = torch::randn({2, 2, 3, 64, 64});
  const PosePrediction a = model.forward(pairs);
  const PosePrediction b = loaded.forward(pairs);
  EXPECT_TRUE(torch::equal(a.translation, b.translation));
  EXPECT_TRUE(torch::equal(a.rotation, b.rotation));
  const auto buffers = loaded.siamese->named_buffers();
  EXPECT_TRUE(torch::equal(buffers["backbone.bn1.running_mean"],
                           model.siamese->named_buffers()["backbone.bn1.running_mean"]));
  EXPECT_EQ(buffers["backbone.bn1.num_batches_tracked"].item<int64_t>(), 3);
}

TEST_F(CheckpointTest, LoadStateIntoExistingModel) {
  TempDir dir;
  Model model = warmed_model(tiny_options());
  save_model(dir.file("model.pt"), model);
  Model other = build_model(tiny_options());
  other.module()->eval();
  const torch::Tensor pairs = torch::randn({1, 2, 3, 64, 64});
  ASSERT_FALSE(torch::equal(other.forward(pairs).translation, model.forward(pairs).translation));
  load_model_state(dir.file("model.pt"), other);
  EXPECT_TRUE(torch::equal(other.forward(pairs).translation, model.forward(pairs).translation));
}

TEST_F(CheckpointTest, OtherArchitectureFailsListingKeysAndShapes) {
  TempDir dir;
  save_model(dir.file("r18.pt"), build_model(tiny_options()));

  ModelOptions deeper = tiny_options();
  deeper.siamese.backbone.depth = 34;
  Model r34 = build_model(deeper);
  const torch::Tensor before = r34.siamese->named_parameters()["backbone.conv1.weight"].clone();
  try {
    load_model_state(dir.file("r18.pt"), r34);
    FAIL() << "a ResNet-18 checkpoint loaded into a ResNet-34";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr(dir.file("r18.pt")));
    EXPECT_THAT(e.what(), HasSubstr("checkpoint of another architecture"));
    EXPECT_THAT(e.what(), HasSubstr("\"depth\":18"));
    EXPECT_THAT(e.what(), HasSubstr("missing keys: backbone.layer1.2.bn1.bias [8]"));
    EXPECT_THAT(e.what(), Not(HasSubstr("unexpected")));
  }
  // Nothing was changed by the failed load.
  EXPECT_TRUE(torch::equal(r34.siamese->named_parameters()["backbone.conv1.weight"], before));

  save_model(dir.file("r34.pt"), r34);
  Model r18 = build_model(tiny_options());
  try {
    load_model_state(dir.file("r34.pt"), r18);
    FAIL() << "a ResNet-34 checkpoint loaded into a ResNet-18";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("unexpected keys: backbone.layer1.2.bn1.bias [8]"));
  }

  ModelOptions wider = tiny_options();
  wider.siamese.backbone.width = 16;
  wider.siamese.descriptor_dim = 16;
  Model wide = build_model(wider);
  try {
    load_model_state(dir.file("r18.pt"), wide);
    FAIL() << "a width-8 checkpoint loaded into a width-16 model";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("shapes differ"));
    EXPECT_THAT(e.what(),
                HasSubstr("backbone.conv1.weight: stored [8, 3, 7, 7], model [16, 3, 7, 7]"));
    // 100 backbone tensors (all but the 20 scalar num_batches_tracked), descriptor.weight and
    // .bias, decoder.mlp.0.weight; the list is cut after 12.
    EXPECT_THAT(e.what(), HasSubstr("103 shapes differ"));
    EXPECT_THAT(e.what(), HasSubstr("... and 91 more"));
  }

  ModelOptions naive;
  naive.type = ModelType::kNaive;
  Model naive_model = build_model(naive);
  EXPECT_THROW(load_model_state(dir.file("r18.pt"), naive_model), InputError);
}

TEST_F(CheckpointTest, TrainerArchiveHoldsModelNextToOptimizer) {
  TempDir dir;
  Model model = build_model(tiny_options());
  torch::optim::Adam adam(model.module()->parameters(), torch::optim::AdamOptions(1e-3));
  model.forward(torch::randn({2, 2, 3, 64, 64})).translation.sum().backward();
  adam.step();

  torch::serialize::OutputArchive archive;
  write_model(archive, model);
  torch::serialize::OutputArchive optimizer;
  adam.save(optimizer);
  archive.write("optimizer", optimizer);
  archive.write("step", c10::IValue(int64_t{17}));
  save_archive(archive, dir.file("train.pt"));

  torch::serialize::InputArchive in = open_archive(dir.file("train.pt"));
  Model loaded = read_model(in, dir.file("train.pt"));
  c10::IValue step;
  ASSERT_TRUE(in.try_read("step", step));
  EXPECT_EQ(step.toInt(), 17);
  EXPECT_TRUE(torch::equal(loaded.siamese->named_parameters()["decoder.translation.bias"],
                           model.siamese->named_parameters()["decoder.translation.bias"]));
}

TEST_F(CheckpointTest, StateHelpersOnPlainModules) {
  torch::nn::Linear a(3, 2), b(3, 2), c(4, 2);
  torch::serialize::OutputArchive out;
  write_state(out, *a);
  TempDir dir;
  save_archive(out, dir.file("linear.pt"));
  torch::serialize::InputArchive in = open_archive(dir.file("linear.pt"));
  EXPECT_TRUE(compare_state(in, *b).empty());
  const StateMismatch mismatch = compare_state(in, *c);
  ASSERT_EQ(mismatch.shape_differs.size(), 1u);
  EXPECT_EQ(mismatch.shape_differs[0], "weight: stored [2, 3], model [2, 4]");
  EXPECT_TRUE(mismatch.missing.empty());
  read_state(in, *b, "linear.pt");
  EXPECT_TRUE(torch::equal(a->weight, b->weight));
}

TEST_F(CheckpointTest, BadFilesNameTheFile) {
  TempDir dir;
  try {
    load_model(dir.file("absent.pt"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("absent.pt: no such file"));
  }
  test::write_file(dir.file("garbage.pt"), "this is not a checkpoint");
  try {
    load_model(dir.file("garbage.pt"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("garbage.pt: not a readable torch archive"));
  }
  // A libtorch module archive without our entries.
  torch::nn::Linear linear(2, 2);
  torch::save(linear, dir.file("plain.pt"));
  try {
    load_model(dir.file("plain.pt"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("not an rpr model checkpoint"));
  }
}

TEST_F(CheckpointTest, OptionsJsonRoundTripAndErrors) {
  ModelOptions options = tiny_options();
  options.siamese.backbone.depth = 50;
  options.siamese.decoder_hidden = {};
  const std::string json = model_options_json(options);
  EXPECT_EQ(model_options_json(model_options_from_json(json, "x")), json);
  EXPECT_THROW(model_options_from_json("{\"type\":\"siamese\"}", "x"), InputError);
  try {
    model_options_from_json(
        "{\"type\":\"siamese\",\"backbone\":{\"depth\":19,\"width\":8,\"stem\":\"standard\"},"
        "\"descriptor_dim\":8,\"decoder_hidden\":[]}",
        "ckpt.pt");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("ckpt.pt: invalid model options"));
    EXPECT_THAT(e.what(), HasSubstr("backbone.depth must be 18, 34 or 50"));
  }
  EXPECT_THROW(parse_model_type("siamse"), ConfigError);

  // The pooling grid round-trips; options written before it existed read as global pooling.
  options.siamese.pool_grid = {3, 4};
  const ModelOptions gridded = model_options_from_json(model_options_json(options), "x");
  EXPECT_EQ(gridded.siamese.pool_grid, (std::array<int, 2>{3, 4}));
  const ModelOptions old = model_options_from_json(
      "{\"type\":\"siamese\",\"backbone\":{\"depth\":18,\"width\":8,\"stem\":\"standard\"},"
      "\"descriptor_dim\":8,\"decoder_hidden\":[]}",
      "old.pt");
  EXPECT_EQ(old.siamese.pool_grid, (std::array<int, 2>{1, 1}));
  try {
    model_options_from_json(
        "{\"type\":\"siamese\",\"backbone\":{\"depth\":18,\"width\":8,\"stem\":\"standard\"},"
        "\"descriptor_dim\":8,\"pool_grid\":[0,2],\"decoder_hidden\":[]}",
        "grid.pt");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("grid.pt: invalid model options"));
    EXPECT_THAT(e.what(), HasSubstr("pool_grid[0] must be in [1, 16]"));
  }

  // The correlation decoder's options round-trip; the descriptor decoder's JSON does not name
  // them, so it reads as before they existed.
  EXPECT_EQ(model_options_json(options).find("decoder_input"), std::string::npos);
  options.siamese.decoder_input = DecoderInput::kCorrelation;
  options.siamese.correlation_dim = 12;
  options.siamese.correlation_grid = {4, 5};
  options.siamese.correlation_context = 3;
  const ModelOptions correlated = model_options_from_json(model_options_json(options), "x");
  EXPECT_EQ(correlated.siamese.decoder_input, DecoderInput::kCorrelation);
  EXPECT_EQ(correlated.siamese.correlation_dim, 12);
  EXPECT_EQ(correlated.siamese.correlation_grid, (std::array<int, 2>{4, 5}));
  EXPECT_EQ(correlated.siamese.correlation_context, 3);
  try {
    model_options_from_json(
        R"({"type":"siamese","backbone":{"depth":18,"width":8,"stem":"standard"},)"
        R"("descriptor_dim":8,"decoder_hidden":[],"decoder_input":"corelation",)"
        R"("correlation_dim":8,"correlation_grid":[2,2],"correlation_stage":4,)"
        R"("correlation_context":0})",
        "corr.pt");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("corr.pt: invalid model options"));
    EXPECT_THAT(e.what(), HasSubstr("decoder_input must be 'descriptors' or 'correlation'"));
  }

  // Models trained with a removed experiment's option are refused by name, not loaded as
  // something else.
  for (const char* removed :
       {R"("decoder_activation":"leaky_relu")", R"("correlation_flow":true)"}) {
    try {
      model_options_from_json(
          str_cat(R"({"type":"siamese","backbone":{"depth":18,"width":8,"stem":"standard"},)",
                  R"("descriptor_dim":8,"decoder_hidden":[],)", removed, "}"),
          "old.pt");
      FAIL() << removed;
    } catch (const InputError& e) {
      EXPECT_THAT(e.what(), HasSubstr("old.pt: invalid model options"));
      EXPECT_THAT(e.what(), HasSubstr("was removed in rpr 0.2"));
    }
  }
}

}  // namespace
}  // namespace rpr
