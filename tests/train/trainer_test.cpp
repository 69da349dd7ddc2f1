// The trainer: exact resume, refusals on resume, the NaN stop, checkpoints of another
// architecture, the learning-rate schedule.
#include <dlfcn.h>
#include <gtest/gtest.h>

#include <map>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>

#include "train_test_util.h"
#include "util/blas_threads.h"
#include "util/cpu_features.h"
#include "util/error.h"
#include "util/files.h"

namespace rpr {
namespace {

using test::TempDir;

// The CSV without its last column (seconds, which differ between runs).
std::string without_last_column(const std::string& csv) {
  std::stringstream in(csv);
  std::string line, out;
  while (std::getline(in, line)) out += line.substr(0, line.rfind(',')) + "\n";
  return out;
}

class TrainerTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    data_ = new test::TinyData(test::tiny_data(test::tiny_scene_dir()));
  }
  static void TearDownTestSuite() { delete data_; }
  static test::TinyData* data_;
};
test::TinyData* TrainerTest::data_ = nullptr;

TEST_F(TrainerTest, SplitHoldsOutTheLastTrainSequence) {
  const TrainValidationPairs& pairs = data_->pairs;
  ASSERT_EQ(pairs.held_out, std::vector<std::string>{"seq-03"});
  ASSERT_GT(pairs.train.pairs.size(), 20u);
  ASSERT_GT(pairs.validation.pairs.size(), 0u);
  const auto& frames = data_->frames.frames;
  for (const PairRecord& r : pairs.train.pairs) {
    EXPECT_NE(frames[r.anchor].sequence, "seq-03");
    EXPECT_NE(frames[r.query].sequence, "seq-03");
    EXPECT_GE(r.score, 0.2f);
  }
  for (const PairRecord& r : pairs.validation.pairs) {
    EXPECT_NE(frames[r.anchor].sequence, "seq-03");
    EXPECT_EQ(frames[r.query].sequence, "seq-03");
  }
}

TEST_F(TrainerTest, FractionModeSharesThePairsAndCapsTheTrainingSet) {
  const auto& frames = data_->frames.frames;
  PairSet all = data_->pairs.train;  // a within-split set over the train frames
  PairSelectionOptions selection;
  selection.min_overlap = 0.2;
  ValidationOptions validation;
  validation.mode = ValidationMode::kFraction;
  validation.fraction = 0.25;
  validation.max_pairs = 0;
  const TrainValidationPairs a = split_train_validation(all, frames, selection, validation, 5);
  const TrainValidationPairs b = split_train_validation(all, frames, selection, validation, 5);
  EXPECT_EQ(a.train.pairs.size() + a.validation.pairs.size(), all.pairs.size());
  EXPECT_GT(a.validation.pairs.size(), all.pairs.size() / 8);
  EXPECT_LT(a.validation.pairs.size(), all.pairs.size() / 2);
  ASSERT_EQ(a.validation.pairs.size(), b.validation.pairs.size());  // the seed decides
  for (size_t i = 0; i < a.validation.pairs.size(); ++i) {
    EXPECT_EQ(a.validation.pairs[i].anchor, b.validation.pairs[i].anchor);
    EXPECT_EQ(a.validation.pairs[i].query, b.validation.pairs[i].query);
  }
  selection.max_pairs = 5;
  const TrainValidationPairs capped = split_train_validation(all, frames, selection, validation, 5);
  EXPECT_EQ(capped.train.pairs.size(), 5u);
  EXPECT_EQ(capped.capped, a.train.pairs.size() - 5);
  PairSet none = all;
  none.pairs.clear();
  EXPECT_THROW(split_train_validation(none, frames, selection, validation, 5), InputError);
}

