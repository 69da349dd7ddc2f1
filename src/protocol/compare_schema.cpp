// rpr compare: reading a run's metrics.json (the schema of protocol/compare.h).

#include "protocol/compare.h"
#include "protocol/compare_internal.h"
#include "util/error.h"
#include "util/files.h"

namespace rpr {

using nlohmann::json;

namespace {

constexpr const char* kMetricsFile = "metrics.json";

// The keys of the four compared metrics in a run's rows and AUCs, in CompareMetrics order.
struct MetricKeys {
  const char* median_t;
  const char* median_r;
  const char* mase_t;
  const char* mase_r;
};

// `direction`: rpr score --translation direction, whose translation error is an angle
// (median_t_deg).
MetricKeys metric_keys(RunKind kind, bool direction) {
  const char* median_t = direction ? "median_t_deg" : "median_t";
  if (kind == RunKind::kAbsolute) return {median_t, "median_r", "mase_t", "mase_r"};
  return {median_t, "median_r", "mase_t_l1", "mase_r_l1"};
}

}  // namespace

std::vector<std::string> baseline_sources(RunKind kind) {
  if (kind == RunKind::kAbsolute) return {"naive", "closest_map_frame"};
  return {"naive"};
}

namespace {

std::string json_type_text(const json& value) {
  if (value.is_null()) return "null";
  if (value.is_boolean()) return "a boolean";
  if (value.is_number()) return "a number";
  if (value.is_string()) return "the string '" + value.get<std::string>() + "'";
  if (value.is_array()) return "an array";
  return "an object";
}

}  // namespace

[[noreturn]] void bad_key(const std::string& file, const std::string& key,
                          const std::string& expected, const json* found) {
  throw InputError(str_cat(file, ": key '", key, "': expected ", expected, ", found ",
                           found ? json_type_text(*found) : "nothing (the key is missing)"));
}

std::string key_path(const std::string& parent, const std::string& child) {
  return parent.empty() ? child : parent + "." + child;
}

namespace {

// object[name], which must exist; `parent` is the object's own key path.
const json& member(const json& object, const std::string& name, const std::string& file,
                   const std::string& parent) {
  const auto it = object.find(name);
  if (it == object.end()) bad_key(file, key_path(parent, name), "a value", nullptr);
  return *it;
}

const json& object_member(const json& object, const std::string& name, const std::string& file,
                          const std::string& parent) {
  const json& value = member(object, name, file, parent);
  if (!value.is_object()) bad_key(file, key_path(parent, name), "an object", &value);
  return value;
}

// A metric value: a number, or null for "no value" (NaN).
double metric_value(const json& object, const std::string& name, const std::string& file,
                    const std::string& parent) {
  const json& value = member(object, name, file, parent);
  if (value.is_null()) return NAN;
  if (!value.is_number()) bad_key(file, key_path(parent, name), "a number or null", &value);
  return value.get<double>();
}

CompareMetrics read_metrics(const json& object, const MetricKeys& keys, const std::string& file,
                            const std::string& parent, const std::string& rank_metric) {
  CompareMetrics m;
  if (!rank_metric.empty()) m.ranked = metric_value(object, rank_metric, file, parent);
  m.median_t = metric_value(object, keys.median_t, file, parent);
  m.median_r = metric_value(object, keys.median_r, file, parent);
  m.mase_t = metric_value(object, keys.mase_t, file, parent);
  m.mase_r = metric_value(object, keys.mase_r, file, parent);
  return m;
}

CompareMetrics read_auc(const json& auc, const MetricKeys& keys, const std::string& source,
                        const std::string& file, const std::string& rank_metric) {
  const auto one = [&](const char* key) {
    return metric_value(object_member(auc, key, file, "auc"), source, file, key_path("auc", key));
  };
  CompareMetrics m;
  m.median_t = one(keys.median_t);
  m.median_r = one(keys.median_r);
  m.mase_t = one(keys.mase_t);
  m.mase_r = one(keys.mase_r);
  if (!rank_metric.empty()) m.ranked = one(rank_metric.c_str());
  return m;
}

json parse_metrics_file(const std::string& dir, const std::string& path) {
  if (!is_directory(dir)) {
    throw InputError(
        str_cat(dir, ": not a directory (expected a run directory of rpr eval or rpr score)"));
  }
  if (!is_file(path)) {
    throw InputError(str_cat(dir, ": no ", kMetricsFile,
                             " (expected a run directory of rpr eval or rpr score)"));
  }
  json root;
  try {
    root = json::parse(read_file(path));
  } catch (const json::parse_error& e) {
    throw InputError(str_cat(path, ": not valid JSON (", e.what(), ")"));
  }
  if (!root.is_object()) bad_key(path, "(top level)", "an object", &root);
  return root;
}

}  // namespace

CompareRun read_compare_run(const std::string& dir, const std::string& name,
                            const std::string& rank_metric) {
  CompareRun run;
  run.dir = dir;
  run.path = join_path(dir, kMetricsFile);
  run.name = name;
  const std::string& file = run.path;
  const json root = parse_metrics_file(dir, file);

  if (const auto it = root.find("kind"); it != root.end()) {
    if (!it->is_string() || (*it != "relative" && *it != "absolute")) {
      bad_key(file, "kind", "\"relative\" or \"absolute\"", &*it);
    }
    run.kind = *it == "absolute" ? RunKind::kAbsolute : RunKind::kRelative;
  }
  if (const auto it = root.find("scene"); it != root.end() && it->is_string()) run.scene = *it;
  if (const auto it = root.find("translation"); it != root.end()) {
    if (!it->is_string() || (*it != "metric" && *it != "direction")) {
      bad_key(file, "translation", "\"metric\" or \"direction\"", &*it);
    }
    run.direction = *it == "direction";
  }
  if (const auto it = root.find("protocol"); it != root.end() && !it->is_null()) {
    if (!it->is_object()) bad_key(file, "protocol", "an object", &*it);
    run.protocol = *it;
  }

  const json& rows = member(root, "rows", file, "");
  if (!rows.is_array() || rows.empty()) bad_key(file, "rows", "a non-empty array", &rows);
  const MetricKeys keys = metric_keys(run.kind, run.direction);
  const char* count_key = run.kind == RunKind::kAbsolute ? "queries" : "pairs";
  run.entries.push_back({"model", {}, {}});
  for (const std::string& source : baseline_sources(run.kind)) {
    if (rows[0].is_object() && rows[0].contains(source)) run.entries.push_back({source, {}, {}});
  }
  for (size_t i = 0; i < rows.size(); ++i) {
    const std::string row_key = str_cat("rows[", i, "]");
    const json& row = rows[i];
    if (!row.is_object()) bad_key(file, row_key, "an object", &row);
    const json& threshold = member(row, "threshold", file, row_key);
    if (!threshold.is_number()) {
      bad_key(file, key_path(row_key, "threshold"), "a number", &threshold);
    }
    const double t = threshold.get<double>();
    if (!std::isfinite(t) || (!run.thresholds.empty() && t <= run.thresholds.back())) {
      throw InputError(str_cat(file, ": key '", row_key, ".threshold': ", t,
                               " is not a finite threshold above the previous row's (",
                               run.thresholds.empty() ? NAN : run.thresholds.back(), ")"));
    }
    run.thresholds.push_back(t);
    const auto count = row.find(count_key);
    run.counts.push_back(count != row.end() && count->is_number() ? count->get<double>() : NAN);
    for (RunEntry& entry : run.entries) {
      const std::string entry_key = key_path(row_key, entry.source);
      entry.rows.push_back(read_metrics(object_member(row, entry.source, file, row_key), keys, file,
                                        entry_key, rank_metric));
    }
  }
  const json& auc = object_member(root, "auc", file, "");
  for (RunEntry& entry : run.entries) {
    entry.auc = read_auc(auc, keys, entry.source, file, rank_metric);
  }
  return run;
}

}  // namespace rpr
