// Pair-mining benchmark: ordered pairs scored per second with 1 thread and all threads on the
// real 7-Scenes train poses (chess: 4000 frames, 16M ordered pairs; redkitchen: 7000 frames,
// 49M), default indoor overlap options. Prints one Markdown table row per (scene, threads).
//
// usage: bench_pairs <data/real_poses dir> [scene ...]
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "data/dataset.h"
#include "data/pair_mining.h"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: bench_pairs <data/real_poses dir> [scene ...]\n");
    return 2;
  }
  const std::string root = argv[1];
  std::vector<std::string> scenes;
  for (int i = 2; i < argc; ++i) scenes.push_back(argv[i]);
  if (scenes.empty()) scenes = {"chess", "redkitchen"};
  const int all = static_cast<int>(std::thread::hardware_concurrency());
  std::printf(
      "| scene | frames | ordered pairs | threads | seconds | pairs/s (all ordered) | "
      "culled | grid-tested pairs | point tests/s | kept (score > 0) |\n");
  std::printf("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const std::string& scene : scenes) {
    rpr::DatasetOptions dataset;
    dataset.format = rpr::DatasetFormat::kPoseList;
    dataset.root = root + "/7scenes/" + scene + "/pgt_dslam";
    dataset.train_file = scene + "_train.txt";
    dataset.test_file = scene + "_test.txt";
    const rpr::SplitFrames train = rpr::read_split(dataset, "train");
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
