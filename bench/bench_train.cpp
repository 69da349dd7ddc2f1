// Training throughput (issue 4): pairs per second of the real trainer end to end (PairLoader with
// its decoding threads + forward + backward + Adam, through rpr::train) and of pure compute
// (forward + backward + Adam on in-memory tensors, no loader), for ResNet-18 at 224x224 (batch 8)
// and for the quick config's model (ResNet-18 width 16, light stem, 96x72, batch 32). Prints CSV
// lines "preset,mode,pairs_per_s,parameters"; scripts/bench_train.sh runs it next to the PyTorch
// peer (tools/bench_peer_pytorch.py) and prints the table.
//
// The ResNet-18 preset decodes every image (the image cache is cold in the first epoch); the
// quick preset warms its image cache first (it trains several epochs with loader.cache on).
//
// usage: bench_train SCENE PAIRS.npy [threads (2)] [steps (30)] [presets (resnet18_224,quick)]
//                    [channels_last (auto)]
// The quick preset times 4 x steps (its steps are about 40 times cheaper). channels_last is
// train.channels_last (true, false, auto); a line "preset,layout,NHWC|NCHW" says what it chose.
#include <torch/torch.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "data/dataset.h"
#include "data/pair_file.h"
#include "data/pair_loader.h"
#include "model/loss.h"
#include "model/model.h"
#include "train/trainer.h"
#include "util/allocator.h"
#include "util/blas_threads.h"
#include "util/float_env.h"

