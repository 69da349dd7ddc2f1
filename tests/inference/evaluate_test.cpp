// The evaluation drivers on a tiny synthetic scene (64x48, 3 sequences of 16 frames) with an
// untrained tiny model saved and loaded as a checkpoint.
#include "inference/evaluate.h"

#include <gtest/gtest.h>
#include <torch/torch.h>

#include <cmath>
#include <cstdlib>
#include <memory>
#include <set>

#include "data/pair_mining.h"
#include "eval/eval_report.h"
#include "eval/predictions.h"
#include "eval/sweep_report.h"
#include "geometry/rotation.h"
#include "synth/synth.h"
#include "test_util.h"
#include "util/error.h"

namespace rpr {
namespace {

struct TinyScene {
  test::TempDir dir;
  SplitFrames train, test;
  PairSet pairs;  // test x train, score > 0
  std::string checkpoint;
  std::string correlation_checkpoint;  // the same with model.decoder_input correlation
  ImageTransformOptions transform;
};

TinyScene* scene = nullptr;

class EvaluateTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scene = new TinyScene;
    SynthOptions synth;
    synth.width = 64;
    synth.height = 48;
    synth.sequences = 3;  // configs/synth_small.yaml with a third sequence: seed 5 gives test x
    synth.frames_per_sequence = 16;  // train overlaps from 0 to 0.7
    synth.test_sequences = {2};
    synth.furniture = 5;
    synth.small_objects = 4;
    synth.posters = 4;
    synth.seed = 5;
    SynthOutputOptions output;
    output.out_dir = scene->dir.file("scene");
    write_synth_scene(synth, output);
    DatasetOptions dataset;
    dataset.root = output.out_dir;
    scene->train = read_split(dataset, "train");
    scene->test = read_split(dataset, "test");
    PairMiningOptions mining;
    PairMiningStats stats;
    scene->pairs = make_pair_set(
        dataset, scene->train, scene->test, mining,
        mine_pairs(scene->train.frames, scene->test.frames, false, mining, &stats), stats);
    torch::manual_seed(7);
    ModelOptions options;
    options.siamese.backbone.width = 8;
    options.siamese.backbone.stem = StemType::kLight;
    options.siamese.descriptor_dim = 16;
    options.siamese.decoder_hidden = {32};
    scene->checkpoint = scene->dir.file("model.pt");
    save_model(scene->checkpoint, build_model(options));
    options.siamese.decoder_input = DecoderInput::kCorrelation;
    options.siamese.correlation_dim = 8;
    options.siamese.correlation_grid = {3, 4};  // the 64 x 48 input's map at output stride 16
    scene->correlation_checkpoint = scene->dir.file("correlation.pt");
    save_model(scene->correlation_checkpoint, build_model(options));
    scene->transform = ImageTransformOptions::eval();
    scene->transform.width = 64;
    scene->transform.height = 48;
    scene->transform.resize_mode = ResizeMode::kNone;
  }
  static void TearDownTestSuite() {
    delete scene;
    scene = nullptr;
  }
  void SetUp() override {
    torch::set_num_threads(1);
    ASSERT_GT(scene->pairs.pairs.size(), 20u);
  }

  static EvalOptions options() {
    EvalOptions o;
    o.inference.threads = 1;
    o.inference.workers = 1;
    o.inference.image_batch = 8;
    o.inference.decode_batch = 7;  // several decoder batches
    return o;
  }

 public:
  static std::vector<Rigid3> labels(const PairSet& pairs) {
    std::vector<Rigid3> out;
    for (const PairRecord& p : pairs.pairs) out.push_back(p.anchor_from_query());
    return out;
  }
};

// The whole Siamese network on the pair (first, second) of image files, with the eval transform:
// its estimate of first_from_second.
Rigid3 network_pose(Model& model, const std::string& first, const std::string& second) {
  ImageTransform transform(scene->transform);
  std::vector<float> images(2 * transform.output_floats());
  transform(read_image_rgb(first), 0, images.data());
  transform(read_image_rgb(second), 0, images.data() + transform.output_floats());
  torch::NoGradGuard no_grad;
  model.siamese->eval();
  const PosePrediction p =
      model.forward(torch::from_blob(images.data(), {1, 2, 3, 48, 64}, torch::kFloat32));
  const torch::Tensor q = normalize_quaternion(p.rotation);
  return Rigid3(
      Eigen::Quaterniond(q[0][0].item<double>(), q[0][1].item<double>(), q[0][2].item<double>(),
                         q[0][3].item<double>()),
      Eigen::Vector3d(p.translation[0][0].item<double>(), p.translation[0][1].item<double>(),
                      p.translation[0][2].item<double>()));
}

