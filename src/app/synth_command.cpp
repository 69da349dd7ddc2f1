// rpr synth: render a synthetic indoor scene in the 7-Scenes (or Cambridge) layout.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cstdio>

#include "app/cli.h"
#include "app/commands.h"
#include "app/config.h"
#include "app/options_io.h"
#include "data/synth.h"
#include "util/error.h"
#include "util/progress.h"

namespace rpr {

namespace {

struct SynthFlags {
  CommonFlags common;
  std::string out_dir = "runs/synth";
  bool force = false;
  bool preview = false;
  int threads = -1;
};

std::string join_numbers(const std::vector<int>& numbers) {
  std::string text;
  for (int n : numbers) text += (text.empty() ? "" : ",") + std::to_string(n);
  return text;
}

int run_synth(const SynthFlags& flags) {
  setup_logging(flags.common);
  Config config = Config::load(flags.common.config_path, flags.common.overrides);
  SynthOptions options = read_synth_options(config);
  if (flags.threads >= 0) options.threads = flags.threads;
  config.check_unused();

  SynthOutputOptions output;
  output.out_dir = flags.out_dir;
  output.force = flags.force;
  output.preview_only = flags.preview;
  output.config_yaml = config.resolved_yaml();
  check_synth_output_dir(output);  // fail before any work

  const Camera camera = options.camera();
  const int total = options.sequences * options.frames_per_sequence;
  spdlog::info("rendering {} sequences x {} frames at {}x{} (seed {}, {} layout){}",
               options.sequences, options.frames_per_sequence, camera.width, camera.height,
               options.seed, to_string(options.format), flags.preview ? ", previews only" : "");
  Progress progress("rendering", static_cast<uint64_t>(total),
                    !flags.common.quiet && !flags.preview);
  const SynthSummary summary = write_synth_scene(options, output, [&] { progress.add(1); });
  progress.finish();

  if (flags.preview) {
    std::printf("previews written to %s\n  %s\n  %s\n", summary.out_dir.c_str(),
                summary.contact_sheet.c_str(), summary.trajectory_plot.c_str());
    return kExitOk;
  }
  std::printf("synthetic scene written to %s (%s layout)\n", summary.out_dir.c_str(),
              to_string(options.format).c_str());
  std::printf(
      "  %d sequences x %d frames at %dx%d: train sequences %s (%d frames), test %s (%d frames)\n",
      options.sequences, options.frames_per_sequence, camera.width, camera.height,
      join_numbers(options.split_sequences("train")).c_str(), summary.train_frames,
      join_numbers(options.split_sequences("test")).c_str(), summary.test_frames);
  std::printf("  rendered in %.1f s (%.1f frames/s; scene set-up %.2f s)\n", summary.render_seconds,
              summary.frames_per_second(), summary.scene_seconds);
  std::printf("  preview: %s\n           %s\n", summary.contact_sheet.c_str(),
              summary.trajectory_plot.c_str());
  if (options.format == SynthFormat::kCambridge) {
    std::printf(
        "  use it with: --set dataset.format=cambridge --set dataset.root=%s "
        "--set dataset.camera.fx=%g --set dataset.camera.fy=%g --set dataset.camera.cx=%g "
        "--set dataset.camera.cy=%g --set dataset.camera.width=%d --set dataset.camera.height=%d\n",
        summary.out_dir.c_str(), camera.fx, camera.fy, camera.cx, camera.cy, camera.width,
        camera.height);
  } else {
    std::printf("  use it with: --set dataset.format=7scenes --set dataset.root=%s\n",
                summary.out_dir.c_str());
  }
  return kExitOk;
}

}  // namespace

int synth_main(int argc, char** argv) {
  CLI::App app(
      "Render a synthetic indoor scene (images, depth, poses) in the 7-Scenes layout, "
      "or the Cambridge layout with synth.format=cambridge. The defaults are those of "
      "configs/synth.yaml.",
      "rpr synth");
  SynthFlags flags;
  add_common_flags(app, &flags.common);
  app.add_option("-o,--out", flags.out_dir, "Scene directory to create")->capture_default_str();
  app.add_flag("--force", flags.force, "Replace an existing scene written by rpr synth");
  app.add_flag(
      "--preview", flags.preview,
      "Write only synth.yaml and the previews (contact sheet of 16 frames, trajectory plot)");
  app.add_option("-j,--threads", flags.threads,
                 "Rendering threads (0 = all cores; config threads)");
  return parse_and_run(app, argc, argv, [&] { return run_synth(flags); });
}

}  // namespace rpr
