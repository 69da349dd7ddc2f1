// report.html: the Markdown page rendered by cmark-gfm with every figure embedded as a data:
// URI (checked against the PNG gnuplot drew, with an independent base64 decoder), and the real
// eval report opened in headless Chromium: every figure decodes in the browser and the
// screenshot is not blank.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>

#include "data/image.h"
#include "eval/eval_report.h"
#include "report/report_writer.h"
#include "small_sweep.h"
#include "test_util.h"
#include "util/error.h"
#include "util/files.h"
#include "util/gnuplot.h"

namespace rpr {
namespace {

constexpr const char* kChromium = "/usr/bin/chromium";

// RFC 4648 decoding, written apart from the encoder under test; throws on a bad character.
std::string base64_decode(const std::string& text) {
  const std::string alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  int bits = 0;
  uint32_t buffer = 0;
  for (char c : text) {
    if (c == '=') break;
    const size_t value = alphabet.find(c);
    if (value == std::string::npos) throw std::runtime_error(std::string("bad base64 ") + c);
    buffer = (buffer << 6) | uint32_t(value);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out += char((buffer >> bits) & 0xff);
    }
  }
  return out;
}

// The src values of every <img> of a page.
std::vector<std::string> image_sources(const std::string& html) {
  std::vector<std::string> sources;
  for (size_t at = html.find("<img"); at != std::string::npos; at = html.find("<img", at + 1)) {
    const size_t src = html.find("src=\"", at);
    const size_t end = html.find('"', src + 5);
    if (src == std::string::npos || end == std::string::npos) break;
    sources.push_back(html.substr(src + 5, end - src - 5));
  }
  return sources;
}

TEST(HtmlReport, Base64MatchesRfc4648) {
  EXPECT_EQ(base64_encode(""), "");
  EXPECT_EQ(base64_encode("f"), "Zg==");
  EXPECT_EQ(base64_encode("fo"), "Zm8=");
  EXPECT_EQ(base64_encode("foo"), "Zm9v");
  EXPECT_EQ(base64_encode("foob"), "Zm9vYg==");
  EXPECT_EQ(base64_encode("fooba"), "Zm9vYmE=");
  EXPECT_EQ(base64_encode("foobar"), "Zm9vYmFy");
  std::string bytes;
  for (int i = 0; i < 1000; ++i) bytes += char(test::rng()() & 0xff);
  for (size_t n : {997u, 998u, 999u, 1000u}) {
    EXPECT_EQ(base64_decode(base64_encode(bytes.substr(0, n))), bytes.substr(0, n)) << n;
  }
}

TEST(HtmlReport, FinishWritesSelfContainedPageWithTheDrawnFigure) {
  if (!gnuplot_available()) GTEST_SKIP() << "gnuplot not installed (Debian gnuplot-nox)";
  test::TempDir dir;
  ReportWriter writer(dir.path(), true);
  const std::string png = writer.figure(
      "line", gnuplot_terminal(320, 240) + "set output 'line.png'\nplot x title 'x'\n");
  ASSERT_EQ(png, "plots/line.png");
  const std::string markdown =
      "# Tiny report: `chess`\n\n| tau | pairs |\n|---:|---:|\n"
      "| 0.1 | 40 |\n| 0.2 | ~~0~~ |\n\n" +
      markdown_image("a line", png) + "<script>alert(1)</script>\n";
  const ReportFiles files = writer.finish(markdown, {});

  EXPECT_EQ(read_file(files.markdown), markdown);  // report.md unchanged by the HTML page
  EXPECT_EQ(files.html, dir.file("report.html"));
  EXPECT_NE(std::find(files.files.begin(), files.files.end(), files.html), files.files.end());
  const std::string html = read_file(files.html);
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_NE(html.find("<meta charset=\"utf-8\">"), std::string::npos);
  EXPECT_NE(html.find("<title>Tiny report: chess</title>"), std::string::npos);
  EXPECT_NE(html.find("<table>"), std::string::npos);
  EXPECT_NE(html.find("<td align=\"right\">40</td>"), std::string::npos);
  EXPECT_NE(html.find("<del>0</del>"), std::string::npos);
  EXPECT_EQ(html.find("<script"), std::string::npos);  // raw HTML is omitted
  EXPECT_EQ(html.find("src=\"plots/"), std::string::npos);
  EXPECT_EQ(html.find("http://"), std::string::npos);
  EXPECT_EQ(html.find("https://"), std::string::npos);

  const std::vector<std::string> sources = image_sources(html);
  ASSERT_EQ(sources.size(), 1u);
  const std::string prefix = "data:image/png;base64,";
  ASSERT_EQ(sources[0].rfind(prefix, 0), 0u) << sources[0].substr(0, 80);
  const std::string decoded = base64_decode(sources[0].substr(prefix.size()));
  const std::string drawn = read_file(dir.file("plots/line.png"));
  ASSERT_GT(drawn.size(), 100u);
  EXPECT_EQ(decoded, drawn);
}

TEST(HtmlReport, FigureThatCannotBeEmbeddedIsAVisibleNote) {
  test::TempDir dir;
  ReportWriter writer(dir.path(), false);
  const std::string markdown = "No heading here.\n\n![lost plot](plots/lost.png)\n\n" +
                               markdown_image("vector plot", "plots/v.svg");
  test::write_file(dir.file("plots/v.svg"), "<svg/>");
  const std::string html = read_file(writer.finish(markdown, {}).html);
  EXPECT_EQ(html.find("<img"), std::string::npos);
  EXPECT_NE(html.find("<strong>[figure not embedded: lost plot, plots/lost.png (file not found)]"),
            std::string::npos)
      << html;
  EXPECT_NE(html.find("<strong>[figure not embedded: vector plot, plots/v.svg (not a PNG"),
            std::string::npos);
  EXPECT_NE(html.find("<title>rpr report</title>"), std::string::npos);
}

std::string quoted(const std::string& text) { return "'" + text + "'"; }

// Runs headless Chromium on a page with `mode` ("--screenshot=..." or "--dump-dom"), stdout to
// `stdout_path`; returns the exit status and adds the seconds it took to `seconds`.
int run_chromium(const std::string& page, const std::string& mode, const std::string& profile,
                 const std::string& stdout_path, double* seconds) {
  const std::string command = str_cat(
      "timeout 60 ", kChromium,
      " --headless --no-sandbox --disable-gpu --disable-quic --no-first-run"
      " --disable-background-networking --disable-component-update --disable-sync"
      " --disable-dev-shm-usage --user-data-dir=",
      quoted(profile), " --window-size=1400,2000 --virtual-time-budget=5000 ", mode, " ",
      quoted("file://" + page), " > ", quoted(stdout_path), " 2> ", quoted(stdout_path + ".log"));
  const auto start = std::chrono::steady_clock::now();
  const int status = std::system(command.c_str());
  *seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(HtmlReport, EvalReportRendersInHeadlessChromium) {
  if (!is_file(kChromium)) {
    GTEST_SKIP() << kChromium << " not installed (Debian chromium; scripts/install_deps.sh)";
  }
  test::TempDir dir;
  SweepOptions options;
  std::vector<PairPrediction> predictions;
  NaivePrediction naive;
  const SweepResult sweep = test::small_sweep(options, &predictions, &naive);
  EvalReportInfo info;
  info.scene = "tiny";
  info.plots = gnuplot_available();
  const ReportFiles files =
      write_eval_report(dir.file("report"), sweep, options, predictions, naive, info);
  const std::string html = read_file(files.html);
  const std::vector<std::string> sources = image_sources(html);
  if (info.plots) {
    EXPECT_EQ(sources.size(), 6u);
  }
  for (const std::string& src : sources) {
    EXPECT_EQ(src.rfind("data:image/png;base64,", 0), 0u) << src.substr(0, 60);
  }

  // The shipped page has no script; a copy with a probe counts the images the browser decoded.
  const std::string probe = dir.file("probe.html");
  std::string probed = html;
  probed.insert(probed.rfind("</body>"),
                "<script>addEventListener('load',function(){var n=0;for(var i of document.images)"
                "if(i.complete&&i.naturalWidth>0)n++;document.body.setAttribute('data-images',"
                "n+'/'+document.images.length);});</script>\n");
  write_text_atomic(probe, probed);

  double seconds = 0.0;
  const std::string shot = dir.file("shot.png");
  ASSERT_EQ(run_chromium(files.html, "--screenshot=" + shot, dir.file("profile1"),
                         dir.file("shot.out"), &seconds),
            0)
      << read_file(dir.file("shot.out.log"));
  ASSERT_EQ(run_chromium(probe, "--dump-dom", dir.file("profile2"), dir.file("dom.html"), &seconds),
            0)
      << read_file(dir.file("dom.html.log"));
  std::cout << "headless Chromium: screenshot + dump-dom in " << seconds << " s\n";

  const std::string dom = read_file(dir.file("dom.html"));
  EXPECT_NE(dom.find("<title>Relative pose evaluation: tiny</title>"), std::string::npos);
  EXPECT_NE(dom.find("<table>"), std::string::npos);
  const std::string count = str_cat(sources.size(), "/", sources.size());
  EXPECT_NE(dom.find("data-images=\"" + count + "\""), std::string::npos)
      << "expected every figure decoded (" << count << "): " << dom.substr(dom.find("<body"), 80);

  ASSERT_TRUE(is_file(shot));
  const ImageU8 image = read_image_rgb(shot);
  EXPECT_EQ(image.width, 1400);
  EXPECT_EQ(image.height, 2000);
  double sum = 0.0, sum_sq = 0.0;
  std::set<uint32_t> colours;
  for (size_t i = 0; i + 2 < image.pixels.size(); i += 3) {
    const uint8_t* p = &image.pixels[i];
    colours.insert(uint32_t(p[0]) << 16 | uint32_t(p[1]) << 8 | p[2]);
    for (int c = 0; c < 3; ++c) {
      sum += p[c];
      sum_sq += double(p[c]) * p[c];
    }
  }
  const double n = double(image.pixels.size());
  const double stddev = std::sqrt(std::max(0.0, sum_sq / n - (sum / n) * (sum / n)));
  EXPECT_GT(stddev, 5.0);
  // Text, tables and the figures' two model colours: far more than a blank page's one colour.
  EXPECT_GT(colours.size(), 50u);
}

}  // namespace
}  // namespace rpr
