#pragma once
// The outputs of `rpr pairs calibrate` (data/pair_calibrate.h), written into one directory with
// report/report_writer.h:
//   calibration.csv      one row per (dataset, setting, scene, threshold): the searched values,
//                        the setting's rank, worst factor and mean |log r|, rpr's diameter and
//                        pair count, the target and the ratio rpr / target
//   ranking.csv          one row per (dataset, setting): rank, values, worst factor (and where),
//                        mean |log r|
//   best_<dataset>.yaml  the best setting of each dataset family as a config overlay (every
//                        frustum-overlap key stated, with a comment naming the fitted scenes,
//                        the worst factor and the search)
//   report.md / .html    the ranking, the best setting's ratio table per family, the subsample
//                        check, and a figure per family of diameter vs tau (rpr vs target)
// and, for `rpr pairs stats --target`, the ratio table of mined pair files against a table.

#include <string>
#include <vector>

#include "data/pair_calibrate.h"
#include "data/pair_stats.h"
#include "report/report_writer.h"

namespace rpr {

struct CalibrationRun {
  DiameterTable table;
  std::vector<CalibrationScene> scenes;
  std::vector<FamilyCalibration> families;
  CalibrationOptions options;
  std::string config_path;            // the base config ("" for none)
  std::vector<std::string> searches;  // the --search arguments as given
  double seconds = 0.0;               // wall time of the search
};

// The overlay text of a family's best setting (best_<dataset>.yaml).
std::string calibration_overlay_yaml(const CalibrationRun& run, const FamilyCalibration& family);

// The frustum-overlap keys of `overlap` as a YAML "overlap:" section (method frustum).
std::string overlap_yaml(const OverlapOptions& overlap);

// A Markdown table of a family's best setting: per scene and threshold "rpr / target = ratio".
std::string best_ratio_markdown(const CalibrationRun& run, const FamilyCalibration& family);

// Writes every file above into `dir`; figures only when `plots`.
ReportFiles write_calibration_report(const std::string& dir, const CalibrationRun& run, bool plots);

// `rpr pairs stats --target`: for each of `stats` whose scene is a table row, "rpr / target =
// ratio" per threshold of the table (stats computed at the table's thresholds), then the worst
// factor over those rows. Scenes that the table lacks are listed with rpr's diameters only.
std::string target_ratio_markdown(const std::vector<PairStats>& stats, const DiameterTable& table);
// The same as CSV: scene,dataset,tau,rpr_m,target_m,ratio (empty where the table has no value).
std::string target_ratio_csv(const std::vector<PairStats>& stats, const DiameterTable& table);

}  // namespace rpr
