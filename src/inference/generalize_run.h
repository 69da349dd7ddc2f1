#pragma once
// rpr generalize's pipeline (SPEC sections 1 and 6): cross-scene generalization. Models trained
// on one scene or several (rows; trained here with rpr train's settings, or given as
// checkpoints) are evaluated on the test x train pairs of every scene (columns), as scene x
// scene tables, and the descriptor cosine similarity between the scenes' images is tabulated.
// The command (app/generalize_command.cpp) reads the configuration into a GeneralizePlan, calls
// run_generalization and prints.
//
// Output directory: scenes/<synth_sN>/ (rendered synthetic scenes, reused when their synth.yaml
// matches), train_<row>/ (a row's training run, train/trainer.h), cells/<row>_on_<scene>/ (each
// cell's eval report and predictions.npy), and the generalization report
// (eval/generalize_report.h).
//
// Row models: a finished run of the same configuration in train_<row>/ is reused; an interrupted
// one (same configuration hash, epochs left) is resumed; a run of another configuration, or a
// checkpoint this rpr cannot read, is replaced by a fresh training (train/run_status.h).

#include <optional>
#include <string>
#include <vector>

#include "data/dataset.h"
#include "data/pair_mining.h"
#include "eval/eval_options.h"
#include "eval/generalize.h"
#include "report/report_writer.h"
#include "synth/synth.h"
#include "train/train_config.h"

namespace rpr {

// Everything rpr generalize reads before it starts: the options, the scenes and the rows.
struct GeneralizePlan {
  GeneralizeOptions options;
  EvalRunOptions eval;
  TrainConfig settings;                  // rpr train's settings, the dataset aside
  std::vector<DatasetOptions> datasets;  // the real scenes (the synthetic ones are added by
                                         // run_generalization)
  std::vector<int> seeds;                // synthetic scenes
  SynthOptions synth;
  std::vector<std::string> synth_yamls;  // per seed: the synth.yaml its scene is made with
  std::optional<OverlapOptions> cambridge_overlap;  // the overlap settings of Cambridge scenes
                                                    // (set when a real scene is one)
  std::string scene_dir;
  std::vector<std::string> names;  // every scene: the real ones, then synth_s<seed>
  std::vector<std::string> rows;   // the models: a scene's name (one_scene) or all_but_<...>
  std::vector<std::vector<std::string>> row_scenes;  // the scenes each row's model trains on
  std::string config_yaml;                           // the resolved configuration
};

struct GeneralizeRows {
  std::vector<std::string> rows;
  std::vector<std::vector<std::string>> row_scenes;
};

// The rows of generalize.mode over the scenes `names`: one_scene (generalize.train_scenes, else
// the scenes listed in `scenes_with_checkpoint`, else the first scene unless `has_models`),
// leave_one_out (all_but_<scene> per scene) or train_on_all_but (one row, all_but_<held out>).
// Throws ConfigError naming the key for an unknown scene or a mode that leaves nothing to train.
GeneralizeRows plan_generalize_rows(const std::vector<std::string>& names,
                                    const GeneralizeOptions& options,
                                    const std::vector<std::string>& scenes_with_checkpoint,
                                    bool has_models);

// Appends the rows of generalize.models (trained elsewhere, on none of the scenes) and checks
// that every row has a checkpoint or may be trained (ConfigError naming the row otherwise).
void add_model_rows(GeneralizePlan* plan);

struct GeneralizeRunOptions {
  std::string out_dir;             // the output directory (locked and created by the caller)
  std::string config_path;         // named in the reports
  bool progress = true;            // progress bars
  bool model_from_config = false;  // the config has a model section: checkpoints must match it
};

struct GeneralizeOutput {
  GeneralizeResult result;
  ReportFiles files;  // the generalization report
};

// Renders (or reuses) the synthetic scenes, mines each scene's pairs and fits its naive model,
// trains (or reuses) the row models, evaluates every row on every scene, tabulates the
// descriptor similarity and writes the report into run.out_dir.
GeneralizeOutput run_generalization(GeneralizePlan& plan, const GeneralizeRunOptions& run);

}  // namespace rpr