// Evaluation (codes cached per image, decoded per pair) against the whole Siamese network on
// the images of pair 5, for the checkpoint's model.
void expect_cached_codes_match_the_forward_pass(const std::string& checkpoint,
                                                const EvalOptions& options) {
  Model model = load_model(checkpoint);
  Model naive = fit_naive_model(EvaluateTest::labels(scene->pairs));
  const RelativeEvaluation r = evaluate_relative(model, naive, scene->pairs, scene->train.frames,
                                                 scene->test.frames, scene->transform, options);
  ASSERT_EQ(r.predictions.size(), scene->pairs.pairs.size());
  EXPECT_EQ(r.sweep.rows.size(), 9u);
  EXPECT_EQ(r.sweep.rows[0].pairs,
            static_cast<size_t>(std::count_if(scene->pairs.pairs.begin(), scene->pairs.pairs.end(),
                                              [](const PairRecord& p) { return p.score >= 0.1; })));
  const PairPrediction& p = r.predictions[5];
  const Rigid3 expected = network_pose(model, scene->train.frames[p.anchor].image_path,
                                       scene->test.frames[p.query].image_path);
  EXPECT_THAT(p.model, test::PoseNear(expected, 1e-3, 1e-5));
  std::set<uint32_t> anchors, queries;
  for (const PairRecord& pair : scene->pairs.pairs) {
    anchors.insert(pair.anchor);
    queries.insert(pair.query);
  }
  EXPECT_EQ(r.images, anchors.size() + queries.size());  // each used image once
}

TEST_F(EvaluateTest, DecoderOnCachedDescriptorsEqualsTheFullForwardPass) {
  expect_cached_codes_match_the_forward_pass(scene->checkpoint, options());
}

TEST_F(EvaluateTest, CorrelationDecoderOnCachedCodesEqualsTheFullForwardPass) {
  expect_cached_codes_match_the_forward_pass(scene->correlation_checkpoint, options());
}

// Relocalization with the correlation decoder retrieves on the descriptor columns of the codes:
// the same neighbours as the descriptors computed alone.
TEST_F(EvaluateTest, CorrelationCodesStartWithTheRetrievalDescriptor) {
  Model model = load_model(scene->correlation_checkpoint);
  const std::vector<Frame> frames(scene->test.frames.begin(), scene->test.frames.begin() + 5);
  const DescriptorMatrix codes =
      compute_codes(model, frames, scene->transform, options().inference);
  const DescriptorMatrix descriptors =
      compute_descriptors(model, frames, scene->transform, options().inference);
  ASSERT_EQ(descriptors.cols(), 16);
  ASSERT_EQ(codes.cols(), 16 + 8 * 12);
  EXPECT_LT((codes.leftCols(16) - descriptors).cwiseAbs().maxCoeff(), 1e-6f);
  for (Eigen::Index i = 0; i < descriptors.rows(); ++i) {
    EXPECT_NEAR(descriptors.row(i).norm(), 1.0f, 1e-5f);
  }
}

TEST_F(EvaluateTest, ThresholdsWithoutPairsGiveNaRows) {
  Model model = load_model(scene->checkpoint);
  Model naive = fit_naive_model(labels(scene->pairs));
  const PairSet low = filter_pairs(scene->pairs, 0.0, 0.45);
  EvalOptions o = options();
  o.sweep.thresholds = {0.2, 0.5, 0.8};
  const RelativeEvaluation r = evaluate_relative(model, naive, low, scene->train.frames,
                                                 scene->test.frames, scene->transform, o);
  ASSERT_EQ(r.sweep.rows.size(), 3u);
  EXPECT_GT(r.sweep.rows[0].pairs, 0u);
  EXPECT_TRUE(std::isfinite(r.sweep.rows[0].model.median_t));
  for (size_t i : {1, 2}) {
    EXPECT_EQ(r.sweep.rows[i].pairs, 0u);
    EXPECT_TRUE(std::isnan(r.sweep.rows[i].model.translation.mase_l1));
  }
  EXPECT_NE(sweep_overview_markdown(r.sweep).find("| 0.5 | 0 | n/a (no test pairs)"),
            std::string::npos);
}

