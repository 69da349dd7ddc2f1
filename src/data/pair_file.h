#pragma once
// Pair files (SPEC section 4): a .npy of packed records that numpy reads in one line,
//   numpy.load("pairs.npy")  ->  dtype [('anchor','<u4'), ('query','<u4'), ('score','<f4'),
//     ('qw','<f4'), ('qx','<f4'), ('qy','<f4'), ('qz','<f4'), ('tx','<f4'), ('ty','<f4'),
//     ('tz','<f4')]
// where (qw, qx, qy, qz, tx, ty, tz) is the label anchor_from_query (quaternion w >= 0), and a
// JSON sidecar "<name>.json" beside it with the frame names of both splits (indices refer to
// them), the dataset identity and every overlap parameter.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "data/depth_overlap.h"
#include "geometry/frustum.h"
#include "geometry/rigid3.h"

namespace rpr {

#pragma pack(push, 1)
struct PairRecord {
  uint32_t anchor = 0;                   // index into PairSetInfo::anchor_names
  uint32_t query = 0;                    // index into PairSetInfo::query_names
  float score = 0.0f;                    // overlap score in (0, 1]
  float qw = 1, qx = 0, qy = 0, qz = 0;  // anchor_from_query rotation, (w, x, y, z), w >= 0
  float tx = 0, ty = 0, tz = 0;          // anchor_from_query translation, metres

  Rigid3 anchor_from_query() const;
  // The label in the layout of data/pose_codec.h (tx ty tz qw qx qy qz), the stored floats.
  void label_values(float* out) const;
  double translation_norm() const;
};
#pragma pack(pop)
static_assert(sizeof(PairRecord) == 40, "PairRecord must be packed to 40 bytes");

// The overlap settings as the sidecar (and rpr compare's protocol) record them.
nlohmann::json overlap_to_json(const std::string& method, const OverlapOptions& overlap);

// Fills the label fields from a transform (canonical quaternion sign).
void set_label(PairRecord* record, const Rigid3& anchor_from_query);

struct PairSetInfo {
  std::string scene;          // scene label
  std::string format;         // dataset format: 7scenes | cambridge | pose_list | ...
  std::string root;           // dataset root as configured
  std::string anchor_split;   // "train"
  std::string query_split;    // "train" (within a split) or "test"
  std::string anchor_source;  // file the anchor split was read from
  std::string query_source;
  std::vector<std::string> anchor_names;
  std::vector<std::string> query_names;
  std::string method = "frustum";  // overlap scorer: frustum | depth
  OverlapOptions overlap;
  DepthOverlapOptions depth;  // method depth: its parameters (sidecar overlap.depth)
  double min_score = 0.0;     // kept pairs have score >= min_score (and > 0)
  double max_score = 1.0;     // and score <= max_score
  // Mining statistics (informational).
  uint64_t candidate_pairs = 0;
  uint64_t scored_pairs = 0;  // pairs that reached the grid test (the rest were culled)
  double seconds = 0.0;

  bool same_split() const { return anchor_split == query_split; }
};

struct PairSet {
  PairSetInfo info;
  std::vector<PairRecord> pairs;
};

// "<path without .npy>.json".
std::string pair_sidecar_path(const std::string& npy_path);

// Writes the .npy and its sidecar, each atomically. Throws InputError on I/O failure.
void write_pair_set(const std::string& npy_path, const PairSet& set);

// Reads both files back; throws InputError naming the file for a missing file, a wrong dtype,
// a truncated array, indices beyond the frame lists, or a malformed sidecar.
PairSet read_pair_set(const std::string& npy_path);

// Keeps the pairs with min_score <= score <= max_score. Throws InputError when none remain,
// saying which score range the set does have.
PairSet filter_pairs(const PairSet& set, double min_score, double max_score);

// CSV with a header: anchor,query,anchor_name,query_name,score,qw,qx,qy,qz,tx,ty,tz.
void write_pairs_csv(const std::string& csv_path, const PairSet& set);

}  // namespace rpr
