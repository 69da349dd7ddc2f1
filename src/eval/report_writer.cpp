#include "eval/report_writer.h"

#include <cmath>
#include <cstdio>

#include "util/error.h"
#include "util/files.h"
#include "util/gnuplot.h"

namespace rpr {

namespace {
constexpr const char* kPlotsDir = "plots";
}  // namespace

std::string format_metric(double value) {
  if (!std::isfinite(value)) return "n/a";
  char buffer[40];
  const double a = std::abs(value);
  if (a != 0 && (a < 1e-3 || a >= 1e5)) {
    std::snprintf(buffer, sizeof(buffer), "%.3e", value);
  } else if (a >= 100) {
    std::snprintf(buffer, sizeof(buffer), "%.1f", value);
  } else if (a >= 10) {
    std::snprintf(buffer, sizeof(buffer), "%.2f", value);
  } else {
    std::snprintf(buffer, sizeof(buffer), "%.4f", value);
  }
  return buffer;
}

std::string fraction_text(double value) {
  if (!std::isfinite(value)) return "n/a";
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.1f%%", 100.0 * value);
  return buffer;
}

std::string seconds_text(double seconds) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.2f s", seconds);
  return buffer;
}

std::string csv_number(double value) {
  if (!std::isfinite(value)) return "";
  char buffer[40];
  std::snprintf(buffer, sizeof(buffer), "%.10g", value);
  return buffer;
}

std::string dat_number(double value) {
  if (!std::isfinite(value)) return "NaN";
  char buffer[40];
  std::snprintf(buffer, sizeof(buffer), "%.8g", value);
  return buffer;
}

nlohmann::json number_json(double value) {
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
}

std::string markdown_image(const std::string& alt, const std::string& path) {
  return path.empty() ? "" : "![" + alt + "](" + path + ")\n\n";
}

std::string gnuplot_terminal(int width, int height) {
  return str_cat("set terminal pngcairo noenhanced size ", width, ",", height, " font 'sans,11'\n");
}

ReportWriter::ReportWriter(std::string dir, bool plots) : dir_(std::move(dir)), plots_(plots) {
  ensure_directory(dir_);
  if (plots_) ensure_directory(plots_dir());
}

std::string ReportWriter::plots_dir() const { return join_path(dir_, kPlotsDir); }

void ReportWriter::write(const std::string& name, const std::string& text) {
  const std::string path = join_path(dir_, name);
  write_text_atomic(path, text);
  files_.files.push_back(path);
}

void ReportWriter::write_plot_data(const std::string& name, const std::string& text) {
  write(join_path(kPlotsDir, name), text);
}

std::string ReportWriter::figure(const std::string& stem, const std::string& script) {
  write_plot_data(stem + ".gp", script);
  try {
    run_gnuplot(join_path(plots_dir(), stem + ".gp"));
  } catch (const InputError& e) {
    warn(str_cat("figure ", stem, ".png not drawn: ", e.what()));
    return "";
  }
  files_.files.push_back(join_path(plots_dir(), stem + ".png"));
  return join_path(kPlotsDir, stem + ".png");
}

void ReportWriter::add_file(const std::string& path) { files_.files.push_back(path); }

void ReportWriter::warn(const std::string& warning) { files_.warnings.push_back(warning); }

ReportFiles ReportWriter::finish(std::string markdown,
                                 const std::vector<std::string>& missing_images) {
  if (!files_.warnings.empty()) {
    markdown += "\n## Warnings\n\n";
    for (const std::string& w : files_.warnings) markdown += "- " + w + "\n";
  }
  write("report.md", markdown);
  files_.markdown = join_path(dir_, "report.md");
  if (!missing_images.empty()) {
    std::string list;
    for (const std::string& name : missing_images) list += name + "\n";
    write("missing_images.txt", list);
  }
  return files_;
}

}  // namespace rpr