TEST_F(EvaluateTest, NaiveModelScoresMaseOneOnItsOwnTrainingPairs) {
  // The naive model fit on the evaluated pairs (their own "training" pairs).
  Model model = load_model(scene->checkpoint);
  Model naive = fit_naive_model(labels(scene->pairs));
  EvalOptions o = options();
  o.sweep.thresholds = {0.0, 0.5};
  o.sweep.mase_reference = MaseReference::kEvaluated;
  const RelativeEvaluation r = evaluate_relative(model, naive, scene->pairs, scene->train.frames,
                                                 scene->test.frames, scene->transform, o);
  EXPECT_NEAR(r.sweep.rows[0].naive.translation.mase_l1, 1.0, 1e-4);
  EXPECT_NEAR(r.sweep.rows[0].naive.translation.mase_l2, 1.0, 1e-4);
  EXPECT_NEAR(r.sweep.rows[0].naive.rotation.mase_l2, 1.0, 1e-3);
  o.sweep.mase_reference = MaseReference::kTrain;
  const RelativeEvaluation t = evaluate_relative(model, naive, scene->pairs, scene->train.frames,
                                                 scene->test.frames, scene->transform, o);
  EXPECT_DOUBLE_EQ(t.sweep.rows[1].naive.translation.mase_l1, 1.0);
  // The naive model's per-pair predictions are its buffers.
  const NaivePrediction buffers = naive_prediction(naive);
  EXPECT_EQ(t.predictions[0].naive.translation, buffers.translation);
}

TEST_F(EvaluateTest, PerPairFileRecomputesTheReportedMetrics) {
  if (std::system("/usr/bin/python3 -c 'import numpy' >/dev/null 2>&1") != 0) {
    GTEST_SKIP() << "python3 with numpy not available";
  }
  Model model = load_model(scene->checkpoint);
  Model naive = fit_naive_model(labels(filter_pairs(scene->pairs, 0.3, 1.0)));
  const RelativeEvaluation r = evaluate_relative(model, naive, scene->pairs, scene->train.frames,
                                                 scene->test.frames, scene->transform, options());
  test::TempDir out;
  write_predictions_npy(out.file("predictions.npy"), r.predictions);
  EvalReportInfo info;
  info.plots = false;
  write_eval_report(out.path(), r.sweep, options().sweep, r.predictions, r.naive, info);
  const std::string command = "/usr/bin/python3 " + test::source_dir() +
                              "/tools/recompute_metrics.py --quiet " + out.path();
  EXPECT_EQ(std::system(command.c_str()), 0);
}

TEST_F(EvaluateTest, CheckpointOfAnotherArchitectureIsAClearError) {
  const Model model = load_model(scene->checkpoint);
  ModelOptions configured = model.options;
  configured.siamese.backbone.depth = 34;
  try {
    check_model_matches(configured, model.options, scene->checkpoint);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(scene->checkpoint), std::string::npos) << message;
    EXPECT_NE(message.find("\"depth\":34"), std::string::npos) << message;
    EXPECT_NE(message.find("\"depth\":18"), std::string::npos) << message;
  }
  // A descriptor size or pooling grid other than the checkpoint's (issue 10).
  for (int variant = 0; variant < 2; ++variant) {
    configured = model.options;
    if (variant == 0) configured.siamese.descriptor_dim = 2 * model.options.siamese.descriptor_dim;
    if (variant == 1) configured.siamese.pool_grid = {2, 2};
    const std::string expected =
        variant == 0 ? str_cat("\"descriptor_dim\":", configured.siamese.descriptor_dim)
                     : std::string("\"pool_grid\":[2,2]");
    try {
      check_model_matches(configured, model.options, scene->checkpoint);
      FAIL() << "expected InputError for variant " << variant;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }
  }
  EXPECT_NO_THROW(check_model_matches(model.options, model.options, scene->checkpoint));
}

