#include "protocol/score.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <set>
#include <unordered_map>

#include "eval/relocalization.h"
#include "geometry/rotation.h"
#include "geometry/vector_angle.h"
#include "metrics/metrics.h"
#include "util/error.h"
#include "util/parallel.h"

namespace rpr {

namespace {

std::vector<std::string> path_components(const std::string& path) {
  std::vector<std::string> out;
  size_t start = 0;
  while (start <= path.size()) {
    size_t slash = path.find('/', start);
    if (slash == std::string::npos) slash = path.size();
    const std::string part = path.substr(start, slash - start);
    if (!part.empty() && part != ".") out.push_back(part);
    start = slash + 1;
  }
  return out;
}

// True when the shorter of a, b is a suffix of the longer, component by component.
bool suffix_match(const std::vector<std::string>& a, const std::vector<std::string>& b) {
  const size_t n = std::min(a.size(), b.size());
  if (n == 0) return false;
  return std::equal(a.end() - static_cast<long>(n), a.end(), b.end() - static_cast<long>(n));
}

bool has_extension(const std::string& name) {
  const size_t slash = name.find_last_of('/');
  const size_t dot = name.find_last_of('.');
  return dot != std::string::npos && (slash == std::string::npos || dot > slash);
}

}  // namespace

FrameNameIndex::FrameNameIndex(const std::vector<Frame>& frames, const std::string& root) {
  std::string prefix = root;
  while (!prefix.empty() && prefix.back() == '/') prefix.pop_back();
  prefix += '/';
  for (size_t i = 0; i < frames.size(); ++i) {
    const Frame& f = frames[i];
    names_.push_back(f.name);
    std::set<std::string> keys = {f.name};
    if (!has_extension(f.name)) keys.insert(f.name + ".color.png");
    if (f.image_path.rfind(prefix, 0) == 0) keys.insert(f.image_path.substr(prefix.size()));
    for (const std::string& key : keys) {
      std::vector<std::string> parts = path_components(key);
      if (parts.empty()) continue;
      const std::string last = parts.back();
      by_last_[last].push_back({std::move(parts), i});
    }
  }
}

std::optional<size_t> FrameNameIndex::find(const std::string& name,
                                           const std::string& where) const {
  const std::vector<std::string> parts = path_components(name);
  if (parts.empty()) return std::nullopt;
  const auto bucket = by_last_.find(parts.back());
  if (bucket == by_last_.end()) return std::nullopt;
  std::vector<size_t> found;
  for (const Key& key : bucket->second) {
    if (suffix_match(key.components, parts) &&
        std::find(found.begin(), found.end(), key.frame) == found.end()) {
      found.push_back(key.frame);
    }
  }
  if (found.empty()) return std::nullopt;
  if (found.size() > 1) {
    std::string list;
    for (size_t k = 0; k < found.size() && k < 5; ++k) {
      list += (k ? ", " : "") + names_[found[k]];
    }
    throw InputError(str_cat(where, ": name '", name, "' matches ", found.size(), " frames (", list,
                             "); give a longer path to tell them apart"));
  }
  return found.front();
}

uint32_t frame_index_u32(size_t index, const std::string& what) {
  if (index > std::numeric_limits<uint32_t>::max()) {
    throw InputError(str_cat(what, ": frame index ", index, " does not fit the 32-bit index of ",
                             "pair and prediction files (at most ",
                             std::numeric_limits<uint32_t>::max(), ")"));
  }
  return static_cast<uint32_t>(index);
}

RelativeConvention parse_relative_convention(const std::string& text) {
  if (text == "anchor_from_query") return RelativeConvention::kAnchorFromQuery;
  if (text == "query_from_anchor") return RelativeConvention::kQueryFromAnchor;
  throw ConfigError(
      str_cat("convention must be anchor_from_query or query_from_anchor (got '", text, "')"));
}

std::string to_string(RelativeConvention convention) {
  return convention == RelativeConvention::kAnchorFromQuery ? "anchor_from_query"
                                                            : "query_from_anchor";
}

namespace {

// Index of `name` in `expected` (the split it must be in); the error names the other split
// when the frame is there instead.
size_t resolve_name(const FrameNameIndex& expected, const FrameNameIndex& other,
                    const std::string& name, const std::string& role,
                    const std::string& expected_split, const std::string& other_split,
                    const std::string& where) {
  if (const std::optional<size_t> i = expected.find(name, where)) return *i;
  if (other.find(name, where)) {
    throw InputError(str_cat(where, ": ", role, " '", name, "' is a ", other_split,
                             " frame; expected a ", expected_split, " frame"));
  }
  throw InputError(str_cat(where, ": ", role, " '", name, "' matches no frame of the dataset"));
}

}  // namespace

ResolvedPredictions resolve_predictions(const PoseFile& file, const std::vector<Frame>& map,
                                        const std::vector<Frame>& queries, const std::string& root,
                                        RelativeConvention convention, bool skip_invalid) {
  const FrameNameIndex map_index(map, root);
  const FrameNameIndex query_index(queries, root);
  const bool relative = file.format == PoseFileFormat::kRelative;
  if (!map.empty()) frame_index_u32(map.size() - 1, "the train split's last frame");
  if (!queries.empty()) frame_index_u32(queries.size() - 1, "the test split's last frame");
  // The names resolve in parallel (a million-line file is rpr score's input); duplicates and
  // errors are then taken in file order, so the error thrown is the earliest line's.
  struct Names {
    size_t first = 0, second = 0;
    std::string error;
  };
  std::vector<Names> names(file.entries.size());
  parallel_for(names.size(), 0, 4096, [&](size_t begin, size_t end, int) {
    for (size_t i = begin; i < end; ++i) {
      const PoseEntry& e = file.entries[i];
      try {
        if (relative) {
          names[i].first =
              resolve_name(map_index, query_index, e.first, "anchor", "train", "test", e.where);
          names[i].second =
              resolve_name(query_index, map_index, e.second, "query", "test", "train", e.where);
        } else {
          names[i].second =
              resolve_name(query_index, map_index, e.first, "query", "test", "train", e.where);
        }
      } catch (const InputError& error) {
        names[i].error = error.what();
      }
    }
  });
  ResolvedPredictions out;
  out.invalid = file.invalid;
  std::unordered_map<uint64_t, size_t> seen;  // (anchor or 0, query) -> entry
  seen.reserve(file.entries.size());
  for (size_t i = 0; i < file.entries.size(); ++i) {
    const PoseEntry& e = file.entries[i];
    try {
      if (!names[i].error.empty()) throw InputError(names[i].error);
      const size_t a = names[i].first, q = names[i].second;
      const auto anchor = static_cast<uint32_t>(a);  // both splits fit uint32 (checked above)
      const auto query = static_cast<uint32_t>(q);
      const auto [it, fresh] = seen.emplace((uint64_t{anchor} << 32) | query, i);
      if (!fresh) {
        const std::string& earlier = file.entries[it->second].where;
        throw InputError(relative ? str_cat(e.where, ": pair (", map[a].name, ", ", queries[q].name,
                                            ") already predicted at ", earlier)
                                  : str_cat(e.where, ": query '", queries[q].name,
                                            "' already predicted at ", earlier));
      }
      if (relative) {
        RelativePrediction p;
        p.anchor = anchor;
        p.query = query;
        p.anchor_from_query =
            convention == RelativeConvention::kAnchorFromQuery ? e.pose : e.pose.inverse();
        p.confidence = e.confidence;
        out.relative.push_back(p);
      } else {
        out.absolute.push_back({q, e.pose, e.confidence});
      }
    } catch (const InputError& error) {
      if (!skip_invalid) throw;
      out.invalid.push_back(error.what());
    }
  }
  return out;
}

RelativeJoin join_relative(const PairSet& truth, const std::vector<RelativePrediction>& predicted,
                           const NaivePrediction& naive) {
  std::unordered_map<uint64_t, size_t> index;  // (anchor << 32 | query) -> prediction
  index.reserve(predicted.size());
  for (size_t i = 0; i < predicted.size(); ++i) {
    index[(uint64_t{predicted[i].anchor} << 32) | predicted[i].query] = i;
  }
  RelativeJoin join;
  std::vector<bool> used(predicted.size(), false);
  std::vector<double> e_t, e_r, inv_t, inv_r;
  const size_t expected = std::min(predicted.size(), truth.pairs.size());
  for (std::vector<double>* v : {&e_t, &e_r, &inv_t, &inv_r}) v->reserve(expected);
  join.predictions.reserve(expected);
  join.confidence.reserve(expected);
  join.missing.reserve(truth.pairs.size() - expected);
  const Rigid3 naive_pose = canonical_pose(naive.as_pose());
  for (const PairRecord& record : truth.pairs) {
    const auto it = index.find((uint64_t{record.anchor} << 32) | record.query);
    if (it == index.end()) {
      join.missing.push_back(record);
      continue;
    }
    used[it->second] = true;
    PairPrediction p;
    p.anchor = record.anchor;
    p.query = record.query;
    p.score = record.score;
    p.truth = canonical_pose(record.anchor_from_query());
    p.model = canonical_pose(predicted[it->second].anchor_from_query);
    p.naive = naive_pose;
    e_t.push_back(translation_error(p.truth, p.model));
    e_r.push_back(rotation_error_deg(p.truth, p.model));
    const Rigid3 inverted = p.model.inverse();
    inv_t.push_back(translation_error(p.truth, inverted));
    inv_r.push_back(rotation_error_deg(p.truth, inverted));
    join.predictions.push_back(p);
    join.confidence.push_back(predicted[it->second].confidence);
  }
  join.outside = static_cast<size_t>(std::count(used.begin(), used.end(), false));
  join.median_t = median(e_t);
  join.median_r = median(e_r);
  join.inverted_median_t = median(inv_t);
  join.inverted_median_r = median(inv_r);
  return join;
}

TranslationMode parse_translation_mode(const std::string& text) {
  if (text == "metric") return TranslationMode::kMetric;
  if (text == "direction") return TranslationMode::kDirection;
  throw ConfigError(str_cat("translation must be metric or direction (got '", text, "')"));
}

std::string to_string(TranslationMode mode) {
  return mode == TranslationMode::kMetric ? "metric" : "direction";
}

std::string translation_unit(TranslationMode mode) {
  return mode == TranslationMode::kMetric ? "m" : "deg";
}

void check_translation_mode(TranslationMode mode, PoseFileFormat format, const std::string& file) {
  if (mode == TranslationMode::kDirection && format == PoseFileFormat::kAbsolute) {
    throw InputError(str_cat(
        file,
        ": --translation direction scores relative files only; an absolute pose's camera centre "
        "has no direction by itself. A method without metric scale estimates each query "
        "relative to a map frame: write its predictions as a relative file (anchor query qw qx "
        "qy qz tx ty tz) with that map frame as the anchor"));
  }
}

double direction_error_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double epsilon) {
  if (!(a.norm() >= epsilon) || !(b.norm() >= epsilon)) return NAN;
  return vector_angle_deg(a, b);
}

