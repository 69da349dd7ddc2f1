#include "config/train_options_io.h"

#include <array>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "config/options_io.h"
#include "synth/synth_corpus.h"
#include "util/error.h"

namespace rpr {
namespace {

// Two integers [rows, cols] of the model section's key `name`.
std::array<int, 2> grid_of(const std::vector<double>& grid, const char* name) {
  if (grid.size() != 2 || grid[0] != std::floor(grid[0]) || grid[1] != std::floor(grid[1]) ||
      std::abs(grid[0]) > 1e9 || std::abs(grid[1]) > 1e9) {
    throw ConfigError(str_cat(name, ": expected two integers [rows, cols]"));
  }
  return {static_cast<int>(grid[0]), static_cast<int>(grid[1])};
}

}  // namespace

ModelOptions read_model_options(Config& config) {
  ModelOptions options;
  std::string type = to_string(options.type);
  config.read("model.type", &type);
  RprModelOptions& s = options.siamese;
  config.read("model.backbone.depth", &s.backbone.depth);
  config.read("model.backbone.width", &s.backbone.width);
  std::string stem = to_string(s.backbone.stem);
  config.read("model.backbone.stem", &stem);
  config.read("model.descriptor_dim", &s.descriptor_dim);
  std::vector<double> hidden(s.decoder_hidden.begin(), s.decoder_hidden.end());
  config.read("model.decoder_hidden", &hidden);
  std::vector<double> grid(s.pool_grid.begin(), s.pool_grid.end());
  config.read("model.pool_grid", &grid);
  std::string decoder_input = to_string(s.decoder_input);
  config.read("model.decoder_input", &decoder_input);
  config.read("model.correlation_dim", &s.correlation_dim);
  config.read("model.correlation_stage", &s.correlation_stage);
  config.read("model.correlation_context", &s.correlation_context);
  std::vector<double> correlation_grid(s.correlation_grid.begin(), s.correlation_grid.end());
  config.read("model.correlation_grid", &correlation_grid);
  config.read("model.pretrained", &options.pretrained);
  check_section("model", [&] {
    options.type = parse_model_type(type);
    s.backbone.stem = parse_stem_type(stem);
    s.decoder_input = parse_decoder_input(decoder_input);
    s.pool_grid = grid_of(grid, "pool_grid");
    s.correlation_grid = grid_of(correlation_grid, "correlation_grid");
    s.decoder_hidden.clear();
    for (double width : hidden) {
      if (width != std::floor(width) || std::abs(width) > 1e9) {
        throw ConfigError(str_cat("decoder_hidden: expected a list of integers, got ", width));
      }
      s.decoder_hidden.push_back(static_cast<int>(width));
    }
    options.check();
  });
  return options;
}

LossOptions read_loss_options(Config& config) {
  LossOptions options;
  std::string form = to_string(options.form);
  config.read("loss.form", &form);
  config.read("loss.init_alpha", &options.init_alpha);
  config.read("loss.init_beta", &options.init_beta);
  check_section("loss", [&] {
    options.form = parse_loss_form(form);
    options.check();
  });
  return options;
}

TrainOptions read_train_options(Config& config) {
  TrainOptions options;
  int seed = static_cast<int>(options.seed);
  config.read("seed", &seed);
  if (seed < 0) throw ConfigError(str_cat("seed must be >= 0 (got ", seed, ")"));
  options.seed = static_cast<uint64_t>(seed);
  options.threads = read_threads(config, options.threads);
  config.read("train.blas_threads", &options.blas_threads);
  config.read("train.epochs", &options.epochs);
  config.read("train.steps_per_epoch", &options.steps_per_epoch);
  config.read("train.lr", &options.lr);
  config.read("train.weight_decay", &options.weight_decay);
  config.read("train.adam_beta1", &options.adam_beta1);
  config.read("train.adam_beta2", &options.adam_beta2);
  std::string schedule = to_string(options.schedule);
  config.read("train.schedule", &schedule);
  config.read("train.warmup_steps", &options.warmup_steps);
  config.read("train.step_epochs", &options.step_epochs);
  config.read("train.step_gamma", &options.step_gamma);
  config.read("train.min_lr_factor", &options.min_lr_factor);
  config.read("train.deterministic", &options.deterministic);
  config.read("train.freeze_batchnorm", &options.freeze_batchnorm);
  std::string channels_last = to_string(options.channels_last);
  config.read("train.channels_last", &channels_last);
  std::string precision = to_string(options.precision);
  config.read("train.precision", &precision);
  config.read("train.init_from_naive", &options.init_from_naive);
  config.read("train.checkpoint_every_steps", &options.checkpoint_every_steps);
  config.read("train.checkpoint_every_epochs", &options.checkpoint_every_epochs);
  config.read("train.keep_epoch_checkpoints", &options.keep_epoch_checkpoints);
  config.read("train.log_every", &options.log_every);
  check_section("train", [&] {
    options.schedule = parse_lr_schedule(schedule);
    options.precision = parse_train_precision(precision);
    options.channels_last = parse_channels_last(channels_last);
    options.check();
  });
  return options;
}

ValidationOptions read_validation_options(Config& config) {
  ValidationOptions options;
  std::string mode = to_string(options.mode);
  config.read("validation.mode", &mode);
  config.read("validation.sequences", &options.sequences);
  config.read("validation.holdout", &options.holdout);
  config.read("validation.fraction", &options.fraction);
  config.read("validation.max_pairs", &options.max_pairs);
  config.read("validation.every_epochs", &options.every_epochs);
  check_section("validation", [&] {
    options.mode = parse_validation_mode(mode);
    options.check();
  });
  return options;
}

PairSelectionOptions read_pair_selection_options(Config& config) {
  PairSelectionOptions options;
  config.read("train.min_overlap", &options.min_overlap);
  config.read("train.max_overlap", &options.max_overlap);
  config.read("train.max_pairs", &options.max_pairs);
  std::string weighting = to_string(options.scene_weighting);
  config.read("train.scene_weighting", &weighting);
  check_section("train", [&] {
    options.scene_weighting = parse_scene_weighting(weighting);
    options.check();
  });
  return options;
}

namespace {

// One scene of a datasets list and the element that gave it (its overlap section applies).
struct ListedScene {
  std::string section;  // "datasets.<i>"
  DatasetOptions dataset;
};

// The scenes of the element `section` of datasets: the element itself, or with a corpus key
// every room of that corpus (read_synth_corpus checks the directory), 7-Scenes layout each,
// named room_<seed>.
std::vector<ListedScene> read_listed_scenes(Config& config, const std::string& section) {
  std::string corpus;
  config.read(section + ".corpus", &corpus);
  if (corpus.empty()) return {{section, read_dataset_options(config, section)}};
  for (const std::string& key : config.children(section)) {
    if (key != "corpus" && key != "overlap") {
      throw ConfigError(str_cat(section,
                                ": a corpus element takes only corpus and overlap (its "
                                "rooms are 7-Scenes-layout scenes); remove '",
                                key, "'"));
    }
  }
  std::vector<ListedScene> scenes;
  for (const SynthCorpusRoom& room : read_synth_corpus(corpus).rooms) {
    DatasetOptions dataset;
    dataset.format = DatasetFormat::kSevenScenes;
    dataset.root = room.dir;
    dataset.name = room.name;
    scenes.push_back({section, dataset});
  }
  return scenes;
}

}  // namespace

TrainConfig read_train_config(Config& config, bool dataset_overrides_list) {
  const size_t listed = config.list_size("datasets");
  const bool single = listed == 0 || (dataset_overrides_list && config.has("dataset"));
  if (!single && config.has("dataset")) {
    throw ConfigError(
        "dataset and datasets are both set: give one scene under dataset or several under "
        "datasets");
  }
  if (single) {
    if (config.has("dataset.corpus")) {
      throw ConfigError(
          "dataset.corpus: a corpus is several scenes; list it under datasets "
          "(datasets: [{corpus: DIR}])");
    }
    const DatasetOptions dataset = read_dataset_options(config, "dataset");
    TrainConfig out = read_train_settings(config, dataset.format);
    out.dataset = dataset;
    out.scenes.push_back({dataset, out.mining});
    return out;
  }
  std::vector<ListedScene> scenes;
  for (size_t i = 0; i < listed; ++i) {
    for (ListedScene& scene : read_listed_scenes(config, str_cat("datasets.", i))) {
      scenes.push_back(std::move(scene));
    }
  }
  TrainConfig out = read_train_settings(config, scenes.front().dataset.format);
  out.dataset = scenes.front().dataset;
  if (!out.pairs_file.empty()) {
    throw ConfigError(
        "train.pairs: a pair file holds one scene's pairs; with datasets each "
        "scene's pairs are mined (remove train.pairs)");
  }
  for (size_t i = 0; i < scenes.size(); ++i) {
    SceneSetup scene;
    scene.dataset = scenes[i].dataset;
    // The top-level overlap section over the scene format's defaults, then the element's own.
    scene.mining = out.mining;
    scene.mining.overlap = default_overlap_options(scene.dataset.format);
    read_overlap_section(config, "overlap", &scene.mining);
    read_overlap_section(config, scenes[i].section + ".overlap", &scene.mining);
    for (size_t j = 0; j < i; ++j) {
      if (out.scenes[j].dataset.scene_name() == scene.dataset.scene_name()) {
        throw ConfigError(str_cat(scenes[i].section, ": scene name '", scene.dataset.scene_name(),
                                  "' is also ", scenes[j].section,
                                  "'s (set datasets.<i>.name to tell them apart)"));
      }
    }
    out.scenes.push_back(scene);
  }
  out.mining = out.scenes.front().mining;
  return out;
}

TrainConfig read_train_settings(Config& config, DatasetFormat format) {
  TrainConfig out;
  out.dataset.format = format;
  const bool explicit_min = config.has("pairs.min_score");
  const bool explicit_max = config.has("pairs.max_score");
  out.mining = read_pair_mining_options(config, format);
  config.read("train.pairs", &out.pairs_file);
  out.selection = read_pair_selection_options(config);
  if (!explicit_min) out.mining.min_score = out.selection.min_overlap;
  if (!explicit_max) out.mining.max_score = out.selection.max_overlap;
  out.validation = read_validation_options(config);
  out.train_images =
      read_image_transform_options(config, "images.train", ImageTransformOptions::train());
  out.validation_images =
      read_image_transform_options(config, "images.eval", ImageTransformOptions::eval());
  read_loader_options(config, &out.loader, &out.samples);
  out.model = read_model_options(config);
  out.loss = read_loss_options(config);
  out.train = read_train_options(config);
  config.read("distributed.timeout_s", &out.distributed_timeout_s);
  if (!(out.distributed_timeout_s > 0)) {
    throw ConfigError(
        str_cat("distributed.timeout_s must be > 0 (got ", out.distributed_timeout_s, ")"));
  }
  return out;
}

}  // namespace rpr