TEST_F(EvaluateTest, MissingImagesAreListedAndSkippedOnlyWhenAllowed) {
  Model model = load_model(scene->checkpoint);
  Model naive = fit_naive_model(labels(scene->pairs));
  std::vector<Frame> queries = scene->test.frames;
  const uint32_t missing = scene->pairs.pairs.front().query;
  queries[missing].image_path = scene->dir.file("gone.color.png");
  try {
    evaluate_relative(model, naive, scene->pairs, scene->train.frames, queries, scene->transform,
                      options());
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("query " + queries[missing].name), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("eval.skip_missing_images"), std::string::npos);
  }
  EvalOptions o = options();
  o.skip_missing_images = true;
  const RelativeEvaluation r = evaluate_relative(model, naive, scene->pairs, scene->train.frames,
                                                 queries, scene->transform, o);
  const size_t with_missing =
      std::count_if(scene->pairs.pairs.begin(), scene->pairs.pairs.end(),
                    [&](const PairRecord& p) { return p.query == missing; });
  EXPECT_EQ(r.skipped_pairs, with_missing);
  EXPECT_EQ(r.predictions.size(), scene->pairs.pairs.size() - with_missing);
  EXPECT_EQ(r.missing_images, std::vector<std::string>{"query " + queries[missing].name});
}

TEST_F(EvaluateTest, RelocalizationChecksKAndTheMap) {
  Model model = load_model(scene->checkpoint);
  Model naive = fit_naive_model(labels(scene->pairs));
  RelocOptions reloc;
  reloc.retrieval.k = static_cast<int>(scene->train.frames.size()) + 1;
  InferenceOptions inference = options().inference;
  EXPECT_THROW(relocalize(model, &naive, scene->train.frames, scene->test.frames, scene->transform,
                          reloc, inference),
               ConfigError);
  reloc.retrieval.k = 1;
  EXPECT_THROW(
      relocalize(model, &naive, {}, scene->test.frames, scene->transform, reloc, inference),
      InputError);
  reloc.retrieval.k = 3;
  reloc.fusion.method = FusionMethod::kMedian;
  const RelocResult r = relocalize(model, &naive, scene->train.frames, scene->test.frames,
                                   scene->transform, reloc, inference);
  ASSERT_EQ(r.queries.size(), scene->test.frames.size());
  for (const RelocQuery& q : r.queries) {
    ASSERT_EQ(q.anchors.size(), 3u);
    EXPECT_GE(q.similarity[0], q.similarity[1]);
    // top-1 composition: world_from_anchor * (decoded anchor_from_query).
    EXPECT_GE(q.best_overlap, q.anchor_overlap);
  }
  EXPECT_EQ(r.top1.count, scene->test.frames.size());
  // A naive model cannot retrieve.
  EXPECT_THROW(relocalize(naive, nullptr, scene->train.frames, scene->test.frames, scene->transform,
                          reloc, inference),
               InputError);
}

// A rotation head that outputs zeros has no rotation: rpr eval refuses it with the pair it met,
// as training's validation does, instead of scoring a made-up pose.
TEST(DecodePairs, ZeroPredictedQuaternionIsAnErrorNamingThePair) {
  torch::manual_seed(3);
  ModelOptions options;
  options.siamese.backbone.width = 8;
  options.siamese.backbone.stem = StemType::kLight;
  options.siamese.descriptor_dim = 16;
  options.siamese.decoder_hidden = {32};
  Model model = build_model(options);
  {
    torch::NoGradGuard no_grad;
    for (auto& item : model.siamese->named_parameters()) {
      if (item.key().find("rotation.") != std::string::npos) item.value().zero_();
    }
  }
  const int64_t dim = model.siamese->code_dim();
  DescriptorMatrix codes = DescriptorMatrix::Random(3, dim);
  InferenceOptions inference;
  inference.threads = 1;
  try {
    decode_pairs(model, codes, codes, {0, 1, 2}, {1, 2, 0}, inference);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("pair 0 (anchor 0, query 1): the model's prediction: quaternion (0, 0, "
                           "0, 0)"),
              std::string::npos)
        << message;
    EXPECT_NE(message.find("cannot be normalised"), std::string::npos) << message;
  }
}

}  // namespace
}  // namespace rpr
