// Evaluation benchmark: pose-decoder pairs/s on cached descriptors (eval/evaluate.h
// decode_pairs, the per-pair cost of rpr eval), against the backbone's images/s, which is what a
// pair would cost without the descriptor cache (two images per pair). Architecture of
// configs/quick.yaml (ResNet-18 width 16, light stem, 96x72, 256-d descriptor, decoder 512-256).
// Prints a Markdown table. usage: bench_eval [PAIRS] (default 200000; 1000000 for the million-pair
// row). torch's Linear layers run on the system BLAS: Debian's reference libblas3 is about 15x
// slower than OpenBLAS (libopenblas0-pthread) here.
#include <torch/torch.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>

#include "eval/evaluate.h"
#include "util/parallel.h"

namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

int main(int argc, char** argv) {
  using namespace rpr;
  const int total = argc > 1 ? std::atoi(argv[1]) : 200000;
  if (total < 1) {
    std::fprintf(stderr, "usage: bench_eval [PAIRS >= 1]\n");
    return 2;
  }
  torch::manual_seed(1);
  ModelOptions options;
  options.siamese.backbone.width = 16;
  options.siamese.backbone.stem = StemType::kLight;
  Model model = build_model(options);
  model.siamese->eval();
  const int threads = resolve_threads(0);
  torch::set_num_threads(threads);

  // Backbone: images/s at 96x72.
  torch::NoGradGuard no_grad;
  const torch::Tensor images = torch::randn({64, 3, 72, 96});
  model.siamese->descriptor(images);  // warm-up
  auto start = std::chrono::steady_clock::now();
  constexpr int kImageRounds = 3;
  for (int i = 0; i < kImageRounds; ++i) model.siamese->descriptor(images);
  const double images_per_s = kImageRounds * 64 / seconds_since(start);

  // Decoder on cached descriptors.
  constexpr int kAnchors = 2000, kQueries = 1000;
  const int dim = options.siamese.descriptor_dim;
  DescriptorMatrix anchors = DescriptorMatrix::Random(kAnchors, dim);
  DescriptorMatrix queries = DescriptorMatrix::Random(kQueries, dim);
  anchors.rowwise().normalize();
  queries.rowwise().normalize();
  std::mt19937 rng(3);
  std::printf(
      "| pairs | decode batch | threads | seconds | pairs/s | backbone images/s (96x72) | "
      "speed-up vs two backbone passes per pair |\n|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const auto& [pairs, batch] : {std::pair<int, int>{total, 4096}, {total, 65536}}) {
    std::vector<uint32_t> a(pairs), q(pairs);
    for (int i = 0; i < pairs; ++i) {
      a[i] = rng() % kAnchors;
      q[i] = rng() % kQueries;
    }
    InferenceOptions inference;
    inference.decode_batch = batch;
    start = std::chrono::steady_clock::now();
    const std::vector<Rigid3> poses = decode_pairs(model, anchors, queries, a, q, inference);
    const double seconds = seconds_since(start);
    const double pairs_per_s = pairs / seconds;
    std::printf("| %d | %d | %d | %.2f | %.0f | %.0f | %.0fx |\n", pairs, batch, threads, seconds,
                pairs_per_s, images_per_s, pairs_per_s / (images_per_s / 2));
    std::fflush(stdout);
    if (poses.size() != a.size()) return 1;
  }
  return 0;
}
