// rpr generalize: cross-scene generalization. Models trained on one scene (rows; trained here
// with rpr train's settings, or given as generalize.checkpoints) are evaluated on the test x
// train pairs of every scene (columns), as scene x scene tables, and the descriptor cosine
// similarity between the scenes' images is tabulated. Several synthetic scenes (rpr synth with
// different seeds) by default; real scenes when configured.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <set>
#include <sstream>

#include "app/cli.h"
#include "app/command_keys.h"
#include "app/commands.h"
#include "config/config.h"
#include "config/options_io.h"
#include "config/train_options_io.h"
#include "eval/generalize_report.h"
#include "inference/generalize_run.h"
#include "util/error.h"
#include "util/files.h"
#include "util/text.h"

namespace rpr {

namespace {

struct GeneralizeFlags {
  CommonFlags common;
  std::string out_dir = "runs/generalize";
  bool no_plots = false;
};

// The synth section as its own YAML file (synth.yaml of the scene), so that a scene made with
// other settings is rendered again rather than reused.
std::string synth_yaml(const Config& config, int seed) {
  std::ostringstream out;
  out << "# made by rpr generalize\nseed: " << seed << "\nsynth:\n";
  constexpr std::string_view kSynthPrefix = "synth.";
  for (const auto& [key, value] : config.resolved_values()) {
    if (starts_with(key, kSynthPrefix)) {
      out << "  " << key.substr(kSynthPrefix.size()) << ": " << value << "\n";
    }
  }
  return out.str();
}

// The scenes of the plan: the dataset section, generalize.scenes, then the synthetic ones
// (plan.datasets, plan.seeds and every scene's name in plan.names).
void plan_scenes(Config& config, const GeneralizeFlags& flags, GeneralizePlan* plan) {
  const GeneralizeOptions& options = plan->options;
  std::vector<DatasetOptions>& datasets = plan->datasets;
  if (config.has("dataset")) datasets.push_back(read_dataset_options(config));
  for (const std::string& root : options.scene_roots) {
    DatasetOptions d;
    d.format = DatasetFormat::kSevenScenes;
    d.root = root;
    d.check();
    datasets.push_back(d);
  }
  int synthetic = options.synthetic_scenes;
  if (synthetic < 0) {
    synthetic = !options.synth_seeds.empty() ? static_cast<int>(options.synth_seeds.size())
                : datasets.empty()           ? 3
                                             : 0;
  }
  std::vector<int>& seeds = plan->seeds;
  seeds = options.synth_seeds;
  for (int i = static_cast<int>(seeds.size()); i < synthetic; ++i) seeds.push_back(i + 1);
  seeds.resize(synthetic);
  plan->synth = read_synth_options(config);
  plan->scene_dir =
      options.scene_dir.empty() ? join_path(flags.out_dir, "scenes") : options.scene_dir;
  std::vector<std::string>& names = plan->names;
  for (const DatasetOptions& d : datasets) names.push_back(d.scene_name());
  for (int seed : seeds) names.push_back(str_cat("synth_s", seed));
  if (names.empty())
    throw ConfigError(
        "generalize: no scene (set generalize.scenes, dataset.root or "
        "generalize.synthetic_scenes)");
  if (std::set<std::string>(names.begin(), names.end()).size() != names.size()) {
    throw ConfigError(
        "generalize: two scenes have the same name (dataset.name / directory names must differ)");
  }
}

// The rows of the plan (inference/generalize_run.h), with the checkpoints the config gives.
void plan_rows(Config& config, GeneralizePlan* plan) {
  std::vector<std::string> with_checkpoint;
  for (const std::string& name : plan->names) {
    if (config.has("generalize.checkpoints." + name)) with_checkpoint.push_back(name);
  }
  GeneralizeRows rows = plan_generalize_rows(plan->names, plan->options, with_checkpoint,
                                             config.has("generalize.models"));
  plan->rows = std::move(rows.rows);
  plan->row_scenes = std::move(rows.row_scenes);
  std::vector<std::string> checkpoint_names = plan->names;
  checkpoint_names.insert(checkpoint_names.end(), plan->rows.begin(), plan->rows.end());
  read_generalize_checkpoints(config, checkpoint_names, &plan->options);
  add_model_rows(plan);
}

GeneralizePlan read_plan(Config& config, const GeneralizeFlags& flags) {
  GeneralizePlan plan;
  plan.options = read_generalize_options(config);
  plan.eval = read_eval_run_options(config);
  if (flags.no_plots) plan.eval.plots = false;
  // rpr train's settings, the dataset aside (the scenes replace it).
  plan.settings = read_train_settings(config, DatasetFormat::kSevenScenes);
  if (!plan.settings.pairs_file.empty()) {
    throw ConfigError(
        "train.pairs: rpr generalize mines each scene's own training pairs; remove the key");
  }
  plan_scenes(config, flags, &plan);
  plan_rows(config, &plan);
  GeneralizeResult check;
  check.sweep = plan.eval.eval.sweep;
  check.threshold = plan.options.threshold;
  check.threshold_index();  // fails early when the threshold is not in the sweep
  config.check_keys();
  plan.config_yaml = config.resolved_yaml();
  return plan;
}

// What the pipeline takes from the configuration besides the plan: each synthetic scene's
// synth.yaml and the Cambridge overlap settings (read after the resolved config.yaml is made, as
// they were when the pipeline read them itself).
void read_scene_settings(Config& config, GeneralizePlan* plan) {
  for (int seed : plan->seeds) plan->synth_yamls.push_back(synth_yaml(config, seed));
  for (const DatasetOptions& d : plan->datasets) {
    if (d.format == DatasetFormat::kCambridge) {
      plan->cambridge_overlap = read_overlap_options(config, DatasetFormat::kCambridge);
      break;
    }
  }
}

int run_generalize(const GeneralizeFlags& flags) {
  setup_logging(flags.common);
  Config config = Config::load(flags.common.config_path, flags.common.overrides);
  GeneralizePlan plan = read_plan(config, flags);
  read_scene_settings(config, &plan);
  const OutputLock lock = lock_output_dir(flags.out_dir, "rpr generalize");
  ensure_directory(flags.out_dir);
  write_text_atomic(join_path(flags.out_dir, "config.yaml"), plan.config_yaml);
  GeneralizeRunOptions run;
  run.out_dir = flags.out_dir;
  run.config_path = flags.common.config_path;
  run.progress = !flags.common.quiet;
  run.model_from_config = config.has("model");
  const GeneralizeOutput output = run_generalization(plan, run);
  std::printf("%s\ngeneralization written to %s\n  report: %s\n",
              generalize_markdown(output.result).c_str(), flags.out_dir.c_str(),
              output.files.markdown.c_str());
  return kExitOk;
}

}  // namespace

int generalize_main(int argc, char** argv) {
  CLI::App app(
      "Cross-scene generalization: train on one scene (or take generalize.checkpoints), "
      "evaluate on every scene, as scene x scene tables, plus the descriptor cosine "
      "similarity between scenes. Several synthetic scenes by default.",
      "rpr generalize");
  GeneralizeFlags flags;
  add_common_flags(app, &flags.common);
  app.footer(config_help_footer("generalize"));
  app.add_option("-o,--out", flags.out_dir, "Output directory")->capture_default_str();
  app.add_flag("--no-plots", flags.no_plots, "Skip the figures (config report.plots)");
  return parse_and_run(app, argc, argv, [&] { return run_generalize(flags); });
}

}  // namespace rpr
