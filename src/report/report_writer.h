#pragma once
// What every report of rpr (eval, reloc, generalize) shares (SPEC section 7): number
// formatting for Markdown, CSV, JSON and gnuplot data, and ReportWriter, which writes a report's
// files atomically into one directory, draws its figures with gnuplot (util/gnuplot.h; each with
// its .dat and .gp beside it, so it can be restyled) and finishes the page: report.md, and the
// same Markdown as report.html, one self-contained page (cmark-gfm with the GFM table,
// strikethrough and autolink extensions; every figure embedded as a base64 data: URI, no script,
// no external resource), readable offline and in any browser.
//
// A figure that cannot be drawn (no gnuplot) becomes a warning at the end of the page and is
// left out of it; the numbers are still written. Numbers without a value (a threshold with no
// pairs) are "n/a" in Markdown, empty in CSV, "NaN" in gnuplot data and null in JSON.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace rpr {

struct ReportFiles {
  std::vector<std::string> files;     // every file written (paths)
  std::vector<std::string> warnings;  // figures that could not be drawn, and why
  std::string markdown;               // the report.md path
  std::string html;                   // the report.html path (the same page, self-contained)
};

// "0.123" style for a metric (4 significant digits below 10), "n/a" for NaN.
std::string format_metric(double value);
// "12.5%" for 0.125, "n/a" for NaN.
std::string fraction_text(double value);
// "1.23 s".
std::string seconds_text(double seconds);
// %.10g, "" for NaN/Inf.
std::string csv_number(double value);
// %.8g, "NaN" for NaN/Inf (gnuplot's missing value).
std::string dat_number(double value);
// The number, or null for NaN/Inf.
nlohmann::json number_json(double value);
// "![alt](path)\n\n", or "" when path is empty (a figure that was not drawn).
std::string markdown_image(const std::string& alt, const std::string& path);
// The gnuplot terminal line of every figure (PNG, cairo, no enhanced text).
std::string gnuplot_terminal(int width, int height);

// RFC 4648 base64 (standard alphabet, '=' padding, no line breaks).
std::string base64_encode(const std::string& bytes);

// `markdown` (GitHub-flavoured: tables, strikethrough, autolinks) as one self-contained HTML5
// page: UTF-8, title = the text of the first level-1 heading ("rpr report" when there is none),
// a small stylesheet, raw HTML in the Markdown omitted (cmark's safe mode). Every image is
// embedded: a path relative to `base_dir` (or absolute) to a PNG, JPEG, GIF or WebP file becomes
// a data:image/...;base64 URI of the file's bytes; an image that cannot be embedded (no such file,
// another format, a remote URL) becomes a visible bold note naming it. data: URIs are kept.
std::string markdown_page_html(const std::string& markdown, const std::string& base_dir);

// Colours of the two models in every figure.
inline constexpr const char* kModelColour = "#1f5fa8";
inline constexpr const char* kNaiveColour = "#d0392b";

class ReportWriter {
 public:
  // Creates `dir` (and dir/plots when `plots`).
  ReportWriter(std::string dir, bool plots);

  const std::string& dir() const { return dir_; }
  bool plots() const { return plots_; }
  std::string plots_dir() const;

  // Writes dir/name atomically.
  void write(const std::string& name, const std::string& text);
  // Writes dir/plots/name atomically (a figure's data).
  void write_plot_data(const std::string& name, const std::string& text);
  // Writes plots/<stem>.gp and renders it; returns "plots/<stem>.png", or "" (and a warning)
  // when gnuplot failed.
  std::string figure(const std::string& stem, const std::string& script);
  // Records a file written by someone else, or a warning.
  void add_file(const std::string& path);
  void warn(const std::string& warning);

  // The end of every report: the warnings as a last section of `markdown`, report.md, the same
  // page as report.html (markdown_page_html, figures embedded), and missing_images.txt when
  // frames were skipped for want of an image. Returns every file.
  ReportFiles finish(std::string markdown, const std::vector<std::string>& missing_images);

 private:
  std::string dir_;
  bool plots_;
  ReportFiles files_;
};

}  // namespace rpr
