#include "data/pair_plots.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "util/error.h"
#include "util/files.h"
#include "util/gnuplot.h"

namespace rpr {

namespace {

std::string number(double value) {
  if (!std::isfinite(value)) return "n/a";
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.3f", value);
  return buffer;
}

}  // namespace

std::string plot_overlap_histogram(const std::vector<PairStats>& stats, const std::string& dir,
                                   const std::string& stem) {
  if (stats.empty()) throw InputError("overlap histogram: no pair statistics to plot");
  ensure_directory(dir);
  std::ostringstream data;
  data << "bin";
  for (const PairStats& s : stats) data << '\t' << gnuplot_quote(s.scene);
  data << '\n';
  for (int b = 0; b < 10; ++b) {
    char label[32];
    std::snprintf(label, sizeof(label), "%.1f-%.1f", b / 10.0, (b + 1) / 10.0);
    data << label;
    for (const PairStats& s : stats) data << '\t' << s.bins[b];
    data << '\n';
  }
  const std::string dat = stem + ".dat";
  const std::string png = stem + ".png";
  write_text_atomic(join_path(dir, dat), data.str());
  std::ostringstream script;
  script << "set terminal pngcairo noenhanced size 1000,600 font 'sans,11'\n"
         << "set output " << gnuplot_quote(png) << "\n"
         << "set title 'Pairs per overlap bin'\n"
         << "set xlabel 'overlap score'\nset ylabel 'pairs'\n"
         << "set style data histograms\nset style histogram clustered gap 1\n"
         << "set style fill solid 0.85 border -1\nset boxwidth 0.9\n"
         << "set grid ytics\nset key top right autotitle columnheader\n"
         << "set yrange [0:*]\n"
         << "plot for [c=2:" << stats.size() + 1 << "] " << gnuplot_quote(dat)
         << " using c:xtic(1)\n";
  const std::string gp = join_path(dir, stem + ".gp");
  write_text_atomic(gp, script.str());
  run_gnuplot_atomic(gp, script.str(), png);
  return join_path(dir, png);
}

std::string plot_score_scatter(const PairComparison& c, const std::string& dir,
                               const std::string& stem, size_t max_points) {
  if (c.score_a.empty()) throw InputError("score scatter: the two pair files share no pairs");
  ensure_directory(dir);
  const size_t n = c.score_a.size();
  const size_t step = max_points > 0 && n > max_points ? (n + max_points - 1) / max_points : 1;
  std::ostringstream data;
  data << "# " << c.label_a << '\t' << c.label_b << '\n';
  char line[64];
  for (size_t k = 0; k < n; k += step) {
    std::snprintf(line, sizeof(line), "%.5f\t%.5f\n", c.score_a[k], c.score_b[k]);
    data << line;
  }
  const std::string dat = stem + ".dat";
  const std::string png = stem + ".png";
  write_text_atomic(join_path(dir, dat), data.str());
  std::ostringstream title;
  title << n << " pairs" << (c.union_join ? " (absent = 0)" : " (in both files)")
        << (step > 1 ? ", every " + std::to_string(step) + "th shown" : std::string())
        << ": Pearson r = " << number(c.pearson) << ", Spearman rho = " << number(c.spearman);
  std::ostringstream script;
  script << "set terminal pngcairo noenhanced size 800,800 font 'sans,11'\n"
         << "set output " << gnuplot_quote(png) << "\n"
         << "set title " << gnuplot_quote(title.str()) << "\n"
         << "set xlabel " << gnuplot_quote(c.label_a + " overlap") << "\n"
         << "set ylabel " << gnuplot_quote(c.label_b + " overlap") << "\n"
         << "set xrange [0:1]\nset yrange [0:1]\nset size square\nset grid\nset key off\n"
         << "plot " << gnuplot_quote(dat)
         << " using 1:2 with points pt 7 ps 0.3 lc rgb '#B01F4E9C', x with lines lc rgb "
            "'#808080' dt 2\n";
  const std::string gp = join_path(dir, stem + ".gp");
  write_text_atomic(gp, script.str());
  run_gnuplot_atomic(gp, script.str(), png);
  return join_path(dir, png);
}

}  // namespace rpr