TEST_F(TrainerTest, InterruptedAndResumedRunEndsWithIdenticalWeights) {
  TempDir dir;
  // 2 epochs of 3 steps; the twin stops after step 4 (mid-epoch 2) and resumes.
  const TrainSummary full = train(test::tiny_job(*data_, dir.file("full"), 2, 3, 4));
  ASSERT_TRUE(full.finished);
  ASSERT_EQ(full.steps, 6);
  ASSERT_EQ(full.epochs.size(), 2u);
  EXPECT_TRUE(full.epochs.back().validated);

  TrainControl stop;
  stop.stop_after_steps = 4;
  const TrainSummary first = train(test::tiny_job(*data_, dir.file("twin"), 2, 3, 4), stop);
  EXPECT_FALSE(first.finished);
  EXPECT_EQ(first.steps, 4);
  TrainControl resume;
  resume.resume = true;
  const TrainSummary second = train(test::tiny_job(*data_, dir.file("twin"), 2, 3, 4), resume);
  EXPECT_TRUE(second.finished);
  EXPECT_EQ(second.resumed_from, 4);
  EXPECT_EQ(second.steps, 6);

  const auto a = test::checkpoint_tensors(dir.file("full/checkpoints/last.pt"));
  const auto b = test::checkpoint_tensors(dir.file("twin/checkpoints/last.pt"));
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].first, b[i].first);
    EXPECT_TRUE(torch::equal(a[i].second, b[i].second)) << a[i].first << " differs";
  }
  // Training changed the weights (the comparison above is not of two untouched models).
  torch::manual_seed(3);
  Model initial = build_model(test::tiny_job(*data_, dir.file("x"), 1, 1, 1).model);
  const torch::Tensor w0 = initial.siamese->backbone()->named_parameters()["conv1.weight"];
  for (const auto& [name, tensor] : a) {
    if (name == "backbone.conv1.weight") {
      EXPECT_FALSE(torch::allclose(tensor, w0));
    }
  }
  // The logs agree too: the resumed run cut the interrupted rows and appended the same ones.
  const std::string steps = without_last_column(read_file(dir.file("full/log_steps.csv")));
  EXPECT_EQ(std::count(steps.begin(), steps.end(), '\n'), 7) << steps;  // header + 6 steps
  EXPECT_EQ(steps, without_last_column(read_file(dir.file("twin/log_steps.csv"))));
  EXPECT_EQ(without_last_column(read_file(dir.file("full/log_epochs.csv"))),
            without_last_column(read_file(dir.file("twin/log_epochs.csv"))));
}

TEST_F(TrainerTest, RefusesAnExistingRunAndAMissingOne) {
  TempDir dir;
  train(test::tiny_job(*data_, dir.file("run"), 1, 1, 2));
  try {
    train(test::tiny_job(*data_, dir.file("run"), 1, 1, 2));
    FAIL() << "a second fresh run into the same directory must be refused";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--resume"), std::string::npos) << e.what();
  }
  TrainControl resume;
  resume.resume = true;
  EXPECT_THROW(train(test::tiny_job(*data_, dir.file("none"), 1, 1, 2), resume), InputError);
}

TEST_F(TrainerTest, ResumeWithAnotherConfigurationNeedsForce) {
  TempDir dir;
  TrainControl stop;
  stop.stop_after_steps = 1;
  train(test::tiny_job(*data_, dir.file("run"), 1, 3, 2), stop);
  TrainJob changed = test::tiny_job(*data_, dir.file("run"), 1, 3, 2);
  changed.config_yaml = "tiny: changed\n";
  TrainControl resume;
  resume.resume = true;
  try {
    train(changed, resume);
    FAIL() << "resuming with another configuration must be refused";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--force"), std::string::npos) << e.what();
  }
  EXPECT_EQ(read_file(dir.file("run/config.yaml")), "tiny: test job\n");  // left as it was
  resume.force = true;
  EXPECT_EQ(train(changed, resume).steps, 3);
  EXPECT_EQ(read_file(dir.file("run/config.yaml")), "tiny: changed\n");
}

TEST_F(TrainerTest, CheckpointOfAnotherArchitectureIsRefusedWithTheKeys) {
  TempDir dir;
  train(test::tiny_job(*data_, dir.file("run"), 1, 1, 2));
  TrainJob wider = test::tiny_job(*data_, dir.file("run"), 2, 1, 2);
  wider.model.siamese.backbone.width = 8;
  TrainControl resume;
  resume.resume = true;
  try {
    train(wider, resume);
    FAIL() << "a checkpoint of another architecture must be refused";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("backbone.conv1.weight"), std::string::npos) << message;
    EXPECT_NE(message.find("[4, 3, 3, 3]"), std::string::npos) << message;
  }
}

