#include "inference/generalize_run.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <filesystem>
#include <set>
#include <stdexcept>

#include "data/pair_mining.h"
#include "eval/eval_report.h"
#include "eval/generalize_report.h"
#include "eval/predictions.h"
#include "inference/driver_support.h"
#include "synth/synth.h"
#include "train/run_status.h"
#include "train/train_setup.h"  // make_train_job
#include "train/trainer.h"
#include "util/error.h"
#include "util/files.h"
#include "util/progress.h"

namespace rpr {

namespace {

struct Scene {
  std::string name;
  DatasetOptions dataset;
  SplitFrames train;
  SplitFrames test;
  PairSet test_pairs;             // test x train, overlap >= the lowest threshold
  TrainValidationPairs training;  // train x train, as rpr train divides them
  Model naive;                    // fit on training.train
};

// Renders the synthetic scene `dir` (or reuses it when made with the same settings).
void make_synthetic_scene(const SynthOptions& base, int seed, const std::string& yaml,
                          const std::string& dir, bool progress) {
  const std::string marker = join_path(dir, "synth.yaml");
  if (is_file(marker) && read_file(marker) == yaml) {
    spdlog::info("reusing synthetic scene {} (seed {})", dir, seed);
    return;
  }
  SynthOptions options = base;
  options.seed = static_cast<uint64_t>(seed);
  SynthOutputOptions output;
  output.out_dir = dir;
  output.force = true;
  output.config_yaml = yaml;
  Progress bar(str_cat("rendering scene seed ", seed),
               static_cast<uint64_t>(options.sequences) * options.frames_per_sequence, progress);
  write_synth_scene(options, output, [&] { bar.add(1); });
  bar.finish();
}

// The model of a row, trained on one scene or on several (leave_one_out, train_on_all_but:
// their training pairs combined as rpr train combines a datasets list). A finished run of the
// same configuration in run_dir is reused, an interrupted one resumed; a run of another
// configuration (or an unreadable checkpoint) is replaced by a fresh one.
std::string train_row_model(const TrainConfig& s, const std::vector<const Scene*>& trained,
                            const std::string& run_dir, const std::string& config_yaml,
                            bool progress) {
  std::string names;
  for (const Scene* scene : trained) names += (names.empty() ? "'" : "', '") + scene->name;
  names += "'";
  std::vector<ScenePairs> pairs;
  pairs.reserve(trained.size());
  for (const Scene* scene : trained) {
    pairs.push_back({scene->name, scene->train.frames, scene->training});
  }
  const CombinedScenes combined = combine_scenes(pairs, s.selection, s.train.seed);
  const bool one = trained.size() == 1;
  TrainJob job = make_train_job(
      s, combined.split, combined.frames, run_dir,
      config_yaml + "# generalize: trained on " + (one ? trained.front()->dataset.root : names) +
          "\n",
      one ? trained.front()->name + " train x train pairs" : "train x train pairs of " + names);
  if (!one) job.scenes = combined.scenes;
  job.own_train_pairs = combined.own_train_pairs;
  TrainControl control;
  control.progress = progress;
  const RunStatus status = run_status(run_dir, job.config_yaml, s.train.epochs);
  switch (status.state) {
    case RunState::kFinished: {
      spdlog::info("reusing the model trained on {} in {} (delete it to train again)", names,
                   run_dir);
      const std::string best = join_path(run_dir, kBestCheckpointFile);
      return is_file(best) ? best : join_path(run_dir, kLastCheckpointFile);
    }
    case RunState::kUnfinished:
      spdlog::info("resuming the interrupted training on {} in {} at step {} (epoch {} of {})",
                   names, run_dir, status.step, status.epoch + 1, s.train.epochs);
      control.resume = true;
      break;
    case RunState::kOtherConfig:
    case RunState::kUnreadable: {
      spdlog::warn("{}: {}; training the model on {} again", run_dir, status.detail, names);
      std::error_code error;
      std::filesystem::remove_all(join_path(run_dir, "checkpoints"), error);
      if (error) {
        throw InputError(
            str_cat(run_dir, "/checkpoints: cannot remove the stale run (", error.message(), ")"));
      }
      break;
    }
    case RunState::kEmpty:
      break;
  }
  spdlog::info("training on {}: {} training pairs, {} validation pairs, {} epochs", names,
               job.train_pairs->size(), job.validation_pairs ? job.validation_pairs->size() : 0,
               s.train.epochs);
  const TrainSummary summary = train(job, control);
  return summary.best_checkpoint.empty() ? summary.last_checkpoint : summary.best_checkpoint;
}

// Renders (or reuses) the synthetic scenes, then per scene: splits, test x train pairs,
// training pairs and the naive model.
std::vector<Scene> make_scenes(GeneralizePlan& plan, bool progress) {
  const TrainConfig& settings = plan.settings;
  const EvalRunOptions& eval = plan.eval;
  std::vector<DatasetOptions>& datasets = plan.datasets;
  const std::vector<std::string>& names = plan.names;
  const size_t real_scenes = datasets.size();
  for (size_t i = 0; i < plan.seeds.size(); ++i) {
    const std::string& name = names[real_scenes + i];
    const std::string dir = join_path(plan.scene_dir, name);
    make_synthetic_scene(plan.synth, plan.seeds[i], plan.synth_yamls[i], dir, progress);
    DatasetOptions d;
    d.format = DatasetFormat::kSevenScenes;
    d.root = dir;
    d.name = name;
    datasets.push_back(d);
  }

  // Per scene: splits, test x train pairs, training pairs and the naive model.
  std::vector<Scene> scenes(datasets.size());
  for (size_t i = 0; i < datasets.size(); ++i) {
    Scene& s = scenes[i];
    s.name = names[i];
    s.dataset = datasets[i];
    s.train = read_split(s.dataset, "train");
    log_split_warnings(s.train);
    s.test = read_split(s.dataset, "test");
    log_split_warnings(s.test);
    PairMiningOptions mining = settings.mining;
    if (s.dataset.format == DatasetFormat::kCambridge) {
      if (!plan.cambridge_overlap) {
        throw std::logic_error(
            "GeneralizePlan::cambridge_overlap is not set for a Cambridge scene");
      }
      mining.overlap = *plan.cambridge_overlap;
    }
    PairMiningStats stats;
    std::vector<PairRecord> records =
        mine_pairs(s.train.frames, s.train.frames, true, mining, &stats);
    PairSet train_pairs =
        make_pair_set(s.dataset, s.train, s.train, mining, std::move(records), stats);
    if (train_pairs.pairs.empty()) {
      throw InputError(str_cat("scene '", s.name, "': no train x train pair has overlap in [",
                               mining.min_score, ", ", mining.max_score, "]"));
    }
    s.training = split_train_validation(train_pairs, s.train.frames, settings.selection,
                                        settings.validation, settings.train.seed, s.name);
    s.naive = fit_naive_model(s.training.train);
    PairMiningOptions test_mining = mining;
    test_mining.min_score = eval.eval.sweep.thresholds.front();
    test_mining.max_score = 1.0;
    records = mine_pairs(s.train.frames, s.test.frames, false, test_mining, &stats);
    s.test_pairs =
        make_pair_set(s.dataset, s.train, s.test, test_mining, std::move(records), stats);
    spdlog::info("scene '{}': {} train / {} test frames, {} training pairs, {} test x train pairs",
                 s.name, s.train.frames.size(), s.test.frames.size(), s.training.train.pairs.size(),
                 s.test_pairs.pairs.size());
  }
  return scenes;
}

// The model of each row: the given checkpoint, or trained on the row's scene.
void train_rows(const GeneralizePlan& plan, const std::vector<Scene>& scenes,
                const std::string& out_dir, bool progress, GeneralizeResult* result) {
  const auto scene_index = [&](const std::string& name) {
    return static_cast<size_t>(std::find(plan.names.begin(), plan.names.end(), name) -
                               plan.names.begin());
  };
  for (size_t r = 0; r < plan.rows.size(); ++r) {
    const std::string& row = plan.rows[r];
    std::string checkpoint;
    if (plan.options.checkpoints.count(row)) {
      checkpoint = plan.options.checkpoints.at(row);
    } else {
      std::vector<const Scene*> trained;
      for (const std::string& name : plan.row_scenes[r]) {
        trained.push_back(&scenes[scene_index(name)]);
      }
      checkpoint = train_row_model(plan.settings, trained, join_path(out_dir, "train_" + row),
                                   plan.config_yaml, progress);
    }
    result->trained.push_back(row);
    result->checkpoints.push_back(checkpoint);
  }
  result->scenes = plan.names;
}

// Every row's model on every scene (a cell each, with its own eval report under cells/).
// Returns the loaded models.
std::vector<Model> evaluate_cells(const GeneralizePlan& plan, std::vector<Scene>& scenes,
                                  const GeneralizeRunOptions& run, GeneralizeResult* result_out) {
  GeneralizeResult& result = *result_out;
  const TrainConfig& settings = plan.settings;
  const EvalRunOptions& eval = plan.eval;
  const std::vector<std::string>& rows = plan.rows;
  const bool progress = run.progress;
  std::vector<Model> models;
  for (size_t r = 0; r < rows.size(); ++r) {
    // A model trained elsewhere (generalize.models) has its own architecture.
    Model model = load_checked_model(result.checkpoints[r],
                                     run.model_from_config && !plan.options.models.count(rows[r]),
                                     settings.model);
    if (!model.siamese) {
      throw InputError(str_cat(result.checkpoints[r],
                               ": a naive checkpoint; generalize needs the "
                               "Siamese model of scene '",
                               rows[r], "'"));
    }
    models.push_back(model);
    std::vector<GeneralizeCell> cells;
    for (Scene& s : scenes) {
      GeneralizeCell cell;
      cell.train_scene = rows[r];
      cell.eval_scene = s.name;
      if (s.test_pairs.pairs.empty()) {
        spdlog::warn("scene '{}' has no test x train pair with overlap >= {}: its column is n/a",
                     s.name, eval.eval.sweep.thresholds.front());
        cell.sweep = sweep_thresholds({}, naive_prediction(s.naive), eval.eval.sweep);
        cells.push_back(cell);
        continue;
      }
      spdlog::info("evaluating the model of '{}' on '{}' ({} pairs)", rows[r], s.name,
                   s.test_pairs.pairs.size());
      const RelativeEvaluation evaluation =
          evaluate_relative(models.back(), s.naive, s.test_pairs, s.train.frames, s.test.frames,
                            settings.validation_images, eval.eval, progress_callbacks(progress));
      cell.sweep = evaluation.sweep;
      const std::string cell_dir =
          join_path(join_path(run.out_dir, "cells"), rows[r] + "_on_" + s.name);
      ensure_directory(cell_dir);
      write_predictions_npy(join_path(cell_dir, "predictions.npy"), evaluation.predictions);
      EvalReportInfo info = eval_report_info(evaluation, models.back(), result.checkpoints[r],
                                             s.test_pairs.pairs.size());
      info.scene = s.name;
      info.config = run.config_path;
      info.naive_source = str_cat("fit on the ", s.training.train.pairs.size(),
                                  " training pairs of '", s.name, "'");
      info.pairs_source = "mined test x train pairs";
      info.plots = eval.plots;
      log_report_warnings(write_eval_report(cell_dir, evaluation.sweep, eval.eval.sweep,
                                            evaluation.predictions, evaluation.naive, info)
                              .warnings);
      cells.push_back(cell);
    }
    result.cells.push_back(cells);
  }

  return models;
}

// The descriptor similarity between the scenes' sampled images (the first row's model).
void scene_similarity(const GeneralizePlan& plan, const std::vector<Scene>& scenes,
                      std::vector<Model>& models, GeneralizeResult* result_out) {
  GeneralizeResult& result = *result_out;
  const TrainConfig& settings = plan.settings;
  const EvalRunOptions& eval = plan.eval;
  const std::vector<std::string>& rows = plan.rows;
  const GeneralizeOptions& options = plan.options;
  result.similarity_model = rows.front();
  result.similarity_samples = static_cast<size_t>(options.similarity_samples);
  std::vector<DescriptorMatrix> descriptors;
  for (const Scene& s : scenes) {
    std::vector<Frame> all = s.train.frames;
    all.insert(all.end(), s.test.frames.begin(), s.test.frames.end());
    std::vector<Frame> with_images;
    for (size_t i = 0; i < all.size(); ++i) {
      if (!all[i].image_path.empty() && is_file(all[i].image_path)) with_images.push_back(all[i]);
    }
    std::vector<Frame> sample;
    for (size_t i : even_sample(with_images.size(), result.similarity_samples))
      sample.push_back(with_images[i]);
    descriptors.push_back(compute_descriptors(models.front(), sample, settings.validation_images,
                                              eval.eval.inference));
  }
  result.similarity.assign(scenes.size(), std::vector<SimilarityStats>(scenes.size()));
  for (size_t a = 0; a < scenes.size(); ++a) {
    for (size_t b = 0; b < scenes.size(); ++b) {
      result.similarity[a][b] = descriptor_similarity(descriptors[a], descriptors[b], a == b);
    }
  }
}

}  // namespace

GeneralizeRows plan_generalize_rows(const std::vector<std::string>& names,
                                    const GeneralizeOptions& options,
                                    const std::vector<std::string>& scenes_with_checkpoint,
                                    bool has_models) {
  GeneralizeRows plan;
  std::string scene_list;
  for (const std::string& n : names) scene_list += (scene_list.empty() ? "" : ", ") + n;
  const auto known = [&](const std::string& key, const std::string& name) {
    if (std::find(names.begin(), names.end(), name) == names.end()) {
      throw ConfigError(
          str_cat("generalize.", key, ": unknown scene '", name, "' (scenes: ", scene_list, ")"));
    }
  };
  std::vector<std::string>& rows = plan.rows;
  std::vector<std::vector<std::string>>& row_scenes = plan.row_scenes;
  const auto all_but = [&](const std::vector<std::string>& left_out) {
    std::vector<std::string> kept;
    std::string label = "all_but";
    for (const std::string& n : names) {
      if (std::find(left_out.begin(), left_out.end(), n) == left_out.end()) kept.push_back(n);
    }
    for (const std::string& n : left_out) label += "_" + n;
    rows.push_back(label);
    row_scenes.push_back(kept);
  };
  if (options.mode == "leave_one_out") {
    if (names.size() < 2) {
      throw ConfigError("generalize.mode leave_one_out needs at least 2 scenes (got " +
                        std::to_string(names.size()) + ")");
    }
    for (const std::string& n : names) all_but({n});
  } else if (options.mode == "train_on_all_but") {
    for (const std::string& n : options.held_out) known("held_out", n);
    if (std::set<std::string>(options.held_out.begin(), options.held_out.end()).size() >=
        names.size()) {
      throw ConfigError("generalize.held_out leaves no scene to train on (scenes: " + scene_list +
                        ")");
    }
    all_but(options.held_out);
  } else {
    rows = options.train_scenes;
    if (rows.empty()) {
      rows = scenes_with_checkpoint;
      if (rows.empty() && !has_models) rows.push_back(names.front());
    }
    for (const std::string& row : rows) {
      known("train_scenes", row);
      row_scenes.push_back({row});
    }
  }
  return plan;
}

void add_model_rows(GeneralizePlan* plan) {
  GeneralizeOptions& options = plan->options;
  // Extra rows: models trained elsewhere, on none of the scenes.
  for (const auto& [name, path] : options.models) {
    plan->rows.push_back(name);
    plan->row_scenes.emplace_back();
    options.checkpoints[name] = path;
  }
  for (const std::string& row : plan->rows) {
    if (!options.checkpoints.count(row) && !options.train) {
      throw ConfigError(str_cat("generalize: no checkpoint for '", row,
                                "' (generalize.checkpoints.", row,
                                ") and generalize.train is false"));
    }
  }
}

GeneralizeOutput run_generalization(GeneralizePlan& plan, const GeneralizeRunOptions& run) {
  std::vector<Scene> scenes = make_scenes(plan, run.progress);
  GeneralizeOutput output;
  GeneralizeResult& result = output.result;
  result.sweep = plan.eval.eval.sweep;
  result.threshold = plan.options.threshold;
  train_rows(plan, scenes, run.out_dir, run.progress, &result);
  std::vector<Model> models = evaluate_cells(plan, scenes, run, &result);
  scene_similarity(plan, scenes, models, &result);
  output.files = write_generalize_report(run.out_dir, result, run.config_path, plan.eval.plots);
  log_report_warnings(output.files.warnings);
  return output;
}

}  // namespace rpr
