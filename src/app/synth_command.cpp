// rpr synth: render a synthetic indoor scene in the 7-Scenes (or Cambridge) layout, or with
// --rooms N a corpus of N rooms with per-room diversity knobs (synth/synth_corpus.h).
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <memory>

#include "app/cli.h"
#include "app/command_keys.h"
#include "app/commands.h"
#include "config/config.h"
#include "config/options_io.h"
#include "synth/synth.h"
#include "synth/synth_corpus.h"
#include "synth/synth_paths.h"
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
  int rooms = 0;             // --rooms N: a corpus of N rooms
  bool rooms_given = false;  // --rooms was on the command line
  SynthPathsOptions paths;   // --trajectory POSES: a room around given camera paths
};

std::string join_numbers(const std::vector<int>& numbers) {
  std::string text;
  for (int n : numbers) text += (text.empty() ? "" : ",") + std::to_string(n);
  return text;
}

// Renders (or completes) the corpus of flags.rooms rooms from the base options.
int run_corpus(const SynthFlags& flags, const SynthOptions& base) {
  using Clock = std::chrono::steady_clock;
  SynthCorpusOptions corpus_options;
  corpus_options.out_dir = flags.out_dir;
  corpus_options.rooms = flags.rooms;
  corpus_options.force = flags.force;
  const Camera camera = base.camera();
  spdlog::info("corpus of {} rooms (seeds {}..{}) in {}: {} sequences x {} frames at {}x{} each",
               flags.rooms, base.seed, base.seed + static_cast<uint64_t>(flags.rooms) - 1,
               flags.out_dir, base.sequences, base.frames_per_sequence, camera.width,
               camera.height);

  const auto start = Clock::now();
  int rendered = 0;
  int kept = 0;
  double render_seconds = 0.0;  // of the rooms rendered so far, for the ETA
  Clock::time_point room_start;
  std::unique_ptr<Progress> bar;
  SynthCorpusCallbacks callbacks;
  callbacks.on_room_start = [&](const SynthRoomProgress& p) {
    const SynthOptions& o = p.room->options;
    const std::string label = str_cat("room ", p.index + 1, "/", p.count);
    if (p.kept) {
      spdlog::info("{} {}: complete, kept", label, p.room->name);
      return;
    }
    std::string eta;
    if (rendered > 0) {
      eta = str_cat(", ETA ",
                    Progress::format_duration(render_seconds / rendered * p.left_to_render));
    }
    spdlog::info(
        "{} {}{}: {:.2f} x {:.2f} x {:.2f} m, {} furniture, {} objects, {} posters, {} windows, {} "
        "lights, ambient {}, camera {}-{} m, speed {} m/frame{}",
        label, p.room->name, p.replaced ? " (made with other settings: rendering again)" : "",
        p.room->room_size[0], p.room->room_size[1], p.room->room_size[2], o.furniture,
        o.small_objects, o.posters, o.windows, o.lights, o.ambient, o.min_camera_height,
        o.max_camera_height, o.speed, eta);
    room_start = Clock::now();
    bar = std::make_unique<Progress>(
        label, static_cast<uint64_t>(o.sequences) * static_cast<uint64_t>(o.frames_per_sequence),
        !flags.common.quiet);
  };
  callbacks.on_frame = [&] { bar->add(1); };
  callbacks.on_room_done = [&](const SynthRoomProgress& p) {
    if (p.kept) {
      ++kept;
      return;
    }
    bar->finish();
    bar.reset();
    ++rendered;
    render_seconds += std::chrono::duration<double>(Clock::now() - room_start).count();
  };
  const SynthCorpus corpus = write_synth_corpus(base, corpus_options, callbacks);
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();

  const SynthCorpusRoom& first = corpus.rooms.front();
  std::printf("synthetic corpus written to %s: %d rooms (seeds %llu..%llu; %d rendered, %d kept)\n",
              corpus.dir.c_str(), static_cast<int>(corpus.rooms.size()),
              static_cast<unsigned long long>(first.seed),
              static_cast<unsigned long long>(corpus.rooms.back().seed), rendered, kept);
  std::printf(
      "  each room: %d sequences x %d frames at %dx%d (%d train, %d test frames), %s layout\n",
      base.sequences, base.frames_per_sequence, camera.width, camera.height, first.train_frames,
      first.test_frames, to_string(base.format).c_str());
  if (rendered > 0) {
    std::printf("  %.1f s in all (%.1f s per rendered room)\n", seconds, render_seconds / rendered);
  } else {
    std::printf("  %.1f s in all (every room was complete already)\n", seconds);
  }
  std::printf("  index: %s/corpus.json\n", corpus.dir.c_str());
  std::printf("  preview: %s/preview/contact_sheet.png (and each room's)\n", first.dir.c_str());
  std::printf("  use a room with: --set dataset.format=%s --set dataset.root=%s\n",
              to_string(base.format).c_str(), first.dir.c_str());
  return kExitOk;
}

