#include "data/pair_calibrate.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "data/pair_mining.h"
#include "data/pair_stats.h"
#include "util/error.h"
#include "util/files.h"
#include "util/text.h"

namespace rpr {

namespace {

constexpr std::string_view kTauPrefix = "tau_";

std::vector<double> header_thresholds(const std::vector<std::string_view>& header,
                                      const std::string& where) {
  if (header.size() < 3 || trim(header[0]) != "dataset" || trim(header[1]) != "scene") {
    throw InputError(str_cat(where, ": expected the header 'dataset,scene,tau_<t>,...'"));
  }
  std::vector<double> thresholds;
  for (size_t c = 2; c < header.size(); ++c) {
    const std::string_view name = trim(header[c]);
    double tau = 0.0;
    if (name.substr(0, kTauPrefix.size()) != kTauPrefix ||
        !parse_double(name.substr(kTauPrefix.size()), &tau) || !(tau > 0 && tau <= 1)) {
      throw InputError(str_cat(where, ": column ", c + 1, " '", name,
                               "' is not a threshold column tau_<t> with t in (0, 1]"));
    }
    if (!thresholds.empty() && !(tau > thresholds.back())) {
      throw InputError(str_cat(where, ": threshold columns must increase (", name, " after tau_",
                               thresholds.back(), ")"));
    }
    thresholds.push_back(tau);
  }
  return thresholds;
}

double table_value(std::string_view field, const std::string& where, const std::string& column) {
  field = trim(field);
  if (field.empty()) return std::numeric_limits<double>::quiet_NaN();
  double value = 0.0;
  if (!parse_double(field, &value) || !std::isfinite(value) || !(value > 0)) {
    throw InputError(str_cat(where, ": ", column, " '", field,
                             "' is not a positive diameter in metres (leave it empty for none)"));
  }
  return value;
}

// Every stride-th frame an anchor, stride = ceil(N / max_frames).
size_t subsample_stride(size_t frames, size_t max_frames) {
  if (max_frames == 0 || frames <= max_frames) return 1;
  return (frames + max_frames - 1) / max_frames;
}

}  // namespace

std::vector<std::string> DiameterTable::datasets() const {
  std::vector<std::string> names;
  for (const DiameterTarget& row : rows) {
    if (std::find(names.begin(), names.end(), row.dataset) == names.end()) {
      names.push_back(row.dataset);
    }
  }
  return names;
}

const DiameterTarget* DiameterTable::find(const std::string& scene) const {
  for (const DiameterTarget& row : rows) {
    if (row.scene == scene) return &row;
  }
  return nullptr;
}

DiameterTable read_diameter_table(const std::string& path) {
  if (!is_file(path)) throw InputError(str_cat(path, ": diameter table not found"));
  const std::vector<std::string> lines = read_lines(path);
  DiameterTable table;
  table.source = path;
  size_t first = 0;
  while (first < lines.size() && trim(lines[first]).empty()) ++first;
  if (first == lines.size()) throw InputError(str_cat(path, ": empty diameter table"));
  const std::vector<std::string_view> header = split_char(lines[first], ',');
  table.thresholds = header_thresholds(header, file_line(path, static_cast<long>(first + 1)));
  for (size_t i = first + 1; i < lines.size(); ++i) {
    if (trim(lines[i]).empty()) continue;
    const std::string where = file_line(path, static_cast<long>(i + 1));
    const std::vector<std::string_view> fields = split_char(lines[i], ',');
    if (fields.size() != header.size()) {
      throw InputError(str_cat(where, ": expected ", header.size(), " fields as the header, found ",
                               fields.size()));
    }
    DiameterTarget row;
    row.dataset = std::string(trim(fields[0]));
    row.scene = std::string(trim(fields[1]));
    row.line = static_cast<int>(i + 1);
    if (row.dataset != "7scenes" && row.dataset != "cambridge") {
      throw InputError(
          str_cat(where, ": dataset '", row.dataset, "' is not one of 7scenes, cambridge"));
    }
    if (row.scene.empty()) throw InputError(str_cat(where, ": empty scene name"));
    if (const DiameterTarget* earlier = table.find(row.scene)) {
      throw InputError(str_cat(where, ": scene '", row.scene, "' is given twice (also line ",
                               earlier->line, ")"));
    }
    for (size_t c = 2; c < fields.size(); ++c) {
      row.diameters.push_back(table_value(fields[c], where, std::string(trim(header[c]))));
    }
    table.rows.push_back(std::move(row));
  }
  if (table.rows.empty()) throw InputError(str_cat(path, ": no scene rows below the header"));
  return table;
}

DatasetFormat calibration_format(const std::string& dataset) {
  return dataset == "cambridge" ? DatasetFormat::kCambridge : DatasetFormat::kPoseList;
}

DatasetOptions calibration_dataset(const std::string& root, const std::string& dataset,
                                   const std::string& scene) {
  DatasetOptions options;
  options.format = calibration_format(dataset);
  options.name = scene;
  if (options.format == DatasetFormat::kCambridge) {
    options.root = join_path(join_path(root, "cambridge"), scene);
  } else {
    options.root = join_path(join_path(join_path(root, "7scenes"), scene), "pgt_dslam");
    options.train_file = scene + "_train.txt";
    options.test_file = scene + "_test.txt";
  }
  return options;
}

void CalibrationOptions::check() const {
  if (root.empty()) throw ConfigError("root must name the pose data directory (got '')");
  if (max_frames < 0) {
    throw ConfigError(str_cat("max_frames must be >= 0 (0: all frames) (got ", max_frames, ")"));
  }
  if (threads < 0) throw ConfigError(str_cat("threads must be >= 0 (got ", threads, ")"));
}

std::vector<CalibrationScene> load_calibration_scenes(const DiameterTable& table,
                                                      const CalibrationOptions& options) {
  options.check();
  const std::string& root = options.root;
  const size_t max_frames = static_cast<size_t>(options.max_frames);
  std::vector<CalibrationScene> scenes;
  for (const DiameterTarget& row : table.rows) {
    const DatasetOptions dataset = calibration_dataset(root, row.dataset, row.scene);
    const std::string file = join_path(dataset.root, dataset.split_file("train"));
    if (!is_file(file)) {
      throw InputError(str_cat(table.source, ":", row.line, ": scene '", row.scene, "' (",
                               row.dataset, ") is not in the pose data: ", file,
                               " not found (pairs.calibrate.root is ", root, ")"));
    }
    CalibrationScene scene;
    scene.dataset = row.dataset;
    scene.scene = row.scene;
    SplitFrames split = read_split(dataset, "train");
    scene.source = split.source;
    scene.stride = subsample_stride(split.frames.size(), max_frames);
    scene.frames = std::move(split.frames);
    scenes.push_back(std::move(scene));
  }
  return scenes;
}

SceneDiameters scene_diameters(const std::vector<Frame>& frames, size_t stride,
                               const OverlapOptions& overlap, const std::vector<double>& thresholds,
                               int threads) {
  PairMiningOptions mining;
  mining.overlap = overlap;
  mining.threads = threads;
  mining.min_score =
      thresholds.empty() ? 0.0 : *std::min_element(thresholds.begin(), thresholds.end());
  stride = std::max<size_t>(stride, 1);
  std::vector<PairRecord> pairs;
  if (stride == 1) {
    pairs = mine_pairs(frames, frames, true, mining, nullptr);
  } else {
    std::vector<Frame> anchors;
    for (size_t i = 0; i < frames.size(); i += stride) anchors.push_back(frames[i]);
    pairs = mine_pairs(anchors, frames, false, mining, nullptr);
  }
  std::vector<std::vector<double>> norms(thresholds.size());
  for (const PairRecord& p : pairs) {
    if (stride > 1 && static_cast<size_t>(p.anchor) * stride == p.query) continue;  // a == q
    const double t = p.translation_norm();
    for (size_t k = 0; k < thresholds.size(); ++k) {
      if (static_cast<double>(p.score) >= thresholds[k]) norms[k].push_back(t);
    }
  }
  SceneDiameters result;
  for (const std::vector<double>& n : norms) {
    result.diameter.push_back(subspace_diameter(n));
    result.pairs.push_back(n.size());
  }
  return result;
}

double ratio_factor(double ratio) {
  if (!(std::isfinite(ratio) && ratio > 0)) return std::numeric_limits<double>::infinity();
  return std::max(ratio, 1.0 / ratio);
}

void score_setting(const DiameterTable& table, const std::vector<const DiameterTarget*>& targets,
                   SettingResult* result) {
  result->ratios.assign(targets.size(), {});
  result->worst_factor = 0.0;
  result->worst_cell.clear();
  double log_sum = 0.0;
  size_t cells = 0;
  for (size_t s = 0; s < targets.size(); ++s) {
    for (size_t k = 0; k < table.thresholds.size(); ++k) {
      const double target = targets[s]->diameters[k];
      if (!std::isfinite(target)) {
        result->ratios[s].push_back(std::numeric_limits<double>::quiet_NaN());
        continue;
      }
      const double ratio = result->scenes[s].diameter[k] / target;
      result->ratios[s].push_back(ratio);
      const double factor = ratio_factor(ratio);
      log_sum += std::log(factor);  // |ln r| = ln max(r, 1/r); +Inf when rpr has no pair
      ++cells;
      if (factor > result->worst_factor) {
        result->worst_factor = factor;
        char tau[32];
        std::snprintf(tau, sizeof(tau), "%.2f", table.thresholds[k]);
        result->worst_cell = str_cat(targets[s]->scene, " tau ", tau);
      }
    }
  }
  if (cells == 0) result->worst_factor = 1.0;
  result->mean_abs_log = cells ? log_sum / cells : 0.0;
}

void rank_settings(std::vector<SettingResult>* results) {
  std::stable_sort(results->begin(), results->end(),
                   [](const SettingResult& a, const SettingResult& b) {
                     if (a.worst_factor != b.worst_factor) return a.worst_factor < b.worst_factor;
                     if (a.mean_abs_log != b.mean_abs_log) return a.mean_abs_log < b.mean_abs_log;
                     return a.setting < b.setting;
                   });
}

namespace {

// The largest |D_a / D_b - 1| over cells where both are defined; +Inf where only one is.
double max_relative_change(const std::vector<SceneDiameters>& a,
                           const std::vector<SceneDiameters>& b) {
  double change = 0.0;
  for (size_t s = 0; s < a.size(); ++s) {
    for (size_t k = 0; k < a[s].diameter.size(); ++k) {
      const double x = a[s].diameter[k];
      const double y = b[s].diameter[k];
      if (std::isnan(x) && std::isnan(y)) continue;
      change = std::max(change, std::isfinite(x / y) ? std::abs(x / y - 1.0)
                                                     : std::numeric_limits<double>::infinity());
    }
  }
  return change;
}

}  // namespace

std::vector<FamilyCalibration> calibrate(
    const DiameterTable& table, const std::vector<CalibrationScene>& scenes,
    const std::vector<std::pair<std::string, std::vector<CalibrationSetting>>>& settings_by_dataset,
    const CalibrationOptions& options, const std::function<void(size_t, size_t)>& on_progress) {
  std::vector<FamilyCalibration> families;
  size_t total_runs = 0;
  for (const std::string& dataset : table.datasets()) {
    const auto it = std::find_if(settings_by_dataset.begin(), settings_by_dataset.end(),
                                 [&](const auto& entry) { return entry.first == dataset; });
    if (it == settings_by_dataset.end() || it->second.empty()) {
      throw std::invalid_argument("calibrate: no settings for dataset " + dataset);
    }
    FamilyCalibration family;
    family.dataset = dataset;
    family.settings = it->second;
    for (size_t s = 0; s < scenes.size(); ++s) {
      if (scenes[s].dataset == dataset) family.scenes.push_back(s);
    }
    total_runs += family.settings.size() * family.scenes.size();
    families.push_back(std::move(family));
  }
  size_t done = 0;
  for (FamilyCalibration& family : families) {
    std::vector<const DiameterTarget*> targets;
    for (size_t s : family.scenes) targets.push_back(table.find(scenes[s].scene));
    for (size_t i = 0; i < family.settings.size(); ++i) {
      SettingResult result;
      result.setting = i;
      for (size_t s : family.scenes) {
        result.scenes.push_back(scene_diameters(scenes[s].frames, scenes[s].stride,
                                                family.settings[i].overlap, table.thresholds,
                                                options.threads));
        if (on_progress) on_progress(++done, total_runs);
      }
      score_setting(table, targets, &result);
      family.results.push_back(std::move(result));
    }
    rank_settings(&family.results);
    const bool subsampled = std::any_of(family.scenes.begin(), family.scenes.end(),
                                        [&](size_t s) { return scenes[s].stride > 1; });
    if (options.check_full && subsampled) {
      const SettingResult& best = family.results.front();
      for (size_t s : family.scenes) {
        family.best_on_all_frames.push_back(scene_diameters(scenes[s].frames, 1,
                                                            family.settings[best.setting].overlap,
                                                            table.thresholds, options.threads));
      }
      family.subsample_max_change = max_relative_change(best.scenes, family.best_on_all_frames);
    }
  }
  return families;
}

}  // namespace rpr