std::vector<std::pair<double, double>> direction_within(
    const std::vector<std::pair<double, double>>& thresholds) {
  std::set<double> degrees;
  for (const auto& [metres, d] : thresholds) degrees.insert(d);
  std::vector<std::pair<double, double>> out;
  out.reserve(degrees.size());
  for (const double d : degrees) out.emplace_back(d, d);
  return out;
}

std::vector<MetricDefinition> relative_metric_definitions(const MetricOptions& metrics,
                                                          TranslationMode mode) {
  if (mode == TranslationMode::kMetric) return metric_definitions(metrics);
  MetricOptions direction = metrics;
  direction.thresholds = direction_within(metrics.thresholds);
  std::vector<MetricDefinition> defs = metric_definitions(direction);
  size_t within = 0;
  for (MetricDefinition& d : defs) {
    if (d.key == "median_t" || d.key == "mean_t") {
      d.key += "_deg";
      d.label += " (direction angle)";
      d.unit = "deg";
    } else if (d.key.rfind("within_", 0) == 0) {
      const double deg = direction.thresholds[within++].second;
      d.key = str_cat("within_", deg, "deg_", deg, "deg");
      d.label = str_cat("within ", deg, " deg (t direction), ", deg, " deg (R)");
    } else if (d.key.rfind("mape_t", 0) == 0 || d.key.rfind("mapse_t", 0) == 0) {
      d.label += " (n/a for directions)";
    } else if (d.key.rfind("mase_t", 0) == 0) {
      d.label += " (direction angle)";
    }
  }
  return defs;
}

bool other_convention_fits_better(double median_t, double median_r, double inverted_median_t,
                                  double inverted_median_r) {
  const auto drops = [](double given, double inverted) {
    return std::isfinite(given) && std::isfinite(inverted) && inverted * 5.0 < given;
  };
  return drops(median_t, inverted_median_t) || drops(median_r, inverted_median_r);
}

}  // namespace rpr