TEST_F(TrainerTest, NonFiniteLossStopsAndKeepsTheLastGoodCheckpoint) {
  TempDir dir;
  train(test::tiny_job(*data_, dir.file("run"), 1, 2, 2));
  const std::string last = dir.file("run/checkpoints/last.pt");
  const std::string before = read_file(last);
  ASSERT_FALSE(before.empty());

  // The same pairs with a NaN label: the first step of the resumed run diverges.
  TrainValidationPairs poisoned = data_->pairs;
  for (PairRecord& r : poisoned.train.pairs) r.tx = std::nanf("");
  TrainJob job = test::tiny_job(*data_, dir.file("run"), 2, 2, 2);
  PairDatasetOptions samples;
  job.train_pairs =
      std::make_shared<PairDataset>(poisoned.train, data_->frames.frames, data_->frames.frames,
                                    test::tiny_transform(true), samples);
  TrainControl resume;
  resume.resume = true;
  try {
    train(job, resume);
    FAIL() << "a NaN loss must stop training";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("step 3"), std::string::npos) << message;
    EXPECT_NE(message.find("not finite"), std::string::npos) << message;
    EXPECT_NE(message.find(last + " (step 2)"), std::string::npos) << message;
  }
  EXPECT_EQ(read_file(last), before);
}

TEST_F(TrainerTest, UnwritableRunDirectoryIsAClearError) {
  TempDir dir;
  test::write_file(dir.file("file"), "not a directory\n");
  try {
    train(test::tiny_job(*data_, dir.file("file/run"), 1, 1, 2));
    FAIL() << "a run directory below a file must be refused";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("file/run"), std::string::npos) << e.what();
  }
}

TEST_F(TrainerTest, ASceneWithoutValidationPairsIsLoggedWithoutNumbers) {
  // The tiny scene's pairs split into two scenes: a holds every validation pair, b none (as a
  // room whose held-out path is never a query of a mined pair).
  TempDir dir;
  TrainJob job = test::tiny_job(*data_, dir.file("run"), 1, 2, 2);
  const size_t frames = data_->frames.frames.size();
  const size_t train_pairs = data_->pairs.train.pairs.size();
  const size_t validation_pairs = data_->pairs.validation.pairs.size();
  ASSERT_GT(validation_pairs, 0u);
  SceneRange a{"a", 0, frames, 0, train_pairs / 2, 0, validation_pairs};
  SceneRange b{"b", 0, frames, train_pairs / 2, train_pairs, validation_pairs, validation_pairs};
  job.scenes = {a, b};
  ASSERT_TRUE(train(job).finished);
  std::stringstream csv(read_file(dir.file("run/log_validation_scenes.csv")));
  std::string header, row_a, row_b, extra;
  ASSERT_TRUE(std::getline(csv, header) && std::getline(csv, row_a) && std::getline(csv, row_b));
  EXPECT_FALSE(std::getline(csv, extra)) << extra;
  EXPECT_EQ(row_b, "1,2,b,0,,,,");  // no zeros that read as a perfect score
  // Scene a: its pair count and four numbers, the MASE against its own naive model positive.
  std::vector<std::string> fields;
  std::stringstream in(row_a);
  for (std::string field; std::getline(in, field, ',');) fields.push_back(field);
  ASSERT_EQ(fields.size(), 8u) << row_a;
  EXPECT_EQ(fields[2], "a");
  EXPECT_EQ(fields[3], std::to_string(validation_pairs));
  EXPECT_GT(std::stod(fields[6]), 0.0) << row_a;
}

// Two fake scenes' pair sets (no images): scene a has frames 0..3, scene b frames 0..5.
std::vector<ScenePairs> fake_scenes(size_t a_pairs, size_t b_pairs) {
  std::vector<ScenePairs> scenes(2);
  const size_t frames[2] = {4, 6};
  const size_t counts[2] = {a_pairs, b_pairs};
  for (size_t s = 0; s < 2; ++s) {
    ScenePairs& scene = scenes[s];
    scene.name = s == 0 ? "a" : "b";
    for (size_t f = 0; f < frames[s]; ++f) {
      Frame frame;
      frame.name = str_cat("seq-01/frame-", f);
      scene.frames.push_back(frame);
      scene.split.train.info.anchor_names.push_back(frame.name);
    }
    scene.split.train.info.query_names = scene.split.train.info.anchor_names;
    scene.split.train.info.anchor_split = scene.split.train.info.query_split = "train";
    for (size_t i = 0; i < counts[s]; ++i) {
      PairRecord r;
      r.anchor = static_cast<uint32_t>(i % frames[s]);
      r.query = static_cast<uint32_t>((i + 1) % frames[s]);
      r.score = 0.5f;
      r.tx = static_cast<float>(s * 100 + i);  // identifies the pair
      scene.split.train.pairs.push_back(r);
    }
    PairRecord v;
    v.anchor = 0;
    v.query = static_cast<uint32_t>(frames[s] - 1);
    scene.split.validation.pairs = {v};
    scene.split.validation.info = scene.split.train.info;
  }
  return scenes;
}

