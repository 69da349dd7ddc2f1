#include "eval/predictions.h"

#include <cstdio>
#include <cstring>
#include <fstream>

#include "util/error.h"
#include "util/files.h"
#include "util/npy.h"

namespace rpr {

namespace {

#pragma pack(push, 1)
struct PredictionRecord {
  uint32_t anchor;
  uint32_t query;
  double score;
  double pose[3][7];  // truth, model, naive: tx ty tz qw qx qy qz
};
#pragma pack(pop)
static_assert(sizeof(PredictionRecord) == 4 + 4 + 8 + 21 * 8, "PredictionRecord must be packed");

std::vector<NpyField> prediction_fields() {
  std::vector<NpyField> fields = {{"anchor", "<u4"}, {"query", "<u4"}, {"score", "<f8"}};
  const char* names[] = {"tx", "ty", "tz", "qw", "qx", "qy", "qz"};
  for (const std::string prefix : {"", "model_", "naive_"}) {
    for (const char* name : names) fields.push_back({prefix + name, "<f8"});
  }
  return fields;
}

void pack(const Rigid3& pose, double* out) {
  const Eigen::Vector4d q = pose.quaternion_wxyz();
  out[0] = pose.translation.x();
  out[1] = pose.translation.y();
  out[2] = pose.translation.z();
  for (int k = 0; k < 4; ++k) out[3 + k] = q[k];
}

// The stored numbers exactly (no second normalisation), so that write -> read -> write is the
// identity.
Rigid3 unpack(const double* in) {
  Rigid3 pose;
  pose.rotation = Eigen::Quaterniond(in[3], in[4], in[5], in[6]);
  pose.translation = Eigen::Vector3d(in[0], in[1], in[2]);
  return pose;
}

}  // namespace

Rigid3 canonical_pose(const Rigid3& pose) {
  Rigid3 normalised = pose;
  normalised.rotation.normalize();
  double packed[7];
  pack(normalised, packed);
  return unpack(packed);
}

void write_predictions_npy(const std::string& path,
                           const std::vector<PairPrediction>& predictions) {
  AtomicFile file(path);
  const std::string header = npy_header(prediction_fields(), predictions.size());
  file.stream().write(header.data(), static_cast<std::streamsize>(header.size()));
  std::vector<PredictionRecord> chunk;
  constexpr size_t kChunk = 65536;
  for (size_t begin = 0; begin < predictions.size(); begin += kChunk) {
    const size_t end = std::min(predictions.size(), begin + kChunk);
    chunk.resize(end - begin);
    for (size_t i = begin; i < end; ++i) {
      PredictionRecord& r = chunk[i - begin];
      r.anchor = predictions[i].anchor;
      r.query = predictions[i].query;
      r.score = predictions[i].score;
      pack(predictions[i].truth, r.pose[0]);
      pack(predictions[i].model, r.pose[1]);
      pack(predictions[i].naive, r.pose[2]);
    }
    file.stream().write(reinterpret_cast<const char*>(chunk.data()),
                        static_cast<std::streamsize>(chunk.size() * sizeof(PredictionRecord)));
  }
  file.commit();
}

std::vector<PairPrediction> read_predictions_npy(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(str_cat(path, ": prediction file not found or unreadable"));
  const NpyHeader header = read_npy_header(in, path);
  if (header.descr != npy_descr(prediction_fields()) || header.fortran_order ||
      header.shape.size() != 1) {
    throw InputError(str_cat(path, ": not an rpr prediction array (dtype ", header.descr,
                             "; expected ", npy_descr(prediction_fields()), ")"));
  }
  std::vector<PredictionRecord> records(header.shape[0]);
  const std::streamsize bytes =
      static_cast<std::streamsize>(records.size() * sizeof(PredictionRecord));
  if (!in.read(reinterpret_cast<char*>(records.data()), bytes)) {
    throw InputError(str_cat(path, ": truncated: the header promises ", records.size(),
                             " records of ", sizeof(PredictionRecord), " bytes"));
  }
  std::vector<PairPrediction> predictions(records.size());
  for (size_t i = 0; i < records.size(); ++i) {
    predictions[i].anchor = records[i].anchor;
    predictions[i].query = records[i].query;
    predictions[i].score = records[i].score;
    predictions[i].truth = unpack(records[i].pose[0]);
    predictions[i].model = unpack(records[i].pose[1]);
    predictions[i].naive = unpack(records[i].pose[2]);
  }
  return predictions;
}

void write_predictions_csv(const std::string& path, const std::vector<PairPrediction>& predictions,
                           const std::vector<std::string>& anchor_names,
                           const std::vector<std::string>& query_names) {
  AtomicFile file(path, false);
  std::ofstream& out = file.stream();
  out << "anchor,query,anchor_name,query_name,score";
  for (const std::string prefix : {"", "model_", "naive_"}) {
    for (const char* name : {"tx", "ty", "tz", "qw", "qx", "qy", "qz"})
      out << ',' << prefix << name;
  }
  out << '\n';
  char buffer[64];
  for (const PairPrediction& p : predictions) {
    out << p.anchor << ',' << p.query << ','
        << (p.anchor < anchor_names.size() ? anchor_names[p.anchor] : std::string()) << ','
        << (p.query < query_names.size() ? query_names[p.query] : std::string());
    std::snprintf(buffer, sizeof(buffer), ",%.10g", p.score);
    out << buffer;
    for (const Rigid3* pose : {&p.truth, &p.model, &p.naive}) {
      double packed[7];
      pack(*pose, packed);
      for (double v : packed) {
        std::snprintf(buffer, sizeof(buffer), ",%.10g", v);
        out << buffer;
      }
    }
    out << '\n';
  }
  file.commit();
}

}  // namespace rpr
