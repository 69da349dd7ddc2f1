// Evaluation benchmark: pose-decoder pairs/s on cached descriptors (the per-pair cost of rpr
// eval), against the backbone's images/s, which is what a pair would cost without the descriptor
// cache (two images per pair). Architecture of configs/quick.yaml (ResNet-18 width 16, light
// stem, 96x72, 256-d descriptor, decoder 512-256).
//
// Two decoders in the same run, on the same pairs:
//   plain       per batch, gather both descriptors of every pair and run the whole decoder
//               (PoseDecoderImpl::forward), then convert to canonical poses: the evaluation
//               before the factorisation, kept here as the reference;
//   factorised  inference/evaluate.h decode_pairs: the first layer once per image (project_anchor,
//               project_query), per pair a fused gather + add + ReLU and the later layers
//               (decode_projected), then the same conversion.
// Each row is the best of kRepeats interleaved runs (the machine is shared), with the process's
// CPU seconds (all threads, spinning included) of that run. The two outputs are compared (max
// translation and rotation difference).
//
// Then the correlation decoder (model.decoder_input correlation), which has no factorisation:
// its pairs/s on random codes, best of 3 runs.
//
// Prints Markdown tables. usage: bench_eval [PAIRS] [THREADS] (default 200000 pairs, all cores;
// 1000000 for the million-pair row). torch's Linear layers run on the system BLAS: Debian's
// reference libblas3 is about 15x slower than OpenBLAS (libopenblas0-pthread) here.
#include <torch/torch.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <functional>
#include <random>
#include <vector>

#include "eval/predictions.h"
#include "geometry/rigid3.h"
#include "inference/evaluate.h"
#include "util/parallel.h"

