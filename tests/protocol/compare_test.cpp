// rpr compare (protocol/compare.h): hand-worked ranks and flips on metrics.json fixtures written to
// a temporary directory, the protocol check (refused and listed; --force prints it), bad inputs,
// and the command end to end.
#include "protocol/compare.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "app/commands.h"
#include "app/run_command.h"
#include "protocol/protocol_record.h"
#include "test_util.h"
#include "util/error.h"
#include "util/files.h"
#include "util/gnuplot.h"

namespace rpr {
namespace {

using nlohmann::json;
using ::testing::HasSubstr;
using ::testing::Not;

json protocol(const std::string& kind = "relative") {
  return {{"kind", kind},
          {"dataset",
           {{"format", "7scenes"},
            {"root", "/data/7scenes/chess"},
            {"name", "chess"},
            {"train_source", "TrainSplit.txt"},
            {"test_source", "TestSplit.txt"}}},
          {"overlap",
           {{"method", "frustum"},
            {"near", 0.1},
            {"far", 3.0},
            {"grid_u", 16},
            {"grid_v", 12},
            {"grid_depth", 16},
            {"max_rotation_deg", 60.0},
            {"symmetric", false}}},
          {"thresholds", {0.1, 0.2, 0.3}}};
}

constexpr double kTaus[] = {0.1, 0.2, 0.3};

json value(double v) { return std::isnan(v) ? json(nullptr) : json(v); }

// A relative metrics.json (as eval_json writes it) whose rows hold the given MASE t and median
// e_t of the model (median e_R and MASE R derived from them); the naive model has MASE 1.
json relative_metrics(const std::vector<double>& mase_t, const std::vector<double>& median_t) {
  json root;
  root["scene"] = "chess";
  root["thresholds"] = {0.1, 0.2, 0.3};
  root["protocol"] = protocol();
  root["rows"] = json::array();
  for (size_t i = 0; i < mase_t.size(); ++i) {
    const double m = mase_t[i], e = median_t[i];
    json model = {{"median_t", value(e)},        {"mean_t", value(e)},
                  {"median_r", value(10 * e)},   {"mean_r", value(10 * e)},
                  {"within_5cm_5deg", value(0)}, {"mape_t_l1", value(m)},
                  {"mase_t_l1", value(m)},       {"mase_r_l1", value(m / 2)}};
    json naive = {
        {"median_t", 0.8 - 0.1 * i}, {"median_r", 20.0}, {"mase_t_l1", 1.0}, {"mase_r_l1", 1.0}};
    root["rows"].push_back({{"threshold", kTaus[i]},
                            {"pairs", 100 - 30 * i},
                            {"subspace_diameter", 1.0},
                            {"model", model},
                            {"naive", naive}});
  }
  json auc;
  for (const char* key : {"median_t", "mean_t", "median_r", "mase_t_l1", "mase_r_l1"}) {
    auc[key] = {{"model", 0.1}, {"naive", 0.2}, {"points", 3}};
  }
  auc["mase_t_l1"]["model"] = mase_t[0] / 10;
  root["auc"] = auc;
  return root;
}

std::string write_run(const test::TempDir& dir, const std::string& name, const json& metrics) {
  test::write_file(dir.file(name + "/metrics.json"), metrics.dump(1));
  return dir.file(name);
}

// The hand-worked fixture: three runs over tau = 0.1, 0.2, 0.3.
//   MASE t:     A 0.50 0.40 0.35   B 0.60 0.38 0.30   C 0.70 0.45 n/a   (naive 1 1 1)
//   median e_t: A 0.30 0.20 0.10   B 0.25 0.20 0.12   C 0.40 0.30 n/a   (naive 0.8 0.7 0.6)
// Ranks by MASE t: 0.1: A1 B2 C3 naive4; 0.2: B1 A2 C3 naive4; 0.3: B1 A2 naive3 (C none):
// A and B swap between 0.1 and 0.2, nothing else flips. By median e_t: 0.1: B1 A2 C3 naive4;
// 0.2: A1 B1 (tie) C3 naive4; 0.3: A1 B2 naive3: B leads at 0.1 and A at 0.3, but the tie at
// 0.2 keeps both steps from being a strict swap, so no median flip.
struct Runs {
  test::TempDir dir;
  std::string a, b, c;
  Runs() {
    a = write_run(dir, "A", relative_metrics({0.50, 0.40, 0.35}, {0.30, 0.20, 0.10}));
    b = write_run(dir, "B", relative_metrics({0.60, 0.38, 0.30}, {0.25, 0.20, 0.12}));
    c = write_run(dir, "C", relative_metrics({0.70, 0.45, NAN}, {0.40, 0.30, NAN}));
  }
};

const CompareEntry& entry(const Comparison& c, const std::string& name) {
  for (const CompareEntry& e : c.entries) {
    if (e.name == name) return e;
  }
  throw std::runtime_error("no entry " + name);
}

// The message of the InputError that f throws ("" when it throws none).
template <typename F>
std::string input_error(F f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(CompetitionRanks, TiesShareTheBetterRankAndNaNIsUnranked) {
  EXPECT_EQ(competition_ranks({0.3, 0.1, 0.2}), (std::vector<int>{3, 1, 2}));
  EXPECT_EQ(competition_ranks({0.2, 0.1, 0.2, 0.5}), (std::vector<int>{2, 1, 2, 4}));
  EXPECT_EQ(competition_ranks({NAN, 0.4, 0.4}), (std::vector<int>{0, 1, 1}));
  EXPECT_EQ(competition_ranks({}), (std::vector<int>{}));
}

TEST(Compare, RanksPerThresholdByHand) {
  Runs runs;
  CompareOptions options;
  options.with_baselines = true;
  const Comparison c = load_comparison({runs.a, runs.b, runs.c + "/"}, options);
  ASSERT_EQ(c.entries.size(), 4u);
  EXPECT_EQ(c.entries[2].name, "C");  // the last component, trailing '/' or not
  EXPECT_EQ(c.entries[3].name, "naive");
  EXPECT_EQ(c.entries[3].run, "A");
  EXPECT_EQ(c.thresholds, (std::vector<double>{0.1, 0.2, 0.3}));
  EXPECT_EQ(entry(c, "A").rank_mase_t, (std::vector<int>{1, 2, 2}));
  EXPECT_EQ(entry(c, "B").rank_mase_t, (std::vector<int>{2, 1, 1}));
  EXPECT_EQ(entry(c, "C").rank_mase_t, (std::vector<int>{3, 3, 0}));
  EXPECT_EQ(entry(c, "naive").rank_mase_t, (std::vector<int>{4, 4, 3}));
  EXPECT_EQ(entry(c, "A").rank_median_t, (std::vector<int>{2, 1, 1}));
  EXPECT_EQ(entry(c, "B").rank_median_t, (std::vector<int>{1, 1, 2}));
  EXPECT_EQ(entry(c, "C").rank_median_t, (std::vector<int>{3, 3, 0}));
  EXPECT_EQ(entry(c, "naive").rank_median_t, (std::vector<int>{4, 4, 3}));
  EXPECT_DOUBLE_EQ(entry(c, "B").rows[1].mase_t, 0.38);
  EXPECT_DOUBLE_EQ(entry(c, "B").rows[1].median_r, 2.0);
  EXPECT_DOUBLE_EQ(entry(c, "B").rows[1].mase_r, 0.19);
  EXPECT_DOUBLE_EQ(entry(c, "B").counts[2], 40);
  EXPECT_DOUBLE_EQ(entry(c, "B").auc.mase_t, 0.06);
  EXPECT_DOUBLE_EQ(entry(c, "naive").auc.mase_t, 0.2);
}

TEST(Compare, FindsTheOneFlipAndWhichEntriesSwap) {
  Runs runs;
  CompareOptions options;
  options.with_baselines = true;
  const Comparison c = load_comparison({runs.a, runs.b, runs.c}, options);
  ASSERT_EQ(c.flips.size(), 1u);
  EXPECT_EQ(c.flips[0].metric, "mase_t");
  EXPECT_DOUBLE_EQ(c.flips[0].from, 0.1);
  EXPECT_DOUBLE_EQ(c.flips[0].to, 0.2);
  EXPECT_EQ(c.flips[0].better_before, "A");
  EXPECT_EQ(c.flips[0].better_after, "B");
}

// rpr score --translation direction runs: the translation error is an angle (median_t_deg).
json direction_metrics(const std::vector<double>& mase_t, const std::vector<double>& median_deg) {
  json root = relative_metrics(mase_t, median_deg);
  root["translation"] = "direction";
  for (json& row : root["rows"]) {
    for (const char* source : {"model", "naive"}) {
      json& m = row[source];
      m["median_t_deg"] = m["median_t"];
      m.erase("median_t");
    }
  }
  root["auc"]["median_t_deg"] = root["auc"]["median_t"];
  root["auc"].erase("median_t");
  return root;
}

TEST(Compare, DirectionRunsCompareByAngleAndNeverWithMetricOnes) {
  test::TempDir dir;
  const std::string a = write_run(dir, "A", direction_metrics({0.5, 0.4, 0.3}, {3, 2, 1}));
  const std::string b = write_run(dir, "B", direction_metrics({0.6, 0.3, 0.2}, {4, 1, 2}));
  const Comparison c = load_comparison({a, b}, CompareOptions{});
  EXPECT_TRUE(c.direction);
  EXPECT_DOUBLE_EQ(entry(c, "B").rows[1].median_t, 1.0);  // degrees
  EXPECT_EQ(entry(c, "A").rank_median_t, (std::vector<int>{1, 2, 1}));
  const std::string m = write_run(dir, "M", relative_metrics({0.5, 0.4, 0.3}, {0.3, 0.2, 0.1}));
  CompareOptions force;
  force.force = true;
  EXPECT_THAT(input_error([&] {
                load_comparison({a, m}, force);
              }),
              HasSubstr("translation errors in metres, but"));
}

TEST(Compare, WritesCsvJsonAndTheCard) {
  Runs runs;
  CompareOptions options;
  options.names = {"ours,theirs", "third"};
  options.with_baselines = true;
  const Comparison c = load_comparison({runs.a, runs.b, runs.c}, options);
  const std::string out = runs.dir.file("card");
  const ReportFiles files = write_compare_report(out, c, gnuplot_available());

  const std::string csv = read_file(out + "/compare.csv");
  EXPECT_THAT(csv, HasSubstr("threshold,entry,median_t,median_r,mase_t,mase_r,rank_mase_t,"
                             "rank_median_t\n0.1,ours,0.3,3,0.5,0.25,1,2\n"));
  EXPECT_THAT(csv, HasSubstr("0.2,theirs,0.2,2,0.38,0.19,1,1\n"));
  EXPECT_THAT(csv, HasSubstr("0.3,third,,,,,,\n"));
  EXPECT_THAT(csv, HasSubstr("0.3,naive,0.6,20,1,1,3,3\n"));

  const json j = json::parse(read_file(out + "/compare.json"));
  EXPECT_EQ(j["protocol"]["dataset"]["name"], "chess");
  EXPECT_EQ(j["rows"][1]["entries"]["theirs"]["rank_mase_t"], 1);
  EXPECT_TRUE(j["rows"][2]["entries"]["third"]["rank_mase_t"].is_null());
  EXPECT_EQ(j["flips"].size(), 1u);
  EXPECT_EQ(j["flips"][0]["better_after"], "theirs");

  const std::string card = read_file(out + "/compare.md");
  EXPECT_EQ(card, read_file(out + "/report.md"));
  EXPECT_EQ(files.markdown, out + "/report.md");
  EXPECT_THAT(card, HasSubstr("# Protocol card: chess, 4 entries (relative poses)"));
  EXPECT_THAT(card,
              HasSubstr("dataset: format `7scenes`, name `chess`, root `/data/7scenes/chess`"));
  EXPECT_THAT(card, HasSubstr("overlap: method `frustum`, near 0.1, far 3.0, grid_u 16"));
  EXPECT_THAT(card, HasSubstr("train (map) `TrainSplit.txt`, test `TestSplit.txt`"));
  EXPECT_THAT(card, HasSubstr("overlap thresholds tau: 0.1, 0.2, 0.3"));
  EXPECT_THAT(card, HasSubstr("| 0.2 | 0.4000 (2) | **0.3800 (1)** | 0.4500 (3) | 1.0000 (4) |"));
  EXPECT_THAT(card, HasSubstr("between 0.1 and 0.2 `ours` and `theirs` swap"));
  EXPECT_THAT(card, HasSubstr("by median e_t: no strict swap between consecutive thresholds"));
  EXPECT_THAT(card, Not(HasSubstr("Protocol differences")));
  if (gnuplot_available()) {
    EXPECT_TRUE(std::filesystem::file_size(out + "/plots/compare_errors.png") > 1000);
    EXPECT_TRUE(std::filesystem::file_size(out + "/plots/compare_auc.png") > 1000);
    EXPECT_THAT(card, HasSubstr("![AUC per entry](plots/compare_auc.png)"));
    EXPECT_TRUE(files.warnings.empty());
  }
}

TEST(Compare, AbsoluteRunsWithTheirBaselines) {
  test::TempDir dir;
  const auto absolute = [](double mase_t, double median_t) {
    json root;
    root["kind"] = "absolute";
    root["protocol"] = protocol("absolute");
    root["protocol"]["thresholds"] = {0.0, 0.5};
    const auto m = [](double mase, double median) {
      return json{{"queries", 10}, {"median_t", median},     {"mean_t", median}, {"median_r", 1.0},
                  {"mean_r", 1.0}, {"within_1cm_1deg", 0.0}, {"mase_t", mase},   {"mase_r", mase}};
    };
    for (double t : {0.0, 0.5}) {
      root["rows"].push_back({{"threshold", t},
                              {"queries", 10},
                              {"model", m(mase_t + t, median_t)},
                              {"model_predicted", m(mase_t + t, median_t)},
                              {"naive", m(1.0, 2.0)},
                              {"closest_map_frame", m(0.45, 0.5 - t)}});
    }
    json auc;
    for (const char* key : {"median_t", "median_r", "mase_t", "mase_r"}) {
      auc[key] = {{"model", mase_t}, {"naive", 1.0}, {"closest_map_frame", 0.4}};
    }
    root["auc"] = auc;
    return root;
  };
  const std::string a = write_run(dir, "hloc", absolute(0.2, 0.3));
  const std::string b = write_run(dir, "reloc3r", absolute(0.3, 0.1));
  CompareOptions options;
  options.with_baselines = true;
  const Comparison c = load_comparison({a, b}, options);
  EXPECT_EQ(c.kind, RunKind::kAbsolute);
  ASSERT_EQ(c.entries.size(), 4u);
  EXPECT_EQ(c.entries[3].name, "closest_map_frame");
  // MASE t at 0: hloc 0.2, reloc3r 0.3, naive 1, closest 0.45; at 0.5: 0.7, 0.8, 1, 0.45.
  EXPECT_EQ(entry(c, "closest_map_frame").rank_mase_t, (std::vector<int>{3, 1}));
  EXPECT_EQ(entry(c, "hloc").rank_mase_t, (std::vector<int>{1, 2}));
  EXPECT_EQ(entry(c, "reloc3r").rank_mase_t, (std::vector<int>{2, 3}));
  // Median e_t at 0: 0.3, 0.1, 2, 0.5; at 0.5: 0.3, 0.1, 2, 0.0.
  EXPECT_EQ(entry(c, "closest_map_frame").rank_median_t, (std::vector<int>{3, 1}));
  EXPECT_DOUBLE_EQ(entry(c, "closest_map_frame").auc.mase_t, 0.4);
  // MASE t: closest_map_frame passes both runs; median e_t: it passes both.
  ASSERT_EQ(c.flips.size(), 4u);
  EXPECT_EQ(c.flips[0].better_before, "hloc");
  EXPECT_EQ(c.flips[0].better_after, "closest_map_frame");
}

TEST(Compare, RefusesDifferentProtocolsListingEveryField) {
  Runs runs;
  json other = relative_metrics({0.6, 0.38, 0.3}, {0.25, 0.2, 0.12});
  other["protocol"]["dataset"]["name"] = "fire";
  other["protocol"]["overlap"]["far"] = 4.0;
  other["protocol"]["overlap"].erase("symmetric");
  const std::string fire = write_run(runs.dir, "fire", other);
  const std::string message = input_error([&] {
    load_comparison({runs.a, fire}, CompareOptions{});
  });
  EXPECT_THAT(message, HasSubstr("--force"));
  EXPECT_THAT(message, HasSubstr("dataset.name: 'chess' in A (" + runs.a +
                                 "/metrics.json), 'fire' in fire (" + fire + "/metrics.json)"));
  EXPECT_THAT(message, HasSubstr("overlap.far: 3.0 in A"));
  EXPECT_THAT(message, HasSubstr(", 4.0 in fire"));
  EXPECT_THAT(message, HasSubstr("overlap.symmetric: false in A"));
  EXPECT_THAT(message, HasSubstr(", (absent) in fire"));
  EXPECT_THAT(message, Not(HasSubstr("overlap.near")));

  json bare = relative_metrics({0.6, 0.38, 0.3}, {0.25, 0.2, 0.12});
  bare.erase("protocol");
  const std::string old = write_run(runs.dir, "old", bare);
  EXPECT_THAT(input_error([&] {
                load_comparison({runs.a, old}, CompareOptions{});
              }),
              HasSubstr("protocol: present in A"));
  EXPECT_THAT(input_error([&] {
                load_comparison({old, old + "/"}, CompareOptions{});
              }),
              HasSubstr("protocol: (absent) in old"));
}

TEST(Compare, ForcePrintsTheDifferencesInTheCard) {
  Runs runs;
  json other = relative_metrics({0.6, 0.38, 0.3}, {0.25, 0.2, 0.12});
  other["protocol"]["thresholds"] = {0.1, 0.25, 0.3};
  other["rows"][1]["threshold"] = 0.25;
  const std::string shifted = write_run(runs.dir, "shifted", other);
  CompareOptions options;
  options.force = true;
  const Comparison c = load_comparison({runs.a, shifted}, options);
  ASSERT_EQ(c.differences.size(), 1u);
  EXPECT_EQ(c.differences[0].field, "thresholds");
  EXPECT_EQ(c.thresholds, (std::vector<double>{0.1, 0.2, 0.25, 0.3}));
  EXPECT_EQ(entry(c, "shifted").rank_mase_t, (std::vector<int>{2, 0, 1, 1}));
  const std::string card = compare_markdown(c, {});
  EXPECT_THAT(card, HasSubstr("Protocol differences (compared with --force)"));
  EXPECT_THAT(card, HasSubstr("| thresholds | [0.1,0.2,0.3] | `shifted` | [0.1,0.25,0.3] |"));
}

TEST(Compare, BadInputsNameTheFileAndKey) {
  Runs runs;
  const CompareOptions none;
  EXPECT_THAT(input_error([&] { load_comparison({runs.a}, none); }),
              HasSubstr("at least 2 run directories, got 1"));
  const std::string empty = runs.dir.file("empty");
  std::filesystem::create_directories(empty);
  EXPECT_THAT(input_error([&] {
                load_comparison({runs.a, empty}, none);
              }),
              HasSubstr(empty + ": no metrics.json"));
  EXPECT_THAT(input_error([&] {
                load_comparison({runs.a, runs.dir.file("nowhere")}, none);
              }),
              HasSubstr("nowhere: not a directory"));

  test::write_file(runs.dir.file("broken/metrics.json"), "{\"rows\": [");
  EXPECT_THAT(input_error([&] {
                load_comparison({runs.a, runs.dir.file("broken")}, none);
              }),
              HasSubstr(runs.dir.file("broken/metrics.json") + ": not valid JSON"));

  json missing = relative_metrics({0.6, 0.38, 0.3}, {0.25, 0.2, 0.12});
  missing["rows"][1]["model"].erase("mase_t_l1");
  const std::string m = write_run(runs.dir, "missing", missing);
  EXPECT_THAT(input_error([&] {
                load_comparison({runs.a, m}, none);
              }),
              HasSubstr(m + "/metrics.json: key 'rows[1].model.mase_t_l1': expected a value, "
                            "found nothing"));

  json typed = relative_metrics({0.6, 0.38, 0.3}, {0.25, 0.2, 0.12});
  typed["rows"][2]["threshold"] = "0.3";
  const std::string t = write_run(runs.dir, "typed", typed);
  EXPECT_THAT(input_error([&] {
                load_comparison({runs.a, t}, none);
              }),
              HasSubstr("key 'rows[2].threshold': expected a number, found the string '0.3'"));

  json no_auc = relative_metrics({0.6, 0.38, 0.3}, {0.25, 0.2, 0.12});
  no_auc["auc"].erase("median_r");
  const std::string n = write_run(runs.dir, "no_auc", no_auc);
  EXPECT_THAT(input_error([&] {
                load_comparison({runs.a, n}, none);
              }),
              HasSubstr("key 'auc.median_r'"));

  CompareOptions names;
  names.names = {"x,y,z"};
  EXPECT_THAT(input_error([&] {
                load_comparison({runs.a, runs.b}, names);
              }),
              HasSubstr("--names gives 3 names for 2 run directories"));
  EXPECT_THAT(input_error([&] {
                load_comparison({runs.a, runs.a}, none);
              }),
              HasSubstr("two entries are named 'A'"));
}

TEST(CompareCommand, WritesTheCardEndToEnd) {
  Runs runs;
  const std::string out = runs.dir.file("out");
  const test::CommandResult ok =
      test::run_command(compare_main, "compare",
                        {runs.a, runs.b, "--out", out, "--names", "ours,theirs", "--quiet",
                         "--with-baselines", "--no-plots"});
  ASSERT_EQ(ok.code, 0) << ok.err;
  EXPECT_THAT(ok.out, HasSubstr("the MASE t ranking flips 1 times"));
  for (const char* file : {"compare.csv", "compare.json", "compare.md", "report.md"}) {
    EXPECT_TRUE(std::filesystem::exists(out + "/" + file)) << file;
  }
  EXPECT_THAT(read_file(out + "/compare.md"), HasSubstr("`ours` and `theirs` swap"));
}

TEST(CompareCommand, BadInputExitsOneAndWritesNothing) {
  Runs runs;
  json other = relative_metrics({0.6, 0.38, 0.3}, {0.25, 0.2, 0.12});
  other["protocol"]["dataset"]["root"] = "/elsewhere";
  const std::string moved = write_run(runs.dir, "moved", other);
  const std::string out = runs.dir.file("out");
  const test::CommandResult refused =
      test::run_command(compare_main, "compare", {runs.a, moved, "--out", out});
  EXPECT_EQ(refused.code, 1);
  EXPECT_THAT(refused.err, HasSubstr("dataset.root: '/data/7scenes/chess' in A"));
  EXPECT_FALSE(std::filesystem::exists(out));

  const test::CommandResult names = test::run_command(
      compare_main, "compare", {runs.a, runs.b, "--out", out, "--names", "only_one"});
  EXPECT_EQ(names.code, 1);
  EXPECT_THAT(names.err, HasSubstr("--names gives 1 names for 2"));
  EXPECT_FALSE(std::filesystem::exists(out));

  const test::CommandResult into_run =
      test::run_command(compare_main, "compare", {runs.a, runs.b, "--out", runs.a});
  EXPECT_EQ(into_run.code, 1);
  EXPECT_THAT(into_run.err, HasSubstr("is the compared run directory"));
  EXPECT_FALSE(std::filesystem::exists(runs.a + "/compare.csv"));

  const test::CommandResult forced = test::run_command(
      compare_main, "compare", {runs.a, moved, "--out", out, "--force", "--no-plots"});
  EXPECT_EQ(forced.code, 0) << forced.err;
  EXPECT_THAT(forced.err, HasSubstr("--force: protocol field dataset.root"));
  EXPECT_THAT(read_file(out + "/compare.md"),
              HasSubstr("| dataset.root | '/data/7scenes/chess' |"));
}

}  // namespace
}  // namespace rpr

namespace rpr {
namespace {

// The protocol rpr eval / rpr score record (protocol/protocol_record.h) holds the depth-overlap
// settings and the MASE reference, so rpr compare refuses to rank runs that differ in them.
TEST(CompareProtocol, DepthOverlapSettingsAndMaseReferenceAreCompared) {
  ProtocolRecord record;
  record.dataset.root = "/data/7scenes/chess";
  record.train_source = "TrainSplit.txt";
  record.test_source = "TestSplit.txt";
  record.thresholds = {0.1, 0.2, 0.3};
  record.mining.method = OverlapMethod::kDepth;
  ProtocolRecord other_depth = record;
  other_depth.mining.depth.stride = 3;
  ProtocolRecord other_mase = record;
  other_mase.mase_reference = MaseReference::kEvaluated;
  test::TempDir dir;
  const auto run = [&](const std::string& name, const ProtocolRecord& r) {
    json metrics = relative_metrics({0.5, 0.4, 0.3}, {0.3, 0.2, 0.1});
    metrics["protocol"] = protocol_json(r);
    return write_run(dir, name, metrics);
  };
  const std::string a = run("a", record), b = run("b", other_depth), c = run("c", other_mase);
  const std::string depth = input_error([&] { load_comparison({a, b}, CompareOptions{}); });
  EXPECT_THAT(depth, HasSubstr("overlap.depth.stride: 2 in a"));
  EXPECT_THAT(depth, HasSubstr("3 in b"));
  const std::string mase = input_error([&] { load_comparison({a, c}, CompareOptions{}); });
  EXPECT_THAT(mase, HasSubstr("mase_reference: 'train' in a"));
  EXPECT_THAT(mase, HasSubstr("'evaluated' in c"));
  // The same protocol compares; absolute runs record their naive model as the reference.
  EXPECT_NO_THROW(load_comparison({a, run("a2", record)}, CompareOptions{}));
  ProtocolRecord absolute = record;
  absolute.kind = "absolute";
  EXPECT_EQ(protocol_json(absolute)["mase_reference"], "mean_map_pose");
  // With the frustum method the depth settings do not enter the protocol.
  record.mining.method = OverlapMethod::kFrustum;
  EXPECT_FALSE(protocol_json(record)["overlap"].contains("depth"));
}

TEST(CompareRankBy, AnyMetricOfTheRowsRanksWithItsDirection) {
  test::TempDir dir;
  const auto run = [&](const std::string& name, const std::vector<double>& precision) {
    json metrics = relative_metrics({0.5, 0.4, 0.3}, {0.3, 0.2, 0.1});
    for (size_t i = 0; i < precision.size(); ++i) {
      metrics["rows"][i]["model"]["precision_25cm_5deg"] = precision[i];
      metrics["rows"][i]["naive"]["precision_25cm_5deg"] = 0.0;
    }
    metrics["auc"]["precision_25cm_5deg"] = {{"model", precision[0]}, {"naive", 0.0}};
    return write_run(dir, name, metrics);
  };
  const std::string a = run("a", {0.2, 0.5, 0.9}), b = run("b", {0.3, 0.4, 0.9});
  CompareOptions options;
  options.rank_metric = "precision_25cm_5deg";
  const Comparison c = load_comparison({a, b}, options);
  // Higher precision is better: b leads at 0.1, a at 0.2, a tie at 0.3.
  EXPECT_EQ(entry(c, "b").rank_ranked, (std::vector<int>{1, 2, 1}));
  EXPECT_EQ(entry(c, "a").rank_ranked, (std::vector<int>{2, 1, 1}));
  size_t flips = 0;
  for (const RankFlip& f : c.flips) flips += f.metric == "precision_25cm_5deg";
  EXPECT_EQ(flips, 1u);
  EXPECT_THAT(compare_csv(c), HasSubstr("precision_25cm_5deg,rank_precision_25cm_5deg"));
  // A metric the runs do not hold is an error naming the file and key.
  options.rank_metric = "pose_auc_10deg";
  EXPECT_THAT(input_error([&] {
                load_comparison({a, b}, options);
              }),
              HasSubstr("rows[0].model.pose_auc_10deg"));
}

}  // namespace
}  // namespace rpr
