// Frames per second of the synthetic scene generator (render + PNG encoding + writing) on the
// default scene at 320x240 and 640x480, with 1 and 2 threads. Scene set-up (layout, shadow
// maps, trajectories) is timed separately.
//   bench_synth [frames at 320x240 (default 200)]
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <string>

#include "synth/synth.h"

int main(int argc, char** argv) {
  const int frames = argc > 1 ? std::max(8, std::atoi(argv[1])) : 200;
  std::string base = (std::filesystem::temp_directory_path() / "rpr_bench_synth_XXXXXX").string();
  if (::mkdtemp(base.data()) == nullptr) {
    std::perror("mkdtemp");
    return 1;
  }
  std::printf(
      "| resolution | threads | frames | scene set-up (s) | render + write (s) | frames/s | CPU ms "
      "per frame (set-up included) |\n");
  std::printf("|---|---|---|---|---|---|---|\n");
  int run = 0;
  for (const auto& [width, height] : {std::pair{320, 240}, std::pair{640, 480}}) {
    for (int threads : {1, 2}) {
      rpr::SynthOptions options;
      options.width = width;
      options.height = height;
      options.threads = threads;
      options.sequences = 2;
      options.test_sequences = {2};
      options.frames_per_sequence = std::max(4, frames * 320 / width / 2);
      rpr::SynthOutputOptions output;
      output.out_dir = base + "/run" + std::to_string(run++);
      const std::clock_t cpu = std::clock();
      const rpr::SynthSummary summary = rpr::write_synth_scene(options, output);
      const double cpu_seconds = static_cast<double>(std::clock() - cpu) / CLOCKS_PER_SEC;
      std::printf("| %dx%d | %d | %d | %.2f | %.2f | %.1f | %.1f |\n", width, height, threads,
                  summary.frames_written, summary.scene_seconds, summary.render_seconds,
                  summary.frames_per_second(), 1000.0 * cpu_seconds / summary.frames_written);
      std::fflush(stdout);
      std::filesystem::remove_all(output.out_dir);
    }
  }
  std::filesystem::remove_all(base);
  return 0;
}
