#include "report/report_writer.h"

#include <cmark-gfm-core-extensions.h>
#include <cmark-gfm.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <memory>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include "util/error.h"
#include "util/files.h"
#include "util/gnuplot.h"

namespace rpr {

namespace {
constexpr const char* kPlotsDir = "plots";

// The stylesheet of report.html: readable tables (wide ones scroll), figures scaled to the page.
constexpr const char* kReportCss =
    "body{font-family:system-ui,-apple-system,'Segoe UI',sans-serif;line-height:1.45;"
    "color:#1b1b1b;background:#fff;max-width:1200px;margin:2em auto;padding:0 1.5em}\n"
    "h1,h2,h3{line-height:1.2}h2{border-bottom:1px solid #ddd;padding-bottom:.2em;margin-top:1.6em}"
    "\n"
    "table{border-collapse:collapse;margin:1em 0;font-size:.88em;display:block;overflow-x:auto}\n"
    "th,td{border:1px solid #ccc;padding:.25em .6em;white-space:nowrap}\n"
    "th{background:#eef1f5}tr:nth-child(even) td{background:#f8f9fb}\n"
    "img{max-width:100%;height:auto;display:block;margin:.5em 0}\n"
    "code{background:#f3f3f3;padding:0 .25em;border-radius:3px;font-size:.92em}\n";

std::string html_escape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

// The MIME type of an image that browsers show from a data: URI and cmark's safe mode lets
// through (png, jpeg, gif, webp), from the file's extension; "" for anything else.
std::string image_mime(const std::string& path) {
  const size_t dot = path.find_last_of('.');
  if (dot == std::string::npos) return "";
  std::string ext = path.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == "png") return "image/png";
  if (ext == "jpg" || ext == "jpeg") return "image/jpeg";
  if (ext == "gif") return "image/gif";
  if (ext == "webp") return "image/webp";
  return "";
}

struct CmarkParserFree {
  void operator()(cmark_parser* parser) const { cmark_parser_free(parser); }
};
struct CmarkNodeFree {
  void operator()(cmark_node* node) const { cmark_node_free(node); }
};
struct CmarkIterFree {
  void operator()(cmark_iter* iter) const { cmark_iter_free(iter); }
};
using CmarkParser = std::unique_ptr<cmark_parser, CmarkParserFree>;
using CmarkNode = std::unique_ptr<cmark_node, CmarkNodeFree>;
using CmarkIter = std::unique_ptr<cmark_iter, CmarkIterFree>;

// A parser with the GFM extensions of our pages attached.
CmarkParser gfm_parser() {
  static std::once_flag registered;
  std::call_once(registered, cmark_gfm_core_extensions_ensure_registered);
  CmarkParser parser(cmark_parser_new(CMARK_OPT_DEFAULT));
  for (const char* name : {"table", "strikethrough", "autolink"}) {
    cmark_syntax_extension* extension = cmark_find_syntax_extension(name);
    if (extension == nullptr) throw std::runtime_error(str_cat("cmark-gfm has no '", name, "'"));
    cmark_parser_attach_syntax_extension(parser.get(), extension);
  }
  return parser;
}

// Every node of the subtree below `root` of this type, in document order.
std::vector<cmark_node*> nodes_of_type(cmark_node* root, cmark_node_type type) {
  std::vector<cmark_node*> nodes;
  CmarkIter iter(cmark_iter_new(root));
  for (cmark_event_type ev; (ev = cmark_iter_next(iter.get())) != CMARK_EVENT_DONE;) {
    cmark_node* node = cmark_iter_get_node(iter.get());
    if (ev == CMARK_EVENT_ENTER && cmark_node_get_type(node) == type) nodes.push_back(node);
  }
  return nodes;
}

// The plain text of a node: its text and code spans, without markup.
std::string plain_text(cmark_node* root) {
  std::string text;
  CmarkIter iter(cmark_iter_new(root));
  for (cmark_event_type ev; (ev = cmark_iter_next(iter.get())) != CMARK_EVENT_DONE;) {
    cmark_node* node = cmark_iter_get_node(iter.get());
    const cmark_node_type type = cmark_node_get_type(node);
    if (ev == CMARK_EVENT_ENTER && (type == CMARK_NODE_TEXT || type == CMARK_NODE_CODE)) {
      text += cmark_node_get_literal(node);
    }
  }
  return text;
}

std::string page_title(cmark_node* document) {
  for (cmark_node* heading : nodes_of_type(document, CMARK_NODE_HEADING)) {
    if (cmark_node_get_heading_level(heading) == 1) return plain_text(heading);
  }
  return "rpr report";
}

// The data: URI of an image file, or "" with `why` set when it cannot be embedded.
std::string image_data_uri(const std::string& url, const std::string& base_dir, std::string* why) {
  const std::string mime = image_mime(url);
  const std::string path = !url.empty() && url[0] == '/' ? url : join_path(base_dir, url);
  if (mime.empty()) {
    *why = "not a PNG, JPEG, GIF or WebP file";
    return "";
  }
  if (!is_file(path)) {
    *why = "file not found";
    return "";
  }
  try {
    return "data:" + mime + ";base64," + base64_encode(read_file(path));
  } catch (const InputError&) {
    *why = "file not found";  // unreadable: left out like a missing file, the report is written
  }
  return "";
}

// Replaces every image's URL by the data: URI of its file, or the image by a bold note.
void embed_images(cmark_node* document, const std::string& base_dir) {
  for (cmark_node* image : nodes_of_type(document, CMARK_NODE_IMAGE)) {
    const std::string url = cmark_node_get_url(image);
    if (url.rfind("data:", 0) == 0) continue;
    std::string why;
    const std::string uri = image_data_uri(url, base_dir, &why);
    if (!uri.empty()) {
      cmark_node_set_url(image, uri.c_str());
      continue;
    }
    cmark_node* note = cmark_node_new(CMARK_NODE_STRONG);
    cmark_node* text = cmark_node_new(CMARK_NODE_TEXT);
    const std::string alt = plain_text(image);
    cmark_node_set_literal(
        text, str_cat("[figure not embedded: ", alt.empty() ? "" : alt + ", ", url, " (", why, ")]")
                  .c_str());
    cmark_node_append_child(note, text);
    cmark_node_insert_before(image, note);
    cmark_node_free(image);
  }
}

std::string render_html(cmark_node* document, cmark_parser* parser) {
  cmark_mem* mem = cmark_get_default_mem_allocator();
  char* html = cmark_render_html_with_mem(document, CMARK_OPT_DEFAULT,
                                          cmark_parser_get_syntax_extensions(parser), mem);
  std::string out(html);
  mem->free(html);
  return out;
}

}  // namespace

