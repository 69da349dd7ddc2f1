#include "data/pair_compare.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <numeric>
#include <sstream>

#include "util/error.h"
#include "util/files.h"

namespace rpr {

double pearson_correlation(const std::vector<double>& x, const std::vector<double>& y) {
  const size_t n = x.size();
  if (n != y.size() || n < 2) return NAN;
  const double mx = std::accumulate(x.begin(), x.end(), 0.0) / n;
  const double my = std::accumulate(y.begin(), y.end(), 0.0) / n;
  double sxy = 0.0, sxx = 0.0, syy = 0.0;
  for (size_t i = 0; i < n; ++i) {
    sxy += (x[i] - mx) * (y[i] - my);
    sxx += (x[i] - mx) * (x[i] - mx);
    syy += (y[i] - my) * (y[i] - my);
  }
  if (!(sxx > 0 && syy > 0)) return NAN;
  return sxy / std::sqrt(sxx * syy);
}

std::vector<double> average_ranks(const std::vector<double>& values) {
  std::vector<size_t> order(values.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return values[a] < values[b]; });
  std::vector<double> ranks(values.size());
  for (size_t start = 0; start < order.size();) {
    size_t end = start + 1;
    while (end < order.size() && values[order[end]] == values[order[start]]) ++end;
    const double rank = 0.5 * (start + 1 + end);  // mean of ranks start+1 .. end
    for (size_t k = start; k < end; ++k) ranks[order[k]] = rank;
    start = end;
  }
  return ranks;
}

double spearman_correlation(const std::vector<double>& x, const std::vector<double>& y) {
  if (x.size() != y.size()) return NAN;
  return pearson_correlation(average_ranks(x), average_ranks(y));
}