// Renders a room around the camera paths of flags.paths (rpr synth --trajectory).
int run_along_paths(const SynthFlags& flags, const SynthOptions& options,
                    SynthOutputOptions output) {
  const SynthPaths paths = read_synth_paths(flags.paths, options.format);
  for (const std::string& warning : paths.warnings) spdlog::warn("{}", warning);
  output.config_yaml += str_cat(
      "# rendered around the camera paths of ", paths.train_source, " and ", paths.test_source,
      " (rpr synth --trajectory, --trajectory-step ", flags.paths.step, ")\n");
  const Camera camera = options.camera();
  const int total = paths.train_frames() + paths.test_frames();
  spdlog::info("rendering {} frames of {} sequences around {} at {}x{} (seed {}, {} layout){}",
               total, paths.sequences.size(), flags.paths.path, camera.width, camera.height,
               options.seed, to_string(options.format), flags.preview ? ", previews only" : "");
  Progress progress("rendering", static_cast<uint64_t>(total),
                    !flags.common.quiet && !flags.preview);
  const SynthSummary summary =
      write_synth_scene_along(options, paths, output, [&] { progress.add(1); });
  progress.finish();
  std::printf("synthetic scene around %s written to %s (%s layout)\n", flags.paths.path.c_str(),
              summary.out_dir.c_str(), to_string(options.format).c_str());
  std::printf(
      "  %zu sequences at %dx%d: %d train frames, %d test frames (source names and poses)\n",
      paths.sequences.size(), camera.width, camera.height, summary.train_frames,
      summary.test_frames);
  std::printf("  rendered in %.1f s (%.1f frames/s; scene set-up %.2f s)\n", summary.render_seconds,
              summary.frames_per_second(), summary.scene_seconds);
  std::printf("  preview: %s\n           %s\n", summary.contact_sheet.c_str(),
              summary.trajectory_plot.c_str());
  std::printf("  use it with: --set dataset.format=%s --set dataset.root=%s\n",
              to_string(options.format).c_str(), summary.out_dir.c_str());
  return kExitOk;
}

int run_synth(const SynthFlags& flags) {
  setup_logging(flags.common);
  if (flags.rooms_given && flags.rooms < 1)
    throw ConfigError(str_cat("--rooms must be >= 1 (got ", flags.rooms, ")"));
  if (flags.rooms_given && flags.preview)
    throw ConfigError("--preview renders one scene; it cannot be combined with --rooms");
  const bool along_paths = !flags.paths.path.empty();
  if (flags.rooms_given && along_paths)
    throw ConfigError("--trajectory renders one scene; it cannot be combined with --rooms");
  if (!along_paths && (!flags.paths.test_path.empty() || flags.paths.step != 1))
    throw ConfigError("--trajectory-test and --trajectory-step need --trajectory");
  Config config = Config::load(flags.common.config_path, flags.common.overrides);
  SynthOptions options = read_synth_options(config);
  if (flags.threads >= 0) options.threads = flags.threads;
  config.check_keys();

  SynthOutputOptions output;
  output.out_dir = flags.out_dir;
  output.force = flags.force;
  output.preview_only = flags.preview;
  output.config_yaml = config.resolved_yaml();
  const OutputLock lock = lock_output_beside(flags.out_dir, "rpr synth");
  if (flags.rooms_given) return run_corpus(flags, options);
  check_synth_output_dir(output);  // fail before any work
  if (along_paths) return run_along_paths(flags, options, output);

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
  app.footer(config_help_footer("synth"));
  app.add_option("-o,--out", flags.out_dir, "Scene directory to create")->capture_default_str();
  app.add_flag("--force", flags.force,
               "Replace an existing scene written by rpr synth (with --rooms: rooms made with "
               "other settings)");
  CLI::Option* rooms = app.add_option(
      "--rooms", flags.rooms,
      "Render a corpus of N rooms (seeds seed .. seed+N-1) into OUT/room_<seed>/ with an index "
      "OUT/corpus.json; each room draws its own size, furniture, decoration, lighting and camera "
      "motion. Resumable: complete rooms are kept");
  app.add_flag(
      "--preview", flags.preview,
      "Write only synth.yaml and the previews (contact sheet of 16 frames, trajectory plot)");
  app.add_option("--trajectory", flags.paths.path,
                 "Render a room around given camera poses instead of the generator's paths: a "
                 "7-Scenes scene directory or split file, a Cambridge scene directory or "
                 "dataset_train/test.txt, or a pose list / rpr pose file of the train split "
                 "(name qw qx qy qz tx ty tz, world-to-camera). The scene keeps the source's "
                 "splits, frame names and poses; the room fits the poses' extent");
  app.add_option("--trajectory-test", flags.paths.test_path,
                 "With a pose list: the test split's list (default: its name with train -> test)");
  app.add_option("--trajectory-step", flags.paths.step,
                 "With --trajectory: keep every Nth frame (frame index a multiple of N)")
      ->capture_default_str();
  app.add_option("-j,--threads", flags.threads,
                 "Rendering threads (0 = all cores; config threads)");
  return parse_and_run(app, argc, argv, [&] {
    flags.rooms_given = rooms->count() > 0;
    return run_synth(flags);
  });
}

}  // namespace rpr
