#pragma once
// Calibration of frustum-overlap settings against a published subspace-diameter table (SPEC
// section 4, "Calibration against a published table"; `rpr pairs calibrate`).
//
// A target table holds, per scene, the subspace diameter D(tau) = mean|t| + 2 std|t| (metres,
// data/pair_stats.h) of the train x train pairs with overlap >= tau. For a setting s of the
// overlap options, rpr mines the same scene and computes D_s(tau); the ratio r = D_s / D_target
// per scene and threshold, and the setting's
//   worst factor  W(s) = max over scenes and thresholds of max(r, 1 / r)   (1 = exact)
//   mean |log r|  M(s) = the mean over the same cells of |ln r|
// rank the settings: by W, then by M (lower first). Cells whose target is missing (empty) are
// skipped; a cell where rpr finds no pair at that threshold (D_s undefined) makes W and M
// infinite, so such a setting ranks last.
//
// Settings are searched per dataset family: the table's `dataset` column (7scenes: indoor,
// cambridge: outdoor) groups its scenes, and each family is ranked on its own scenes.
//
// Where the poses are (calibrate's data layout, under a root directory, as data/real_poses):
//   7scenes/<scene>/pgt_dslam/<scene>_train.txt   pose list of the RGB camera (f = 525)
//   cambridge/<Scene>/dataset_train.txt           the PoseNet layout (852x480 camera)
// Only the train split is read (the table is of train x train pairs). With max_frames > 0 a
// scene of N > max_frames frames keeps every s-th frame, s = ceil(N / max_frames), from the
// first: all pairs among the kept frames are mined, about 1/s^2 of the ordered pairs.

#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "data/dataset.h"
#include "geometry/frustum.h"

namespace rpr {

// A row of the target table: "dataset,scene,tau_0.20,tau_0.40,..." (header), values in metres.
struct DiameterTarget {
  std::string dataset;            // "7scenes" or "cambridge"
  std::string scene;              // the scene's directory name ("chess", "KingsCollege")
  int line = 0;                   // line in the table file (1-based)
  std::vector<double> diameters;  // one per threshold; NaN where the cell is empty
};

struct DiameterTable {
  std::string source;              // the file read
  std::vector<double> thresholds;  // from the header's tau_<value> columns, increasing
  std::vector<DiameterTarget> rows;

  // The datasets present, in order of first appearance.
  std::vector<std::string> datasets() const;
  // The row of `scene` (exact name), or nullptr.
  const DiameterTarget* find(const std::string& scene) const;
};

// Reads a target table. Throws InputError naming the file and line for: no header, a header
// without dataset and scene first or with a column other than tau_<t> (t in (0, 1], increasing),
// a row with the wrong number of fields, a dataset other than 7scenes / cambridge, a scene given
// twice, a value that is not a positive number (empty is allowed: no target), no rows.
DiameterTable read_diameter_table(const std::string& path);

// The dataset format of a family's pose files: kPoseList for 7scenes, kCambridge for cambridge.
DatasetFormat calibration_format(const std::string& dataset);

// Where the train poses of a table scene live under `root` (see above).
DatasetOptions calibration_dataset(const std::string& root, const std::string& dataset,
                                   const std::string& scene);

struct CalibrationOptions {
  std::string root = "data/real_poses";  // the pose data (layout above)
  int max_frames = 1000;                 // anchor frames kept per scene (0: all), >= 0
  int threads = 0;                       // mining threads (0: all cores), >= 0
  bool check_full = true;  // re-mine each family's best setting on all frames (subsample check)

  void check() const;  // throws ConfigError naming the field
};

struct CalibrationScene {
  std::string dataset;        // family: 7scenes | cambridge
  std::string scene;          // table name
  std::string source;         // the pose file read
  size_t stride = 1;          // every stride-th frame is an anchor
  std::vector<Frame> frames;  // every train frame

  size_t anchors() const { return (frames.size() + stride - 1) / stride; }
};

// Reads the train split of every table scene below options.root, subsampled to at most
// options.max_frames. Throws InputError for a table scene whose pose file is not there, naming
// the scene, the table line and the path looked for.
std::vector<CalibrationScene> load_calibration_scenes(const DiameterTable& table,
                                                      const CalibrationOptions& options);

// The subspace diameter and pair count per threshold of the ordered pairs (a, q), a != q, of
// `frames` with a every stride-th frame, under `overlap` (frustum scorer; score >= tau).
struct SceneDiameters {
  std::vector<double> diameter;  // NaN where no pair reaches the threshold
  std::vector<uint64_t> pairs;
};
SceneDiameters scene_diameters(const std::vector<Frame>& frames, size_t stride,
                               const OverlapOptions& overlap, const std::vector<double>& thresholds,
                               int threads);

// max(r, 1 / r) of a ratio; +Inf for a ratio that is not a positive finite number.
double ratio_factor(double ratio);

// One searched setting: the values of the searched keys (as given, for tables and the
// overlay) and the overlap options they resolve to in this family.
struct CalibrationSetting {
  std::vector<std::pair<std::string, std::string>> values;  // ("overlap.far", "10"), ...
  OverlapOptions overlap;
};

// A setting's diameters over a family's scenes and its ranking numbers.
struct SettingResult {
  size_t setting = 0;                       // index into FamilyCalibration::settings
  std::vector<SceneDiameters> scenes;       // per scene of the family (its order)
  std::vector<std::vector<double>> ratios;  // [scene][threshold]: rpr / target, NaN = no target
  double worst_factor = 0.0;                // W (see above)
  double mean_abs_log = 0.0;                // M
  std::string worst_cell;                   // "chess tau 0.90" where W is reached
};

// Fills ratios, worst_factor, mean_abs_log and worst_cell from result->scenes.
void score_setting(const DiameterTable& table, const std::vector<const DiameterTarget*>& targets,
                   SettingResult* result);

// Sorts by (worst_factor, mean_abs_log, setting index): the ranking, best first.
void rank_settings(std::vector<SettingResult>* results);

struct FamilyCalibration {
  std::string dataset;                       // 7scenes | cambridge
  std::vector<size_t> scenes;                // indices into the scenes given to calibrate()
  std::vector<CalibrationSetting> settings;  // the searched product, in search order
  std::vector<SettingResult> results;        // ranked, best first
  // The best setting re-mined on every frame of each scene (when asked and any scene was
  // subsampled): its diameters, and the largest |D_subsample / D_all - 1| over the cells.
  std::vector<SceneDiameters> best_on_all_frames;
  double subsample_max_change = 0.0;
};

// Mines every scene of each family for each of that family's settings and ranks them.
// `settings_by_dataset` pairs a dataset name with its settings (every dataset of the scenes must
// have an entry with at least one setting: std::invalid_argument otherwise). `on_progress`
// (optional) gets (done, total) mining runs.
std::vector<FamilyCalibration> calibrate(
    const DiameterTable& table, const std::vector<CalibrationScene>& scenes,
    const std::vector<std::pair<std::string, std::vector<CalibrationSetting>>>& settings_by_dataset,
    const CalibrationOptions& options, const std::function<void(size_t, size_t)>& on_progress = {});

}  // namespace rpr