// The scene (0: a, 1: b) of a combined pair by its frame indices; -1 when it crosses.
int scene_of(const PairRecord& r) {
  const int anchor = r.anchor < 4 ? 0 : 1;
  const int query = r.query < 4 ? 0 : 1;
  return anchor == query ? anchor : -1;
}

PairSelectionOptions weighting(SceneWeighting scenes) {
  PairSelectionOptions selection;
  selection.scene_weighting = scenes;
  return selection;
}

TEST(CombineScenes, PairsNeverCrossScenesAndWeightingDrawsAsSpecified) {
  const std::vector<ScenePairs> scenes = fake_scenes(3, 10);
  const CombinedScenes proportional =
      combine_scenes(scenes, weighting(SceneWeighting::kProportional), 5);
  ASSERT_EQ(proportional.frames.size(), 10u);
  ASSERT_EQ(proportional.split.train.pairs.size(), 13u);
  EXPECT_EQ(proportional.own_train_pairs, 13u);
  ASSERT_EQ(proportional.scenes.size(), 2u);
  EXPECT_EQ(proportional.scenes[1].frame_begin, 4u);
  EXPECT_EQ(proportional.scenes[1].train_begin, 3u);
  EXPECT_EQ(proportional.split.train.info.anchor_names.size(), 10u);
  size_t counts[2] = {0, 0};
  for (const PairRecord& r : proportional.split.train.pairs) {
    ASSERT_NE(scene_of(r), -1) << r.anchor << " " << r.query;
    ++counts[scene_of(r)];
    // Each pair is its scene's own pair, shifted by the scene's first frame.
    EXPECT_EQ(static_cast<int>(r.tx) / 100, scene_of(r));
  }
  EXPECT_EQ(counts[0], 3u);  // proportional: each pair once
  EXPECT_EQ(counts[1], 10u);
  for (const PairRecord& r : proportional.split.validation.pairs) EXPECT_NE(scene_of(r), -1);
  EXPECT_EQ(proportional.scenes[1].validation_begin, 1u);

  // Balanced: scene a's 3 pairs repeated up to 10, each of them 3 or 4 times in all.
  const CombinedScenes balanced = combine_scenes(scenes, weighting(SceneWeighting::kBalanced), 5);
  EXPECT_EQ(balanced.own_train_pairs, 13u);
  ASSERT_EQ(balanced.split.train.pairs.size(), 20u);
  counts[0] = counts[1] = 0;
  std::map<int, int> per_pair;
  for (const PairRecord& r : balanced.split.train.pairs) {
    ASSERT_NE(scene_of(r), -1);
    ++counts[scene_of(r)];
    if (scene_of(r) == 0) ++per_pair[static_cast<int>(r.tx)];
  }
  EXPECT_EQ(counts[0], 10u);
  EXPECT_EQ(counts[1], 10u);
  ASSERT_EQ(per_pair.size(), 3u);
  for (const auto& [pair, n] : per_pair) EXPECT_TRUE(n == 3 || n == 4) << pair << ": " << n;
  EXPECT_EQ(balanced.split.validation.pairs.size(), 2u);  // never repeated
  // The same seed gives the same repeats.
  const CombinedScenes again = combine_scenes(scenes, weighting(SceneWeighting::kBalanced), 5);
  for (size_t i = 0; i < again.split.train.pairs.size(); ++i) {
    EXPECT_EQ(again.split.train.pairs[i].tx, balanced.split.train.pairs[i].tx);
  }

  std::vector<ScenePairs> twins = fake_scenes(2, 2);
  twins[1].name = "a";
  EXPECT_THROW(combine_scenes(twins, weighting(SceneWeighting::kProportional), 5), InputError);
  EXPECT_EQ(parse_scene_weighting("balanced"), SceneWeighting::kBalanced);
  EXPECT_THROW(parse_scene_weighting("equal"), ConfigError);
}

