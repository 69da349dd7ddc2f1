#pragma once
// The protocol a score was measured under, as `rpr eval` and `rpr score` write it into their
// metrics.json ("protocol") and `rpr compare` checks it (protocol/compare.h): two runs are ranked
// side by side only when every field agrees.
//
//   kind:            "relative" | "absolute"
//   dataset:         format, root, name, train_source, test_source
//   overlap:         method, near, far, grid_u, grid_v, grid_depth, max_rotation_deg, symmetric
//                    (data/pair_file.h, overlap_to_json), and for method depth the depth-
//                    reprojection settings overlap.depth: downsample, stride, focal,
//                    abs_tolerance, rel_tolerance
//   thresholds:      the overlap thresholds tau
//   mase_reference:  relative: where MASE's t_bar comes from ("train" | "evaluated",
//                    metrics/sweep.h); absolute: "mean_map_pose" (its only naive model)
// `rpr score --translation direction` adds "translation": "direction".

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "data/dataset.h"
#include "data/pair_mining.h"
#include "metrics/sweep.h"

namespace rpr {

struct ProtocolRecord {
  std::string kind = "relative";  // "relative" | "absolute"
  DatasetOptions dataset;
  std::string train_source, test_source;  // the split files read
  PairMiningOptions mining;               // the overlap method and its settings
  std::vector<double> thresholds;
  MaseReference mase_reference = MaseReference::kTrain;  // relative only
};

// The "protocol" object above.
nlohmann::json protocol_json(const ProtocolRecord& record);

}  // namespace rpr
