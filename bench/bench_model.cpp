// Model compute benchmark: Siamese forward + backward (model and loss) in pairs per second on
// in-memory tensors, no data loading, for ResNet-18 at 224x224 (batch 8 pairs, 16 images) and
// for small CPU variants at low resolution. Also a full training step (+ Adam) and eval-mode
// forward without gradients. Prints one Markdown table row per (configuration, mode).
//
// usage: bench_model [threads (default 2)] [seconds per measurement (default 5)]
#include <torch/torch.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <functional>
#include <string>
#include <vector>

#include "model/loss.h"
#include "model/rpr_model.h"

namespace {

struct Preset {
  const char* name;
  int width;
  rpr::StemType stem;
  int height;
  int image_width;
  int batch;  // pairs
};

// Runs `step` until `seconds` have passed (at least 3 times, after 2 warm-up calls) and returns
// calls per second.
double rate(const std::function<void()>& step, double seconds) {
  using Clock = std::chrono::steady_clock;
  for (int i = 0; i < 2; ++i) step();
  const auto start = Clock::now();
  int calls = 0;
  double elapsed = 0;
  while (calls < 3 || elapsed < seconds) {
    step();
    ++calls;
    elapsed = std::chrono::duration<double>(Clock::now() - start).count();
  }
  return calls / elapsed;
}

void run(int argc, char** argv) {
  const int threads = argc > 1 ? std::atoi(argv[1]) : 2;
  const double seconds = argc > 2 ? std::atof(argv[2]) : 5.0;
  torch::set_num_threads(threads);
  torch::manual_seed(0);
  const std::vector<Preset> presets = {
      {"ResNet-18", 64, rpr::StemType::kStandard, 224, 224, 8},
      {"ResNet-18 width 32, light stem", 32, rpr::StemType::kLight, 96, 128, 16},
      {"ResNet-18 width 16, light stem", 16, rpr::StemType::kLight, 60, 80, 32},
  };
  std::printf("| model | input | batch (pairs) | threads | mode | pairs/s | ms/batch |\n");
  std::printf("|---|---|---:|---:|---|---:|---:|\n");
  for (const Preset& p : presets) {
    rpr::RprModelOptions options;
    options.backbone.width = p.width;
    options.backbone.stem = p.stem;
    rpr::RprModel model(options);
    rpr::PoseLoss loss;
    std::vector<torch::Tensor> params = model->parameters();
    for (const auto& q : loss->parameters()) params.push_back(q);
    torch::optim::Adam adam(params, torch::optim::AdamOptions(1e-4));
    const torch::Tensor pairs = torch::randn({p.batch, 2, 3, p.height, p.image_width});
    const torch::Tensor t = torch::randn({p.batch, 3});
    const torch::Tensor q = torch::nn::functional::normalize(
        torch::randn({p.batch, 4}), torch::nn::functional::NormalizeFuncOptions().dim(1));

    auto forward_backward = [&] {
      for (auto& param : params) param.mutable_grad() = torch::Tensor();
      loss->forward(model->forward(pairs), t, q).total.backward();
    };
    auto train_step = [&] {
      adam.zero_grad();
      loss->forward(model->forward(pairs), t, q).total.backward();
      adam.step();
    };
    auto forward_eval = [&] {
      torch::NoGradGuard no_grad;
      model->forward(pairs);
    };
    struct Mode {
      const char* name;
      std::function<void()> step;
      bool train;
    };
    for (const Mode& mode : {Mode{"forward + backward", forward_backward, true},
                             Mode{"train step (+ Adam)", train_step, true},
                             Mode{"forward (eval, no grad)", forward_eval, false}}) {
      model->train(mode.train);
      const double batches_per_s = rate(mode.step, seconds);
      std::printf("| %s | %dx%d | %d | %d | %s | %.1f | %.0f |\n", p.name, p.image_width, p.height,
                  p.batch, threads, mode.name, batches_per_s * p.batch, 1000.0 / batches_per_s);
      std::fflush(stdout);
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  try {
    run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_model: %s\n", e.what());
    return 1;
  }
  return 0;
}