namespace {

std::vector<size_t> sorted_order(const std::vector<PairRecord>& pairs) {
  std::vector<size_t> order(pairs.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::sort(order.begin(), order.end(), [&](size_t x, size_t y) {
    const PairRecord& a = pairs[x];
    const PairRecord& b = pairs[y];
    return a.anchor != b.anchor ? a.anchor < b.anchor : a.query < b.query;
  });
  return order;
}

bool unfiltered(const PairSetInfo& info) { return info.min_score <= 0 && info.max_score >= 1; }

std::string format(double value, int decimals = 4) {
  if (!std::isfinite(value)) return "n/a";
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.*f", decimals, value);
  return buffer;
}

int bin_of(float score) {
  return std::min(std::max(static_cast<int>(std::floor(score * 10.0)), 0), 9);
}

}  // namespace

PairComparison compare_pair_sets(const PairSet& a, const PairSet& b, const std::string& label_a,
                                 const std::string& label_b, const std::string& file_a,
                                 const std::string& file_b) {
  const PairSetInfo& ia = a.info;
  const PairSetInfo& ib = b.info;
  if (ia.anchor_names != ib.anchor_names || ia.query_names != ib.query_names) {
    throw InputError(str_cat(file_a, " and ", file_b, " were not mined on the same frames (scene '",
                             ia.scene, "' ", ia.anchor_split, " x ", ia.query_split, ", ",
                             ia.anchor_names.size(), " x ", ia.query_names.size(),
                             " frames vs scene '", ib.scene, "' ", ib.anchor_split, " x ",
                             ib.query_split, ", ", ib.anchor_names.size(), " x ",
                             ib.query_names.size(), "); compare pair files of one split"));
  }
  PairComparison c;
  c.label_a = label_a;
  c.label_b = label_b;
  c.union_join = unfiltered(ia) && unfiltered(ib);
  const std::vector<size_t> oa = sorted_order(a.pairs);
  const std::vector<size_t> ob = sorted_order(b.pairs);
  std::vector<double> both_a, both_b;
  size_t i = 0, j = 0;
  auto emit = [&](uint32_t anchor, uint32_t query, float sa, float sb) {
    c.anchor.push_back(anchor);
    c.query.push_back(query);
    c.score_a.push_back(sa);
    c.score_b.push_back(sb);
  };
  while (i < oa.size() || j < ob.size()) {
    const PairRecord* ra = i < oa.size() ? &a.pairs[oa[i]] : nullptr;
    const PairRecord* rb = j < ob.size() ? &b.pairs[ob[j]] : nullptr;
    const bool a_first = ra && (!rb || ra->anchor < rb->anchor ||
                                (ra->anchor == rb->anchor && ra->query < rb->query));
    const bool same = ra && rb && ra->anchor == rb->anchor && ra->query == rb->query;
    if (same) {
      ++c.both;
      both_a.push_back(ra->score);
      both_b.push_back(rb->score);
      emit(ra->anchor, ra->query, ra->score, rb->score);
      ++i;
      ++j;
    } else if (a_first) {
      ++c.only_a;
      if (c.union_join) emit(ra->anchor, ra->query, ra->score, 0.0f);
      ++i;
    } else {
      ++c.only_b;
      if (c.union_join) emit(rb->anchor, rb->query, 0.0f, rb->score);
      ++j;
    }
  }
  const std::vector<double> xa(c.score_a.begin(), c.score_a.end());
  const std::vector<double> xb(c.score_b.begin(), c.score_b.end());
  c.pearson = pearson_correlation(xa, xb);
  c.spearman = spearman_correlation(xa, xb);
  c.pearson_both = pearson_correlation(both_a, both_b);
  c.spearman_both = spearman_correlation(both_a, both_b);
  std::array<double, 10> sums{};
  for (size_t k = 0; k < c.score_a.size(); ++k) {
    const int bin = bin_of(c.score_a[k]);
    ++c.bin_count[bin];
    sums[bin] += c.score_b[k];
  }
  for (int bin = 0; bin < 10; ++bin) {
    c.bin_mean_b[bin] = c.bin_count[bin] ? sums[bin] / c.bin_count[bin] : NAN;
  }
  return c;
}

std::string comparison_markdown(const PairComparison& c) {
  std::ostringstream out;
  out << "Overlap scores compared: A = " << c.label_a << ", B = " << c.label_b << "\n\n"
      << "| pairs in both | only in A | only in B | joined rows | Pearson r | Spearman rho | "
         "Pearson r (both) | Spearman rho (both) |\n"
      << "|---:|---:|---:|---:|---:|---:|---:|---:|\n"
      << "| " << c.both << " | " << c.only_a << " | " << c.only_b << " | " << c.score_a.size()
      << (c.union_join ? " (union, absent = 0)" : " (intersection)") << " | " << format(c.pearson)
      << " | " << format(c.spearman) << " | " << format(c.pearson_both) << " | "
      << format(c.spearman_both) << " |\n\n"
      << "Mean " << c.label_b << " score per " << c.label_a << " score bin\n\n| " << c.label_a
      << " bin | pairs | mean " << c.label_b << " |\n|---|---:|---:|\n";
  for (int bin = 0; bin < 10; ++bin) {
    char label[32];
    std::snprintf(label, sizeof(label), bin == 9 ? "[%.1f,%.1f]" : "[%.1f,%.1f)", bin / 10.0,
                  (bin + 1) / 10.0);
    out << "| " << label << " | " << c.bin_count[bin] << " | " << format(c.bin_mean_b[bin], 3)
        << " |\n";
  }
  return out.str();
}

std::string comparison_json(const PairComparison& c) {
  auto number = [](double value) -> nlohmann::json {
    return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
  };
  nlohmann::json bins = nlohmann::json::array();
  for (int bin = 0; bin < 10; ++bin) {
    bins.push_back({{"low", bin / 10.0},
                    {"high", (bin + 1) / 10.0},
                    {"pairs", c.bin_count[bin]},
                    {"mean_b", number(c.bin_mean_b[bin])}});
  }
  const nlohmann::json j{{"a", c.label_a},
                         {"b", c.label_b},
                         {"pairs_both", c.both},
                         {"pairs_only_a", c.only_a},
                         {"pairs_only_b", c.only_b},
                         {"join", c.union_join ? "union" : "intersection"},
                         {"rows", c.score_a.size()},
                         {"pearson", number(c.pearson)},
                         {"spearman", number(c.spearman)},
                         {"pearson_both", number(c.pearson_both)},
                         {"spearman_both", number(c.spearman_both)},
                         {"bins_of_a", bins}};
  return j.dump(1) + "\n";
}

void write_comparison_csv(const std::string& path, const PairComparison& c,
                          const PairSetInfo& info) {
  AtomicFile file(path, false);
  std::ostream& out = file.stream();
  out << "anchor,query,anchor_name,query_name,score_" << c.label_a << ",score_" << c.label_b
      << '\n';
  char buffer[64];
  for (size_t k = 0; k < c.score_a.size(); ++k) {
    std::snprintf(buffer, sizeof(buffer), ",%.6g,%.6g\n", c.score_a[k], c.score_b[k]);
    out << c.anchor[k] << ',' << c.query[k] << ',' << info.anchor_names[c.anchor[k]] << ','
        << info.query_names[c.query[k]] << buffer;
  }
  file.commit();
}

}  // namespace rpr
