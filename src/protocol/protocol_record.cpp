#include "protocol/protocol_record.h"

#include "data/pair_file.h"

namespace rpr {

nlohmann::json protocol_json(const ProtocolRecord& record) {
  nlohmann::json overlap = overlap_to_json(to_string(record.mining.method), record.mining.overlap);
  if (record.mining.method == OverlapMethod::kDepth) {
    const DepthOverlapOptions& d = record.mining.depth;
    overlap["depth"] = {{"downsample", d.downsample},
                        {"stride", d.stride},
                        {"focal", d.focal},
                        {"abs_tolerance", d.abs_tolerance},
                        {"rel_tolerance", d.rel_tolerance}};
  }
  return {{"kind", record.kind},
          {"dataset",
           {{"format", to_string(record.dataset.format)},
            {"root", record.dataset.root},
            {"name", record.dataset.scene_name()},
            {"train_source", record.train_source},
            {"test_source", record.test_source}}},
          {"overlap", overlap},
          {"thresholds", record.thresholds},
          {"mase_reference", record.kind == "absolute" ? std::string("mean_map_pose")
                                                       : to_string(record.mase_reference)}};
}

}  // namespace rpr