std::string base64_encode(const std::string& bytes) {
  static constexpr char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const uint32_t v = uint32_t(uint8_t(bytes[i])) << 16 | uint32_t(uint8_t(bytes[i + 1])) << 8 |
                       uint32_t(uint8_t(bytes[i + 2]));
    out += kAlphabet[v >> 18];
    out += kAlphabet[(v >> 12) & 63];
    out += kAlphabet[(v >> 6) & 63];
    out += kAlphabet[v & 63];
  }
  const size_t rest = bytes.size() - i;
  if (rest > 0) {
    uint32_t v = uint32_t(uint8_t(bytes[i])) << 16;
    if (rest == 2) v |= uint32_t(uint8_t(bytes[i + 1])) << 8;
    out += kAlphabet[v >> 18];
    out += kAlphabet[(v >> 12) & 63];
    out += rest == 2 ? kAlphabet[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

std::string markdown_page_html(const std::string& markdown, const std::string& base_dir) {
  CmarkParser parser = gfm_parser();
  cmark_parser_feed(parser.get(), markdown.data(), markdown.size());
  CmarkNode document(cmark_parser_finish(parser.get()));
  embed_images(document.get(), base_dir);
  std::ostringstream page;
  page << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
       << "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
       << "<title>" << html_escape(page_title(document.get())) << "</title>\n"
       << "<style>\n"
       << kReportCss << "</style>\n</head>\n<body>\n"
       << render_html(document.get(), parser.get()) << "</body>\n</html>\n";
  return page.str();
}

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
    // The figure appears complete or not at all (a killed run leaves no partial PNG).
    run_gnuplot_atomic(join_path(plots_dir(), stem + ".gp"), script, stem + ".png");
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
  write("report.html", markdown_page_html(markdown, dir_));
  files_.html = join_path(dir_, "report.html");
  if (!missing_images.empty()) {
    std::string list;
    for (const std::string& name : missing_images) list += name + "\n";
    write("missing_images.txt", list);
  }
  return files_;
}

}  // namespace rpr