TEST(Schedule, WarmupStepAndCosine) {
  TrainOptions options;
  options.lr = 1.0;
  options.warmup_steps = 4;
  EXPECT_DOUBLE_EQ(scheduled_lr(options, 0, 0, 100), 0.25);
  EXPECT_DOUBLE_EQ(scheduled_lr(options, 3, 0, 100), 1.0);
  EXPECT_DOUBLE_EQ(scheduled_lr(options, 50, 3, 100), 1.0);
  options.warmup_steps = 0;
  options.schedule = LrSchedule::kStep;
  options.step_epochs = 2;
  options.step_gamma = 0.5;
  EXPECT_DOUBLE_EQ(scheduled_lr(options, 10, 1, 100), 1.0);
  EXPECT_DOUBLE_EQ(scheduled_lr(options, 10, 2, 100), 0.5);
  EXPECT_DOUBLE_EQ(scheduled_lr(options, 10, 5, 100), 0.25);
  options.schedule = LrSchedule::kCosine;
  options.min_lr_factor = 0.1;
  EXPECT_DOUBLE_EQ(scheduled_lr(options, 0, 0, 100), 1.0);
  EXPECT_NEAR(scheduled_lr(options, 50, 0, 100), 0.1 + 0.9 * 0.5, 1e-12);
  EXPECT_NEAR(scheduled_lr(options, 100, 0, 100), 0.1, 1e-12);
}

// OpenBLAS's own thread count, read through its C interface (nullptr: another BLAS).
int (*openblas_threads())() {
  return reinterpret_cast<int (*)()>(dlsym(RTLD_DEFAULT, "openblas_get_num_threads"));
}

TEST_F(TrainerTest, TrainingNarrowsTheBlasPoolAndRestoresIt) {
  const auto get = openblas_threads();
  if (get == nullptr) GTEST_SKIP() << "libtorch is not linked against OpenBLAS here";
  const ScopedBlasThreads outer(3);  // a known pool size to come back to
  ASSERT_EQ(get(), 3) << outer.description();
  {
    const ScopedBlasThreads inner(1);
    EXPECT_EQ(get(), 1);
    EXPECT_NE(inner.description().find("OpenBLAS: 3 -> 1"), std::string::npos)
        << inner.description();
  }
  EXPECT_EQ(get(), 3);
  {
    const ScopedBlasThreads untouched(0);
    EXPECT_EQ(get(), 3);
  }

  TempDir dir;
  TrainJob job = test::tiny_job(*data_, dir.file("run"), 1, 2, 4);
  ASSERT_EQ(job.train.blas_threads, 1);  // the default
  std::vector<int> seen;
  TrainControl control;
  control.on_step = [&](const TrainControl::StepInfo&) { seen.push_back(get()); };
  ASSERT_TRUE(train(job, control).finished);
  EXPECT_EQ(seen, std::vector<int>({1, 1}));
  EXPECT_EQ(get(), 3);  // restored when training ends

  job = test::tiny_job(*data_, dir.file("run0"), 1, 1, 4);
  job.train.blas_threads = 0;  // the library's own pool, untouched
  seen.clear();
  ASSERT_TRUE(train(job, control).finished);
  EXPECT_EQ(seen, std::vector<int>({3}));
}

TEST(TrainOptionsCheck, NamesTheField) {
  TrainOptions options;
  options.lr = 0;
  try {
    options.check();
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "lr must be > 0 (got 0)");
  }
  options = TrainOptions();
  options.blas_threads = -1;
  try {
    options.check();
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "blas_threads must be >= 0 (0: the BLAS library's default) (got -1)");
  }
  PairSelectionOptions selection;
  selection.min_overlap = 0.6;
  selection.max_overlap = 0.5;
  EXPECT_THROW(selection.check(), ConfigError);
}