namespace {

using namespace rpr;

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// The evaluation loop before the factorisation: whole decoder per pair.
std::vector<Rigid3> decode_plain(Model& model, const DescriptorMatrix& anchor_descriptors,
                                 const DescriptorMatrix& query_descriptors,
                                 const std::vector<uint32_t>& anchors,
                                 const std::vector<uint32_t>& queries, int batch, int threads) {
  torch::set_num_threads(threads);
  torch::NoGradGuard no_grad;
  const torch::Tensor all_anchors =
      torch::from_blob(const_cast<float*>(anchor_descriptors.data()),
                       {anchor_descriptors.rows(), anchor_descriptors.cols()}, torch::kFloat32);
  const torch::Tensor all_queries =
      torch::from_blob(const_cast<float*>(query_descriptors.data()),
                       {query_descriptors.rows(), query_descriptors.cols()}, torch::kFloat32);
  const size_t n = anchors.size();
  std::vector<Rigid3> out(n);
  for (size_t start = 0; start < n; start += batch) {
    const size_t stop = std::min(n, start + static_cast<size_t>(batch));
    const torch::Tensor a = torch::from_blob(const_cast<uint32_t*>(anchors.data() + start),
                                             {static_cast<int64_t>(stop - start)}, torch::kInt32)
                                .to(torch::kInt64);
    const torch::Tensor q = torch::from_blob(const_cast<uint32_t*>(queries.data() + start),
                                             {static_cast<int64_t>(stop - start)}, torch::kInt32)
                                .to(torch::kInt64);
    const PosePrediction p =
        model.siamese->decode(all_anchors.index_select(0, a), all_queries.index_select(0, q));
    const torch::Tensor t = p.translation.contiguous();
    const torch::Tensor r = p.rotation.contiguous();
    const float* t_data = t.data_ptr<float>();
    const float* r_data = r.data_ptr<float>();
    parallel_for(stop - start, threads, 4096, [&](size_t b, size_t e, int) {
      for (size_t i = b; i < e; ++i) {
        const float* ti = t_data + 3 * i;
        const float* ri = r_data + 4 * i;
        out[start + i] = canonical_pose(Rigid3(Eigen::Quaterniond(ri[0], ri[1], ri[2], ri[3]),
                                               Eigen::Vector3d(ti[0], ti[1], ti[2])));
      }
    });
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  const int total = argc > 1 ? std::atoi(argv[1]) : 200000;
  const int threads = resolve_threads(argc > 2 ? std::atoi(argv[2]) : 0);
  if (total < 1 || threads < 1) {
    std::fprintf(stderr, "usage: bench_eval [PAIRS >= 1] [THREADS >= 1]\n");
    return 2;
  }
  torch::manual_seed(1);
  ModelOptions options;
  options.siamese.backbone.width = 16;
  options.siamese.backbone.stem = StemType::kLight;
  Model model = build_model(options);
  model.siamese->eval();
  torch::set_num_threads(threads);

  // Backbone: images/s at 96x72.
  double images_per_s = 0.0;
  {
    torch::NoGradGuard no_grad;
    const torch::Tensor images = torch::randn({64, 3, 72, 96});
    model.siamese->descriptor(images);  // warm-up
    const auto start = std::chrono::steady_clock::now();
    constexpr int kImageRounds = 3;
    for (int i = 0; i < kImageRounds; ++i) model.siamese->descriptor(images);
    images_per_s = kImageRounds * 64 / seconds_since(start);
  }

  // Decoder on cached descriptors.
  constexpr int kAnchors = 2000, kQueries = 1000, kRepeats = 5;
  const int dim = options.siamese.descriptor_dim;
  DescriptorMatrix anchors = DescriptorMatrix::Random(kAnchors, dim);
  DescriptorMatrix queries = DescriptorMatrix::Random(kQueries, dim);
  anchors.rowwise().normalize();
  queries.rowwise().normalize();
  std::mt19937 rng(3);
  std::vector<uint32_t> a(total), q(total);
  for (int i = 0; i < total; ++i) {
    a[i] = rng() % kAnchors;
    q[i] = rng() % kQueries;
  }
  std::printf(
      "| decoder | pairs | decode batch | threads | seconds | CPU s | pairs/s | vs plain | "
      "backbone "
      "images/s (96x72) | speed-up vs two backbone passes per pair |\n"
      "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  double max_t = 0.0, max_r = 0.0;
  for (int batch : {4096, 65536}) {
    InferenceOptions inference;
    inference.decode_batch = batch;
    inference.threads = threads;
    std::vector<Rigid3> plain, factorised;
    const std::function<void()> runs[2] = {
        [&] { plain = decode_plain(model, anchors, queries, a, q, batch, threads); },
        [&] { factorised = decode_pairs(model, anchors, queries, a, q, inference); }};
    double best[2] = {1e30, 1e30}, cpu[2] = {0.0, 0.0};
    for (int repeat = 0; repeat < kRepeats; ++repeat) {
      for (int k = 0; k < 2; ++k) {
        const std::clock_t cpu_start = std::clock();
        const auto start = std::chrono::steady_clock::now();
        runs[k]();
        const double seconds = seconds_since(start);
        if (seconds < best[k]) {
          best[k] = seconds;
          cpu[k] = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
        }
      }
    }
    const char* names[2] = {"plain", "factorised"};
    for (int k = 0; k < 2; ++k) {
      const double pairs_per_s = total / best[k];
      std::printf("| %s | %d | %d | %d | %.3f | %.3f | %.0f | %.2fx | %.0f | %.0fx |\n", names[k],
                  total, batch, threads, best[k], cpu[k], pairs_per_s, best[0] / best[k],
                  images_per_s, pairs_per_s / (images_per_s / 2));
    }
    std::fflush(stdout);
    if (plain.size() != a.size() || factorised.size() != a.size()) return 1;
    for (size_t i = 0; i < a.size(); ++i) {
      max_t = std::max(max_t, (plain[i].translation - factorised[i].translation).norm());
      max_r = std::max(max_r, angular_distance_deg(plain[i], factorised[i]));
    }
  }
  std::printf("\nfactorised vs plain, max difference: translation %.2e, rotation %.2e deg\n", max_t,
              max_r);

  // The correlation decoder of configs/multiroom.yaml (stage 3, 9 x 12 cells, 64 + 16 channels,
  // MLP 256-256) runs whole per pair (no factorisation): its pairs/s on codes of the same shape.
  ModelOptions correlation = options;
  RprModelOptions& c = correlation.siamese;
  c.decoder_input = DecoderInput::kCorrelation;
  c.correlation_stage = 3;
  c.correlation_grid = {9, 12};
  c.correlation_dim = 64;
  c.correlation_context = 16;
  c.decoder_hidden = {256, 256};
  c.pool_grid = {3, 4};
  Model correlated = build_model(correlation);
  correlated.siamese->eval();
  const int64_t code_dim = correlated.siamese->code_dim();
  const DescriptorMatrix anchor_codes = DescriptorMatrix::Random(kAnchors, code_dim);
  const DescriptorMatrix query_codes = DescriptorMatrix::Random(kQueries, code_dim);
  const int n = std::min(total, 50000);
  const std::vector<uint32_t> ca(a.begin(), a.begin() + n), cq(q.begin(), q.begin() + n);
  InferenceOptions inference;
  inference.decode_batch = 4096;
  inference.threads = threads;
  double best = 1e30, cpu = 0.0;
  for (int repeat = 0; repeat < 3; ++repeat) {
    const std::clock_t cpu_start = std::clock();
    const auto start = std::chrono::steady_clock::now();
    const std::vector<Rigid3> poses =
        decode_pairs(correlated, anchor_codes, query_codes, ca, cq, inference);
    const double seconds = seconds_since(start);
    if (poses.size() != ca.size()) return 1;
    if (seconds < best) {
      best = seconds;
      cpu = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
    }
  }
  std::printf(
      "\n| decoder | pairs | decode batch | threads | seconds | CPU s | pairs/s |\n"
      "|---|---:|---:|---:|---:|---:|---:|\n"
      "| correlation (configs/multiroom.yaml) | %d | 4096 | %d | %.3f | %.3f | %.0f |\n",
      n, threads, best, cpu, n / best);
  return 0;
}