namespace {

using Clock = std::chrono::steady_clock;

struct Preset {
  std::string name;
  int width;
  rpr::StemType stem;
  int image_width;
  int image_height;
  int resize;
  int batch;
  bool warm_cache;
  int step_factor;  // timed steps: steps x this (the quick preset's steps are 40x cheaper)
};

const std::vector<Preset> kPresets = {
    {"resnet18_224", 64, rpr::StemType::kStandard, 224, 224, 256, 8, false, 1},
    {"quick", 16, rpr::StemType::kLight, 96, 72, 72, 32, true, 4},
};

rpr::ModelOptions model_options(const Preset& p) {
  rpr::ModelOptions options;
  options.siamese.backbone.width = p.width;
  options.siamese.backbone.stem = p.stem;
  return options;
}

int64_t parameter_count(const rpr::Model& model) {
  int64_t n = 0;
  for (const auto& p : model.module()->parameters()) n += p.numel();
  return n;
}

double compute_rate(const Preset& p, bool channels_last, int warmup, int steps) {
  torch::manual_seed(0);
  const rpr::ScopedBlasThreads blas(rpr::TrainOptions().blas_threads);  // as the trainer does
  rpr::Model model = rpr::build_model(model_options(p));
  rpr::PoseLoss loss;
  std::vector<torch::Tensor> params = model.siamese->parameters();
  for (const auto& q : loss->parameters()) params.push_back(q);
  torch::optim::Adam adam(params, torch::optim::AdamOptions(1e-4));
  model.siamese->train();
  torch::Tensor pairs = torch::randn({p.batch, 2, 3, p.image_height, p.image_width});
  if (channels_last) {  // as the trainer does (train.channels_last)
    rpr::to_channels_last(*model.siamese);
    pairs = rpr::pairs_channels_last(pairs);
  }
  const torch::Tensor t = torch::randn({p.batch, 3});
  const torch::Tensor q = torch::nn::functional::normalize(
      torch::randn({p.batch, 4}), torch::nn::functional::NormalizeFuncOptions().dim(1));
  auto step = [&] {
    adam.zero_grad();
    loss->forward(model.siamese->forward(pairs), t, q).total.backward();
    adam.step();
  };
  for (int i = 0; i < warmup; ++i) step();
  const auto start = Clock::now();
  for (int i = 0; i < steps; ++i) step();
  return steps * p.batch / std::chrono::duration<double>(Clock::now() - start).count();
}

double end_to_end_rate(const Preset& p, const std::string& scene, const std::string& pair_file,
                       int threads, rpr::ChannelsLast channels_last, int warmup, int steps) {
  rpr::DatasetOptions dataset;
  dataset.root = scene;
  const rpr::SplitFrames frames = rpr::read_split(dataset, "train");
  rpr::ImageTransformOptions transform = rpr::ImageTransformOptions::eval();
  transform.width = p.image_width;
  transform.height = p.image_height;
  transform.resize = p.resize;
  transform.brightness = transform.contrast = transform.saturation = 0.3;
  transform.hue = 0.05;
  rpr::PairDatasetOptions samples;
  samples.cache = p.warm_cache;
  const rpr::PairSet pairs = rpr::read_pair_set(pair_file);
  auto data = std::make_shared<rpr::PairDataset>(pairs, frames.frames, frames.frames, transform,
                                                 samples, pair_file);
  if (p.warm_cache) {
    std::set<uint32_t> seen;
    std::vector<float> images(data->sample_floats());
    float label[rpr::kPoseValues];
    for (size_t i = 0; i < pairs.pairs.size() && seen.size() < frames.frames.size(); ++i) {
      const rpr::PairRecord& r = pairs.pairs[i];
      if (seen.insert(r.anchor).second | seen.insert(r.query).second) {
        data->get(i, 0, images.data(), label);
      }
    }
  }

  const std::string run_dir = (std::filesystem::temp_directory_path() /
                               ("rpr_bench_train_" + p.name + "_" + std::to_string(::getpid())))
                                  .string();
  std::filesystem::remove_all(run_dir);
  rpr::TrainJob job;
  job.model = model_options(p);
  job.train.epochs = 1;
  job.train.steps_per_epoch = warmup + steps;
  job.train.lr = 1e-4;
  job.train.threads = threads;
  job.train.channels_last = channels_last;
  job.train.log_every = 1000000;
  job.loader.batch_size = p.batch;
  job.loader.workers = threads;
  job.loader.prefetch = 4;
  job.train_pairs = data;
  job.run_dir = run_dir;
  job.config_yaml = "bench: " + p.name + "\n";
  Clock::time_point start, end;
  rpr::TrainControl control;
  control.progress = false;
  control.on_step = [&](const rpr::TrainControl::StepInfo& info) {
    if (info.step == warmup) start = Clock::now();
    if (info.step == warmup + steps) end = Clock::now();
  };
  rpr::train(job, control);
  std::filesystem::remove_all(run_dir);
  return steps * p.batch / std::chrono::duration<double>(end - start).count();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s SCENE PAIRS.npy [threads] [steps] [presets] [channels_last]\n",
                 argv[0]);
    return 2;
  }
  const std::string scene = argv[1];
  const std::string pair_file = argv[2];
  const int threads = argc > 3 ? std::atoi(argv[3]) : 2;
  const int steps = argc > 4 ? std::atoi(argv[4]) : 30;
  const std::string wanted = argc > 5 ? argv[5] : "resnet18_224,quick";
  rpr::ChannelsLast channels_last = rpr::ChannelsLast::kAuto;
  try {
    if (argc > 6) channels_last = rpr::parse_channels_last(argv[6]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_train: %s\n", e.what());
    return 2;
  }
  constexpr int kWarmup = 2;
  rpr::retain_freed_memory();  // as the rpr command does
  rpr::flush_subnormals();
  torch::set_num_threads(threads);
  std::stringstream list(wanted);
  std::string name;
  while (std::getline(list, name, ',')) {
    for (const Preset& p : kPresets) {
      if (p.name != name) continue;
      const int64_t parameters = parameter_count(rpr::build_model(model_options(p)));
      try {
        const bool nhwc = rpr::use_channels_last(channels_last, p.width);
        std::printf("%s,layout,%s\n", p.name.c_str(), nhwc ? "NHWC" : "NCHW");
        const int timed = steps * p.step_factor;
        const double e2e =
            end_to_end_rate(p, scene, pair_file, threads, channels_last, kWarmup, timed);
        std::printf("%s,cpp_e2e,%.2f,%lld\n", p.name.c_str(), e2e,
                    static_cast<long long>(parameters));
        std::fflush(stdout);
        const double compute = compute_rate(p, nhwc, kWarmup, timed);
        std::printf("%s,cpp_compute,%.2f,%lld\n", p.name.c_str(), compute,
                    static_cast<long long>(parameters));
        std::fflush(stdout);
      } catch (const std::exception& e) {
        std::fprintf(stderr, "bench_train: %s: %s\n", p.name.c_str(), e.what());
        return 1;
      }
    }
  }
  return 0;
}