TEST(TrainPrecision, ParsesTheThreeNamesAndFollowsTheCpu) {
  for (TrainPrecision p :
       {TrainPrecision::kFloat32, TrainPrecision::kBFloat16, TrainPrecision::kAuto}) {
    EXPECT_EQ(parse_train_precision(to_string(p)), p);
  }
  try {
    parse_train_precision("fp16");
    FAIL() << "fp16 accepted";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "precision must be 'fp32', 'bf16' or 'auto' (got 'fp16')");
  }
  const CpuBf16 cpu = cpu_bf16();
  EXPECT_EQ(backbone_dtype_for(TrainPrecision::kFloat32), torch::kFloat);
  EXPECT_EQ(backbone_dtype_for(TrainPrecision::kAuto),
            cpu.native ? torch::kBFloat16 : torch::kFloat);
  if (cpu.native) {
    EXPECT_EQ(backbone_dtype_for(TrainPrecision::kBFloat16), torch::kBFloat16);
  } else {
    try {
      backbone_dtype_for(TrainPrecision::kBFloat16);
      FAIL() << "bf16 accepted without bfloat16 instructions";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("bf16 needs a CPU with bfloat16 instructions"),
                std::string::npos)
          << e.what();
    }
  }
}

// train.channels_last: the three names, and "auto" picks NHWC exactly where /proc/cpuinfo lists
// AVX-512 F/BW/VL/DQ (read independently of cpuid); narrow backbones stay NCHW whatever is set.
TEST(ChannelsLast, ParsesTheThreeNamesAndFollowsTheCpu) {
  for (ChannelsLast c : {ChannelsLast::kOff, ChannelsLast::kOn, ChannelsLast::kAuto}) {
    EXPECT_EQ(parse_channels_last(to_string(c)), c);
  }
  try {
    parse_channels_last("yes");
    FAIL() << "yes accepted";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "channels_last must be 'true', 'false' or 'auto' (got 'yes')");
  }
  EXPECT_TRUE(use_channels_last(ChannelsLast::kOn, 64));
  EXPECT_FALSE(use_channels_last(ChannelsLast::kOff, 64));
  EXPECT_FALSE(use_channels_last(ChannelsLast::kOn, 4));
  EXPECT_FALSE(use_channels_last(ChannelsLast::kAuto, 12));
  std::ifstream cpuinfo("/proc/cpuinfo");
  std::string line;
  while (std::getline(cpuinfo, line) && line.rfind("flags", 0) != 0) {
  }
  if (line.empty()) GTEST_SKIP() << "no flags line in /proc/cpuinfo";
  std::istringstream words(line);
  std::set<std::string> flags{std::istream_iterator<std::string>(words), {}};
  const bool avx512 = flags.count("avx512f") && flags.count("avx512bw") &&
                      flags.count("avx512vl") && flags.count("avx512dq");
  EXPECT_EQ(cpu_avx512(), avx512);
  EXPECT_EQ(use_channels_last(ChannelsLast::kAuto, 16), avx512);
}

// A bf16 run trains (finite losses close to the float run's, not equal to them) and keeps
// float weights in its checkpoint.
TEST_F(TrainerTest, Bfloat16TrainingKeepsFloatWeightsAndTracksTheFloatRun) {
  const CpuBf16 cpu = cpu_bf16();
  if (!cpu.native) GTEST_SKIP() << "no bfloat16 instructions here (" << cpu.detail << ")";
  TempDir dir;
  std::vector<double> losses[2];
  int which = 0;
  TrainControl control;
  control.on_step = [&](const TrainControl::StepInfo& info) { losses[which].push_back(info.loss); };
  TrainJob job = test::tiny_job(*data_, dir.file("fp32"), 1, 3, 4);
  ASSERT_TRUE(train(job, control).finished);
  which = 1;
  job = test::tiny_job(*data_, dir.file("bf16"), 1, 3, 4);
  job.train.precision = TrainPrecision::kBFloat16;
  ASSERT_TRUE(train(job, control).finished);
  ASSERT_EQ(losses[0].size(), 3u);
  ASSERT_EQ(losses[1].size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_TRUE(std::isfinite(losses[1][i]));
    EXPECT_NEAR(losses[1][i], losses[0][i], 0.05 * std::abs(losses[0][i]) + 1e-3) << "step " << i;
  }
  EXPECT_NE(losses[1][0], losses[0][0]) << "the bf16 run computed float's loss bit for bit";
  for (const auto& [name, tensor] :
       test::checkpoint_tensors(dir.file("bf16/checkpoints/last.pt"))) {
    if (tensor.is_floating_point()) {
      EXPECT_EQ(tensor.scalar_type(), torch::kFloat) << name;
    }
  }
}

}  // namespace
}  // namespace rpr
