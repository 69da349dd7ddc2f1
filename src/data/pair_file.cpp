#include "data/pair_file.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>

#include "data/pose_codec.h"
#include "util/error.h"
#include "util/files.h"
#include "util/npy.h"
#include "util/text.h"

namespace rpr {

namespace {

using nlohmann::json;

const std::vector<NpyField>& pair_fields() {
  static const std::vector<NpyField> fields = {
      {"anchor", "<u4"}, {"query", "<u4"}, {"score", "<f4"}, {"qw", "<f4"}, {"qx", "<f4"},
      {"qy", "<f4"},     {"qz", "<f4"},    {"tx", "<f4"},    {"ty", "<f4"}, {"tz", "<f4"}};
  return fields;
}

constexpr int kSidecarVersion = 1;

}  // namespace

json overlap_to_json(const std::string& method, const OverlapOptions& o) {
  return json{{"method", method},
              {"near", o.frustum.near},
              {"far", o.frustum.far},
              {"grid_u", o.frustum.grid_u},
              {"grid_v", o.frustum.grid_v},
              {"grid_depth", o.frustum.grid_depth},
              {"depth_spacing", to_string(o.frustum.depth_spacing)},
              {"near_plane", to_string(o.frustum.near_plane)},
              {"max_rotation_deg", o.max_rotation_deg},
              {"symmetric", to_string(o.symmetry)}};
}

Rigid3 PairRecord::anchor_from_query() const {
  float values[kPoseValues];
  label_values(values);
  return decode_pose(values);
}

void PairRecord::label_values(float* out) const {
  const float values[kPoseValues] = {tx, ty, tz, qw, qx, qy, qz};
  std::copy(values, values + kPoseValues, out);
}

double PairRecord::translation_norm() const {
  return std::sqrt(static_cast<double>(tx) * tx + static_cast<double>(ty) * ty +
                   static_cast<double>(tz) * tz);
}

void set_label(PairRecord* record, const Rigid3& anchor_from_query) {
  float v[kPoseValues];
  encode_pose(anchor_from_query, v);
  float* fields[kPoseValues] = {&record->tx, &record->ty, &record->tz, &record->qw,
                                &record->qx, &record->qy, &record->qz};
  for (int k = 0; k < kPoseValues; ++k) *fields[k] = v[k];
}

std::string pair_sidecar_path(const std::string& npy_path) {
  const std::string suffix = ".npy";
  if (npy_path.size() > suffix.size() && ends_with(npy_path, suffix)) {
    return npy_path.substr(0, npy_path.size() - suffix.size()) + ".json";
  }
  return npy_path + ".json";
}

void write_pair_set(const std::string& npy_path, const PairSet& set) {
  const PairSetInfo& info = set.info;
  json sidecar{{"rpr_pair_file_version", kSidecarVersion},
               {"count", set.pairs.size()},
               {"dataset", {{"scene", info.scene}, {"format", info.format}, {"root", info.root}}},
               {"anchor_split", info.anchor_split},
               {"query_split", info.query_split},
               {"anchor_source", info.anchor_source},
               {"query_source", info.query_source},
               {"overlap", overlap_to_json(info.method, info.overlap)},
               {"filter", {{"min_score", info.min_score}, {"max_score", info.max_score}}},
               {"mining",
                {{"candidate_pairs", info.candidate_pairs},
                 {"scored_pairs", info.scored_pairs},
                 {"seconds", info.seconds}}},
               {"npy_dtype", npy_descr(pair_fields())},
               {"anchor_frames", info.anchor_names},
               {"query_frames", info.query_names}};
  if (info.method == "depth") {
    sidecar["overlap"]["depth"] = {{"downsample", info.depth.downsample},
                                   {"stride", info.depth.stride},
                                   {"abs_tolerance", info.depth.abs_tolerance},
                                   {"rel_tolerance", info.depth.rel_tolerance},
                                   {"focal", info.depth.focal}};
  }
  // Write the array first, then the sidecar: both atomically, so a reader sees either the
  // previous pair or the new one (a crash between the two leaves a count mismatch that
  // read_pair_set reports).
  {
    NpyRecordWriter file(npy_path, pair_fields(), set.pairs.size());
    file.write(set.pairs.data(), set.pairs.size() * sizeof(PairRecord));
    file.commit();
  }
  write_text_atomic(pair_sidecar_path(npy_path), sidecar.dump(1) + "\n");
}

PairSet read_pair_set(const std::string& npy_path) {
  const std::string sidecar_path = pair_sidecar_path(npy_path);
  std::ifstream npy(npy_path, std::ios::binary);
  if (!npy) throw InputError(str_cat(npy_path, ": pair file not found or unreadable"));
  std::ifstream side(sidecar_path);
  if (!side) {
    throw InputError(str_cat(sidecar_path, ": sidecar of pair file ", npy_path, " not found"));
  }
  json sidecar;
  try {
    sidecar = json::parse(side);
  } catch (const json::exception& e) {
    throw InputError(str_cat(sidecar_path, ": malformed JSON (", e.what(), ")"));
  }
  PairSet set;
  PairSetInfo& info = set.info;
  uint64_t count = 0;
  try {
    if (sidecar.at("rpr_pair_file_version").get<int>() != kSidecarVersion) {
      throw InputError(str_cat(sidecar_path, ": unsupported rpr_pair_file_version"));
    }
    count = sidecar.at("count").get<uint64_t>();
    info.scene = sidecar.at("dataset").at("scene").get<std::string>();
    info.format = sidecar.at("dataset").at("format").get<std::string>();
    info.root = sidecar.at("dataset").at("root").get<std::string>();
    info.anchor_split = sidecar.at("anchor_split").get<std::string>();
    info.query_split = sidecar.at("query_split").get<std::string>();
    info.anchor_source = sidecar.value("anchor_source", "");
    info.query_source = sidecar.value("query_source", "");
    const json& o = sidecar.at("overlap");
    info.method = o.at("method").get<std::string>();
    info.overlap.frustum.near = o.at("near").get<double>();
    info.overlap.frustum.far = o.at("far").get<double>();
    info.overlap.frustum.grid_u = o.at("grid_u").get<int>();
    info.overlap.frustum.grid_v = o.at("grid_v").get<int>();
    info.overlap.frustum.grid_depth = o.at("grid_depth").get<int>();
    // Files written before the two grid variants existed used their defaults.
    info.overlap.frustum.depth_spacing = parse_depth_spacing(o.value("depth_spacing", "depth"));
    info.overlap.frustum.near_plane = parse_near_plane(o.value("near_plane", "distance"));
    info.overlap.max_rotation_deg = o.at("max_rotation_deg").get<double>();
    info.overlap.symmetry = parse_overlap_symmetry(o.at("symmetric").get<std::string>());
    if (info.method == "depth") {
      const json& d = o.at("depth");
      info.depth.downsample = d.at("downsample").get<int>();
      info.depth.stride = d.at("stride").get<int>();
      info.depth.abs_tolerance = d.at("abs_tolerance").get<double>();
      info.depth.rel_tolerance = d.at("rel_tolerance").get<double>();
      info.depth.focal = d.at("focal").get<double>();
    }
    info.min_score = sidecar.at("filter").at("min_score").get<double>();
    info.max_score = sidecar.at("filter").at("max_score").get<double>();
    info.candidate_pairs = sidecar.at("mining").at("candidate_pairs").get<uint64_t>();
    info.scored_pairs = sidecar.at("mining").at("scored_pairs").get<uint64_t>();
    info.seconds = sidecar.at("mining").at("seconds").get<double>();
    info.anchor_names = sidecar.at("anchor_frames").get<std::vector<std::string>>();
    info.query_names = sidecar.at("query_frames").get<std::vector<std::string>>();
  } catch (const json::exception& e) {
    throw InputError(str_cat(sidecar_path, ": missing or mistyped entry (", e.what(), ")"));
  } catch (const ConfigError& e) {
    throw InputError(str_cat(sidecar_path, ": ", e.what()));
  }
  const NpyHeader header = read_npy_header(npy, npy_path);
  if (header.descr != npy_descr(pair_fields()) || header.fortran_order ||
      header.shape.size() != 1) {
    throw InputError(str_cat(npy_path, ": not an rpr pair array (dtype ", header.descr,
                             ", expected ", npy_descr(pair_fields()), ")"));
  }
  if (header.shape[0] != count) {
    throw InputError(str_cat(npy_path, ": holds ", header.shape[0], " pairs but the sidecar ",
                             sidecar_path, " says ", count));
  }
  // The records must be there before they are allocated: a sidecar and header claiming
  // billions of pairs in a short file are a truncated file, not a reason to allocate.
  const std::streamoff data_start = npy.tellg();
  npy.seekg(0, std::ios::end);
  const std::streamoff data_bytes = npy.tellg() - data_start;
  npy.seekg(data_start);
  if (data_start < 0 || data_bytes < 0 ||
      count > static_cast<uint64_t>(data_bytes) / sizeof(PairRecord)) {
    throw InputError(str_cat(npy_path, ": truncated (expected ", count, " records of ",
                             sizeof(PairRecord), " bytes, the file holds ",
                             std::max<std::streamoff>(data_bytes, 0), " bytes of data)"));
  }
  set.pairs.resize(count);
  if (!npy.read(reinterpret_cast<char*>(set.pairs.data()),
                static_cast<std::streamsize>(count * sizeof(PairRecord)))) {
    throw InputError(str_cat(npy_path, ": truncated (expected ", count, " records of ",
                             sizeof(PairRecord), " bytes)"));
  }
  for (size_t i = 0; i < set.pairs.size(); ++i) {
    const PairRecord& p = set.pairs[i];
    if (p.anchor >= info.anchor_names.size() || p.query >= info.query_names.size()) {
      throw InputError(str_cat(npy_path, ": record ", i, " has index (", p.anchor, ", ", p.query,
                               ") beyond the sidecar's ", info.anchor_names.size(), " anchor / ",
                               info.query_names.size(), " query frames"));
    }
  }
  return set;
}

PairSet filter_pairs(const PairSet& set, double min_score, double max_score) {
  if (!(min_score <= max_score)) {
    throw ConfigError(
        str_cat("min_score must be <= max_score (got ", min_score, " > ", max_score, ")"));
  }
  PairSet out;
  out.info = set.info;
  out.info.min_score = std::max(set.info.min_score, min_score);
  out.info.max_score = std::min(set.info.max_score, max_score);
  float lowest = std::numeric_limits<float>::infinity();
  float highest = -lowest;
  for (const PairRecord& p : set.pairs) {
    lowest = std::min(lowest, p.score);
    highest = std::max(highest, p.score);
    if (p.score >= min_score && p.score <= max_score) out.pairs.push_back(p);
  }
  if (out.pairs.empty()) {
    if (set.pairs.empty()) {
      throw InputError(str_cat("no pairs with score in [", min_score, ", ", max_score,
                               "]: the pair set of scene '", set.info.scene, "' is empty"));
    }
    throw InputError(str_cat("no pairs with score in [", min_score, ", ", max_score, "]: the ",
                             set.pairs.size(), " pairs of scene '", set.info.scene,
                             "' have scores in [", lowest, ", ", highest, "]"));
  }
  return out;
}

void write_pairs_csv(const std::string& csv_path, const PairSet& set) {
  AtomicFile file(csv_path, false);
  std::ostream& out = file.stream();
  out << "anchor,query,anchor_name,query_name,score,qw,qx,qy,qz,tx,ty,tz\n";
  out.precision(9);
  for (const PairRecord& p : set.pairs) {
    out << p.anchor << ',' << p.query << ',' << csv_field(set.info.anchor_names[p.anchor]) << ','
        << csv_field(set.info.query_names[p.query]) << ',' << p.score << ',' << p.qw << ',' << p.qx
        << ',' << p.qy << ',' << p.qz << ',' << p.tx << ',' << p.ty << ',' << p.tz << '\n';
  }
  file.commit();
}

}  // namespace rpr
