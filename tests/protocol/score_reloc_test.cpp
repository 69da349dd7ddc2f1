// rpr reloc's own poses, given a confidence column (the top-1 retrieval similarity of its
// queries.csv), scored end to end by rpr score on a tiny synthetic scene with an untrained tiny
// model: the map-free metrics of every threshold of metrics.json equal the numpy reference of
// the published definitions (tests/protocol/field_metrics_reference.py) on the same queries.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "app/commands.h"
#include "app/run_command.h"
#include "data/dataset.h"
#include "data/pose_file.h"
#include "data/pose_line.h"
#include "model/model.h"
#include "protocol/field_metrics.h"
#include "protocol/field_metrics_reference.h"
#include "test_util.h"
#include "util/files.h"

namespace rpr {
namespace {

using nlohmann::json;

int run(int (*command)(int, char**), const std::string& name, std::vector<std::string> args) {
  const test::CommandResult r = test::run_command(command, name, std::move(args));
  if (r.code != 0) ADD_FAILURE() << name << " failed (" << r.code << "): " << r.err;
  return r.code;
}

// query_name -> similarity from rpr reloc's queries.csv (names without commas here).
std::map<std::string, double> similarities(const std::string& csv) {
  std::istringstream in(read_file(csv));
  std::string line;
  std::getline(in, line);
  std::map<std::string, double> out;
  while (std::getline(in, line)) {
    std::vector<std::string> fields;
    std::stringstream fs(line);
    std::string field;
    while (std::getline(fs, field, ',')) fields.push_back(field);
    out[fields.at(1)] = std::stod(fields.at(4));
  }
  return out;
}

TEST(ScoreReloc, RelocPosesWithConfidenceMatchTheNumpyReference) {
  if (!test::python_with_numpy()) GTEST_SKIP() << "/usr/bin/python3 with numpy is not available";
  test::TempDir dir;
  const std::string scene = dir.file("scene");
  ASSERT_EQ(run(synth_main, "synth",
                {"--quiet", "--config", test::source_dir() + "/configs/synth_small.yaml", "--out",
                 scene, "--set", "synth.frames_per_sequence=12"}),
            0);
  ModelOptions model;
  model.siamese.backbone.width = 8;
  model.siamese.backbone.stem = StemType::kLight;
  model.siamese.descriptor_dim = 16;
  model.siamese.decoder_hidden = {32};
  torch::manual_seed(7);
  const std::string checkpoint = dir.file("model.pt");
  save_model(checkpoint, build_model(model));
  const std::string config = dir.file("config.yaml");
  test::write_file(config, "dataset:\n  root: " + scene +
                               "\ntrain:\n  min_overlap: 0.2\n"
                               "images:\n  eval: {width: 64, height: 48, resize_mode: none}\n"
                               "model:\n  backbone: {depth: 18, width: 8, stem: light}\n"
                               "  descriptor_dim: 16\n  decoder_hidden: [32]\n"
                               "validation: {mode: none}\nthreads: 1\neval:\n  workers: 1\n"
                               "  thresholds: [0.1, 0.3, 0.5]\n");
  const std::string reloc = dir.file("reloc");
  ASSERT_EQ(run(reloc_main, "reloc",
                {"--quiet", "--config", config, "--checkpoint", checkpoint, "-k", "1", "--out",
                 reloc, "--no-plots"}),
            0);
  // poses.txt with the similarity appended as the confidence column (rounded: ties likely).
  const std::map<std::string, double> similarity = similarities(join_path(reloc, "queries.csv"));
  const PoseFile poses = read_pose_file(join_path(reloc, "poses.txt"), std::nullopt, "", false);
  std::string text;
  char line[512];
  std::map<std::string, std::pair<Rigid3, double>> estimates;
  for (const PoseEntry& e : poses.entries) {
    const double confidence = std::round(similarity.at(e.first) * 20.0) / 20.0;
    const Eigen::Vector4d q = e.pose.quaternion_wxyz();
    std::snprintf(line, sizeof(line), " %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n", q[0],
                  q[1], q[2], q[3], e.pose.translation.x(), e.pose.translation.y(),
                  e.pose.translation.z(), confidence);
    text += quote_pose_name(e.first) + line;
    estimates[e.first] = {e.pose, confidence};
  }
  test::write_file(dir.file("with_confidence.txt"), text);
  const std::string out = dir.file("score");
  ASSERT_EQ(run(score_main, "score",
                {"--quiet", "--no-plots", "--config", config, "--predictions",
                 dir.file("with_confidence.txt"), "--out", out}),
            0);
  const json metrics = json::parse(read_file(join_path(out, "metrics.json")));

  // The reference on every query of the test split (all are predicted; threshold 0 = all).
  DatasetOptions dataset;
  dataset.root = scene;
  const SplitFrames test = read_split(dataset, "test");
  json queries = json::array();
  for (const Frame& f : test.frames) {
    const auto& [cam_from_world, confidence] = estimates.at(f.name);
    const Rigid3& truth = f.world_from_cam;
    queries.push_back(
        {{"scene", 0},
         {"estimated", true},
         {"true_q_c2w",
          {truth.rotation.w(), truth.rotation.x(), truth.rotation.y(), truth.rotation.z()}},
         {"true_c", {truth.translation.x(), truth.translation.y(), truth.translation.z()}},
         {"est_q_w2c",
          {cam_from_world.rotation.w(), cam_from_world.rotation.x(), cam_from_world.rotation.y(),
           cam_from_world.rotation.z()}},
         {"est_t_w2c",
          {cam_from_world.translation.x(), cam_from_world.translation.y(),
           cam_from_world.translation.z()}},
         {"confidence", confidence},
         {"K",
          {f.camera.fx, f.camera.fy, f.camera.cx, f.camera.cy, f.camera.width, f.camera.height}}});
  }
  const json input = {{"mapfree", {{{"name", "all"}, {"scenes", 1}, {"queries", queries}}}},
                      {"pose_auc", json::array()}};
  const json output = test::field_metrics_reference(input);
  ASSERT_TRUE(output.is_object());
  const json& expected = output["mapfree"]["all"];
  const json& all = metrics["rows"][0];
  ASSERT_EQ(all["threshold"], 0.0);
  ASSERT_EQ(all["queries"], test.frames.size());
  for (const FieldMetricDefinition& d : mapfree_definitions()) {
    ASSERT_TRUE(all["model"][d.key].is_number()) << d.key << ": " << all["model"][d.key];
    EXPECT_NEAR(all["model"][d.key].get<double>(), expected[d.key].get<double>(), 1e-9) << d.key;
  }
  // The baselines have no confidences: their AUCs are unavailable, not invented.
  EXPECT_TRUE(all["naive"]["auc_25cm_5deg"].is_null());
  EXPECT_TRUE(all["closest_map_frame"]["auc_vcre_90px"].is_null());
  // The columns are in metrics.csv, and the AUC over the thresholds in auc.csv.
  const std::string csv = read_file(join_path(out, "metrics.csv"));
  EXPECT_NE(csv.find("precision_25cm_5deg,precision_vcre_90px,auc_25cm_5deg,auc_vcre_90px,"
                     "frames_estimated"),
            std::string::npos);
  EXPECT_NE(read_file(join_path(out, "auc.csv")).find("\nauc_vcre_90px,"), std::string::npos);
}

}  // namespace
}  // namespace rpr
