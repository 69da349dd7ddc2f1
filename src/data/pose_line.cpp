#include "data/pose_line.h"

#include <cmath>

#include "util/error.h"

namespace rpr {

namespace {

constexpr std::string_view kUtf8Bom = "\xEF\xBB\xBF";

bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }

}  // namespace

std::string_view strip_utf8_bom(std::string_view text) {
  if (text.substr(0, kUtf8Bom.size()) == kUtf8Bom) text.remove_prefix(kUtf8Bom.size());
  return text;
}

bool is_blank_or_comment(std::string_view line) {
  size_t i = 0;
  while (i < line.size() && is_blank(line[i])) ++i;
  return i == line.size() || line[i] == '#';
}

std::vector<std::string> split_pose_fields(std::string_view line, const std::string& where) {
  std::vector<std::string> fields;
  size_t i = 0;
  while (true) {
    while (i < line.size() && is_blank(line[i])) ++i;
    if (i >= line.size()) break;
    if (line[i] != '"') {
      const size_t start = i;
      while (i < line.size() && !is_blank(line[i])) ++i;
      fields.emplace_back(line.substr(start, i - start));
      continue;
    }
    std::string field;
    bool closed = false;
    for (++i; i < line.size(); ++i) {
      const char c = line[i];
      if (c == '\\' && i + 1 < line.size() && (line[i + 1] == '"' || line[i + 1] == '\\')) {
        field += line[++i];
      } else if (c == '"') {
        closed = true;
        ++i;
        break;
      } else {
        field += c;
      }
    }
    if (!closed) throw InputError(where + ": unterminated quoted name (expected a closing '\"')");
    if (field.empty()) throw InputError(where + ": empty quoted name \"\"");
    if (i < line.size() && !is_blank(line[i])) {
      throw InputError(str_cat(where, ": expected a space after the quoted name \"", field, "\""));
    }
    fields.push_back(std::move(field));
  }
  return fields;
}

std::string quote_pose_name(const std::string& name) {
  bool quote = name.empty() || name.front() == '#';
  for (const char c : name) quote = quote || is_blank(c) || c == '"';
  if (!quote) return name;
  std::string out = "\"";
  for (const char c : name) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

bool is_zero_quaternion(double w, double x, double y, double z) {
  const double norm = std::sqrt(w * w + x * x + y * y + z * z);
  return !(norm > kZeroQuaternionNorm) || !std::isfinite(norm);
}

}  // namespace rpr
