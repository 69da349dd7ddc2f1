// Pair-mining benchmark on the real 7-Scenes train poses (chess: 4000 frames, 16M ordered pairs;
// redkitchen: 7000 frames, 49M), default indoor overlap options.
//
// usage: bench_pairs <data/real_poses dir> [scene ...]
//   ordered pairs scored per second with 1 thread and all threads: one Markdown table row per
//   (scene, threads).
// usage: bench_pairs --phases <data/real_poses dir> <scene> <out dir> [threads ...]
//   the phases of `rpr pairs` on that scene's train x train pairs (read the split, mine, build
//   the pair set, write the .npy and its sidecar), each timed, per thread count (default 1 and
//   all), one row each, and the speed-up of every phase against the first thread count.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include "data/dataset.h"
#include "data/pair_file.h"
#include "data/pair_mining.h"
#include "util/files.h"

namespace {

rpr::DatasetOptions seven_scenes(const std::string& root, const std::string& scene) {
  rpr::DatasetOptions dataset;
  dataset.format = rpr::DatasetFormat::kPoseList;
  dataset.root = root + "/7scenes/" + scene + "/pgt_dslam";
  dataset.name = scene;
  dataset.train_file = scene + "_train.txt";
  dataset.test_file = scene + "_test.txt";
  return dataset;
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

int throughput(const std::string& root, std::vector<std::string> scenes) {
  if (scenes.empty()) scenes = {"chess", "redkitchen"};
  const int all = static_cast<int>(std::thread::hardware_concurrency());
  std::printf(
      "| scene | frames | ordered pairs | threads | seconds | pairs/s (all ordered) | "
      "culled | grid-tested pairs | point tests/s | kept (score > 0) |\n");
  std::printf("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const std::string& scene : scenes) {
    const rpr::SplitFrames train = rpr::read_split(seven_scenes(root, scene), "train");
    for (int threads : {1, all}) {
      rpr::PairMiningOptions options;
      options.threads = threads;
      rpr::PairMiningStats stats;
      const auto pairs = rpr::mine_pairs(train.frames, train.frames, true, options, &stats);
      std::printf("| %s | %zu | %llu | %d | %.2f | %.3g | %.1f%% | %llu | %.3g | %zu |\n",
                  scene.c_str(), train.frames.size(),
                  static_cast<unsigned long long>(stats.candidate_pairs), threads, stats.seconds,
                  stats.candidate_pairs / stats.seconds, 100.0 * stats.culled_fraction(),
                  static_cast<unsigned long long>(stats.scored_pairs),
                  stats.point_tests / stats.seconds, pairs.size());
      std::fflush(stdout);
    }
  }
  return 0;
}

struct Phases {
  int threads = 1;
  double read = 0, mine = 0, pack = 0, write = 0;
  size_t pairs = 0;
  double total() const { return read + mine + pack + write; }
};

int phases(const std::string& root, const std::string& scene, const std::string& out,
           std::vector<int> thread_counts) {
  if (thread_counts.empty())
    thread_counts = {1, static_cast<int>(std::thread::hardware_concurrency())};
  rpr::ensure_directory(out);
  const rpr::DatasetOptions dataset = seven_scenes(root, scene);
  std::vector<Phases> rows;
  for (int threads : thread_counts) {
    Phases p;
    p.threads = threads;
    auto start = std::chrono::steady_clock::now();
    const rpr::SplitFrames train = rpr::read_split(dataset, "train");
    p.read = seconds_since(start);
    rpr::PairMiningOptions options;
    options.threads = threads;
    rpr::PairMiningStats stats;
    start = std::chrono::steady_clock::now();
    std::vector<rpr::PairRecord> pairs =
        rpr::mine_pairs(train.frames, train.frames, true, options, &stats);
    p.mine = seconds_since(start);
    start = std::chrono::steady_clock::now();
    const rpr::PairSet set =
        rpr::make_pair_set(dataset, train, train, options, std::move(pairs), stats);
    p.pack = seconds_since(start);
    start = std::chrono::steady_clock::now();
    rpr::write_pair_set(rpr::join_path(out, "pairs_train_train.npy"), set);
    p.write = seconds_since(start);
    p.pairs = set.pairs.size();
    rows.push_back(p);
  }
  std::printf(
      "| threads | read split (s) | mine (s) | pair set (s) | write npy + sidecar (s) | "
      "total (s) | pairs | speed-up mine | speed-up total |\n");
  std::printf("|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const Phases& p : rows) {
    std::printf("| %d | %.3f | %.3f | %.3f | %.3f | %.3f | %zu | %.2fx | %.2fx |\n", p.threads,
                p.read, p.mine, p.pack, p.write, p.total(), p.pairs, rows.front().mine / p.mine,
                rows.front().total() / p.total());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc >= 5 && std::strcmp(argv[1], "--phases") == 0) {
    std::vector<int> threads;
    for (int i = 5; i < argc; ++i) threads.push_back(std::atoi(argv[i]));
    return phases(argv[2], argv[3], argv[4], threads);
  }
  if (argc < 2 || argv[1][0] == '-') {
    std::fprintf(stderr,
                 "usage: bench_pairs <data/real_poses dir> [scene ...]\n"
                 "       bench_pairs --phases <data/real_poses dir> <scene> <out dir> "
                 "[threads ...]\n");
    return 2;
  }
  std::vector<std::string> scenes;
  for (int i = 2; i < argc; ++i) scenes.push_back(argv[i]);
  return throughput(argv[1], scenes);
}
