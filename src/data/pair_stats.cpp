#include "data/pair_stats.h"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace rpr {

double subspace_diameter(const std::vector<double>& norms) {
  if (norms.empty()) return NAN;
  double sum = 0.0;
  for (double n : norms) sum += n;
  const double mean = sum / norms.size();
  double squares = 0.0;
  for (double n : norms) squares += (n - mean) * (n - mean);
  return mean + 2.0 * std::sqrt(squares / norms.size());
}

std::vector<double> default_thresholds() {
  std::vector<double> t;
  for (int k = 1; k <= 9; ++k) t.push_back(k / 10.0);
  return t;
}

int overlap_bin(float score) {
  const int bin = static_cast<int>(std::floor(static_cast<double>(score) * 10.0));
  return std::min(std::max(bin, 0), 9);
}

PairStats compute_pair_stats(const PairSet& set, const std::vector<double>& thresholds) {
  PairStats stats;
  stats.scene = set.info.scene;
  stats.total = set.pairs.size();
  stats.thresholds = thresholds;
  std::vector<std::vector<double>> norms(thresholds.size());
  for (const PairRecord& p : set.pairs) {
    if (!(p.score > 0)) continue;
    ++stats.bins[overlap_bin(p.score)];
    const double t = p.translation_norm();
    for (size_t k = 0; k < thresholds.size(); ++k) {
      if (static_cast<double>(p.score) >= thresholds[k]) norms[k].push_back(t);
    }
  }
  for (size_t k = 0; k < thresholds.size(); ++k) {
    stats.count_at.push_back(norms[k].size());
    double sum = 0.0;
    for (double n : norms[k]) sum += n;
    stats.mean_t_at.push_back(norms[k].empty() ? NAN : sum / norms[k].size());
    stats.diameter_at.push_back(subspace_diameter(norms[k]));
  }
  return stats;
}

namespace {

std::string bin_label(int b) {
  char buffer[32];
  if (b == 0) return "[0+,0.1)";
  if (b == 9) return "[0.9,1.0]";
  std::snprintf(buffer, sizeof(buffer), "[%.1f,%.1f)", b / 10.0, (b + 1) / 10.0);
  return buffer;
}

std::string format_number(double value, int decimals) {
  if (!std::isfinite(value)) return "n/a";
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.*f", decimals, value);
  return buffer;
}

std::string format_tau(double tau) { return format_number(tau, 2); }

}  // namespace

std::string bins_csv(const std::vector<PairStats>& stats) {
  std::ostringstream out;
  out << "scene,total";
  for (int b = 0; b < 10; ++b) out << ',' << '"' << bin_label(b) << '"';
  out << '\n';
  for (const PairStats& s : stats) {
    out << s.scene << ',' << s.total;
    for (uint64_t c : s.bins) out << ',' << c;
    out << '\n';
  }
  return out.str();
}

std::string bins_markdown(const std::vector<PairStats>& stats) {
  std::ostringstream out;
  out << "| scene | total |";
  for (int b = 0; b < 10; ++b) out << ' ' << bin_label(b) << " |";
  out << "\n|---|---:|";
  for (int b = 0; b < 10; ++b) out << "---:|";
  out << '\n';
  for (const PairStats& s : stats) {
    out << "| " << s.scene << " | " << s.total << " |";
    for (uint64_t c : s.bins) out << ' ' << c << " |";
    out << '\n';
  }
  return out.str();
}

std::string diameter_csv(const std::vector<PairStats>& stats) {
  std::ostringstream out;
  out << "scene,quantity";
  if (!stats.empty()) {
    for (double tau : stats.front().thresholds) out << ",tau_" << format_tau(tau);
  }
  out << '\n';
  for (const PairStats& s : stats) {
    out << s.scene << ",diameter_m";
    for (double d : s.diameter_at) out << ',' << format_number(d, 6);
    out << '\n' << s.scene << ",pairs";
    for (uint64_t c : s.count_at) out << ',' << c;
    out << '\n';
  }
  return out.str();
}

std::string diameter_markdown(const std::vector<PairStats>& stats) {
  std::ostringstream out;
  out << "Subspace diameter (mean |t| + 2 std |t|, metres) of the pairs with overlap >= tau; "
         "pair count in parentheses.\n\n| scene |";
  if (!stats.empty()) {
    for (double tau : stats.front().thresholds) out << " tau " << format_tau(tau) << " |";
  }
  out << "\n|---|";
  if (!stats.empty()) {
    for (size_t k = 0; k < stats.front().thresholds.size(); ++k) out << "---:|";
  }
  out << '\n';
  for (const PairStats& s : stats) {
    out << "| " << s.scene << " |";
    for (size_t k = 0; k < s.diameter_at.size(); ++k) {
      out << ' ' << format_number(s.diameter_at[k], 3) << " (" << s.count_at[k] << ") |";
    }
    out << '\n';
  }
  return out.str();
}

}  // namespace rpr
