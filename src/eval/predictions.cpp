#include "eval/predictions.h"

#include <cstdio>
#include <cstring>
#include <fstream>

#include "data/pose_codec.h"
#include "util/error.h"
#include "util/files.h"
#include "util/npy.h"
#include "util/text.h"

namespace rpr {

namespace {

#pragma pack(push, 1)
struct PredictionRecord {
  uint32_t anchor;
  uint32_t query;
  double score;
  double pose[3][kPoseValues];  // truth, model, naive, each in the layout of data/pose_codec.h
};
#pragma pack(pop)
static_assert(sizeof(PredictionRecord) == 4 + 4 + 8 + 21 * 8, "PredictionRecord must be packed");

std::vector<NpyField> prediction_fields() {
  std::vector<NpyField> fields = {{"anchor", "<u4"}, {"query", "<u4"}, {"score", "<f8"}};
  for (const std::string prefix : {"", "model_", "naive_"}) {
    for (const char* name : kPoseValueNames) fields.push_back({prefix + name, "<f8"});
  }
  return fields;
}

}  // namespace

Rigid3 canonical_pose(const Rigid3& pose) {
  Rigid3 normalised = pose;
  normalised.rotation.normalize();
  double packed[kPoseValues];
  encode_pose(normalised, packed);
  return decode_pose_exact(packed);
}

void write_predictions_npy(const std::string& path,
                           const std::vector<PairPrediction>& predictions) {
  NpyRecordWriter file(path, prediction_fields(), predictions.size());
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
      encode_pose(predictions[i].truth, r.pose[0]);
      encode_pose(predictions[i].model, r.pose[1]);
      encode_pose(predictions[i].naive, r.pose[2]);
    }
    file.write(chunk.data(), chunk.size() * sizeof(PredictionRecord));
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
  // The data the file holds, checked before anything is allocated: a forged header may claim
  // any count, and count * record size may not fit in 64 bits.
  const std::streampos data_start = in.tellg();
  in.seekg(0, std::ios::end);
  const std::streampos file_end = in.tellg();
  in.seekg(data_start);
  if (data_start < 0 || file_end < data_start || !in) {
    throw InputError(str_cat(path, ": cannot determine the size of the prediction array"));
  }
  const uint64_t available = static_cast<uint64_t>(file_end - data_start);
  const uint64_t count = header.shape[0];
  if (count > available / sizeof(PredictionRecord)) {
    throw InputError(str_cat(path, ": truncated: the header promises ", count, " records of ",
                             sizeof(PredictionRecord), " bytes, the file holds ", available,
                             " data bytes"));
  }
  std::vector<PredictionRecord> records(static_cast<size_t>(count));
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
    predictions[i].truth = decode_pose_exact(records[i].pose[0]);
    predictions[i].model = decode_pose_exact(records[i].pose[1]);
    predictions[i].naive = decode_pose_exact(records[i].pose[2]);
  }
  return predictions;
}

void write_predictions_csv(const std::string& path, const std::vector<PairPrediction>& predictions,
                           const std::vector<std::string>& anchor_names,
                           const std::vector<std::string>& query_names) {
  AtomicFile file(path, false);
  std::ostream& out = file.stream();
  out << "anchor,query,anchor_name,query_name,score";
  for (const std::string prefix : {"", "model_", "naive_"}) {
    for (const char* name : kPoseValueNames) out << ',' << prefix << name;
  }
  out << '\n';
  char buffer[64];
  for (const PairPrediction& p : predictions) {
    out << p.anchor << ',' << p.query << ','
        << csv_field(p.anchor < anchor_names.size() ? anchor_names[p.anchor] : std::string()) << ','
        << csv_field(p.query < query_names.size() ? query_names[p.query] : std::string());
    std::snprintf(buffer, sizeof(buffer), ",%.10g", p.score);
    out << buffer;
    for (const Rigid3* pose : {&p.truth, &p.model, &p.naive}) {
      double packed[kPoseValues];
      encode_pose(*pose, packed);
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
