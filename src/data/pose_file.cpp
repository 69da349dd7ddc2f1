#include "data/pose_file.h"

#include <zip.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <memory>
#include <optional>
#include <string_view>

#include "data/pose_line.h"
#include "util/error.h"
#include "util/files.h"
#include "util/parallel.h"
#include "util/text.h"

namespace rpr {

namespace {

bool is_number(const std::string& field) {
  double value = 0;
  return parse_double(field, &value);
}

// The format of a data line by its fields (see read_pose_file).
std::optional<PoseFileFormat> detect(const std::vector<std::string>& fields) {
  if (fields.size() == 8) return PoseFileFormat::kAbsolute;
  if (fields.size() == 10) return PoseFileFormat::kRelative;
  if (fields.size() == 9) {
    return is_number(fields[1]) ? PoseFileFormat::kAbsolute : PoseFileFormat::kRelative;
  }
  return std::nullopt;
}

PoseEntry parse_entry(const std::vector<std::string>& fields, PoseFileFormat format,
                      const std::string& where) {
  const size_t names = format == PoseFileFormat::kRelative ? 2 : 1;
  if (fields.size() != names + 7 && fields.size() != names + 8) {
    throw InputError(str_cat(where, ": expected ", names + 7, " or ", names + 8, " fields '",
                             format == PoseFileFormat::kRelative ? "anchor query" : "name",
                             " qw qx qy qz tx ty tz [confidence]' (", to_string(format),
                             " format), found ", fields.size()));
  }
  static const char* kFieldNames[] = {"qw", "qx", "qy", "qz", "tx", "ty", "tz", "confidence"};
  double v[8] = {0, 0, 0, 0, 0, 0, 0, NAN};
  for (size_t k = names; k < fields.size(); ++k) {
    const char* what = kFieldNames[k - names];
    if (!parse_double(fields[k], &v[k - names])) {
      throw InputError(str_cat(where, ": ", what, " '", fields[k], "' is not a number"));
    }
    if (!std::isfinite(v[k - names])) {
      throw InputError(
          str_cat(where, ": ", what, " is ", fields[k], " (expected a finite number)"));
    }
  }
  if (is_zero_quaternion(v[0], v[1], v[2], v[3])) {
    throw InputError(where + ": the quaternion (qw qx qy qz) is zero; expected a rotation");
  }
  PoseEntry entry;
  entry.first = fields[0];
  if (names == 2) entry.second = fields[1];
  entry.pose = Rigid3::from_wxyz(v[0], v[1], v[2], v[3], Eigen::Vector3d(v[4], v[5], v[6]));
  entry.confidence = v[7];
  entry.where = where;
  return entry;
}

// Text with NUL bytes, or many control bytes, is not a pose file.
bool looks_binary(const std::string& text) {
  size_t control = 0;
  const size_t n = std::min<size_t>(text.size(), 65536);
  for (size_t i = 0; i < n; ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c == 0) return true;
    if (c < 32 && c != '\n' && c != '\r' && c != '\t' && c != '\f' && c != '\v') ++control;
  }
  return n > 0 && control * 100 > n;
}

std::string base_name(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

// The pose_<scene>.txt member of a map-free submission archive.
PoseFile read_zip(const std::string& path, std::optional<PoseFileFormat> format,
                  const std::string& scene, bool skip_invalid) {
  int error = 0;
  std::unique_ptr<zip_t, int (*)(zip_t*)> archive(zip_open(path.c_str(), ZIP_RDONLY, &error),
                                                  zip_close);
  if (!archive) {
    zip_error_t ze;
    zip_error_init_with_code(&ze, error);
    const std::string why = zip_error_strerror(&ze);
    zip_error_fini(&ze);
    throw InputError(str_cat(path, ": not a readable zip archive (", why, ")"));
  }
  std::vector<std::string> members;
  const zip_int64_t count = zip_get_num_entries(archive.get(), 0);
  for (zip_int64_t i = 0; i < count; ++i) {
    const char* name = zip_get_name(archive.get(), static_cast<zip_uint64_t>(i), 0);
    if (!name) continue;
    const std::string base = base_name(name);
    if (base.rfind("pose_", 0) == 0 && ends_with(base, ".txt")) members.push_back(name);
  }
  if (members.empty()) {
    throw InputError(str_cat(path, ": the zip holds no pose_<scene>.txt (", count,
                             " members); expected map-free's submission layout"));
  }
  std::string chosen;
  for (const std::string& m : members) {
    if (base_name(m) == "pose_" + scene + ".txt") chosen = m;
  }
  if (chosen.empty()) {
    if (members.size() > 1) {
      std::string list;
      for (const std::string& m : members) list += (list.empty() ? "" : ", ") + m;
      throw InputError(str_cat(path, ": no pose_", scene, ".txt for the configured scene '", scene,
                               "' among ", list));
    }
    chosen = members.front();
  }
  zip_stat_t stat;
  zip_stat_init(&stat);
  if (zip_stat(archive.get(), chosen.c_str(), 0, &stat) != 0 || !(stat.valid & ZIP_STAT_SIZE)) {
    throw InputError(str_cat(path, ": cannot read member ", chosen));
  }
  std::unique_ptr<zip_file_t, int (*)(zip_file_t*)> file(
      zip_fopen(archive.get(), chosen.c_str(), 0), zip_fclose);
  if (!file) throw InputError(str_cat(path, ": cannot open member ", chosen));
  // Read in chunks rather than allocating the size the archive claims: the size fields are
  // not checked before the data is, and a forged one asks for gigabytes.
  constexpr zip_uint64_t kMaxMemberBytes = zip_uint64_t{1} << 30;
  if (stat.size > kMaxMemberBytes) {
    throw InputError(str_cat(path, ": member ", chosen, " claims ", stat.size,
                             " bytes; a pose file of at most ", kMaxMemberBytes,
                             " bytes was expected"));
  }
  std::string text;
  char chunk[65536];
  zip_int64_t got = 0;
  while ((got = zip_fread(file.get(), chunk, sizeof(chunk))) > 0 && text.size() <= stat.size) {
    text.append(chunk, static_cast<size_t>(got));
  }
  if (got < 0 || text.size() != stat.size) {
    throw InputError(str_cat(path, ": member ", chosen, " is truncated or corrupt (", text.size(),
                             " of ", stat.size, " bytes read)"));
  }
  return parse_pose_text(text, path + ":" + chosen,
                         format ? format : std::optional<PoseFileFormat>(PoseFileFormat::kAbsolute),
                         skip_invalid);
}

}  // namespace

PoseFileFormat parse_pose_file_format(const std::string& text) {
  if (text == "relative") return PoseFileFormat::kRelative;
  if (text == "absolute") return PoseFileFormat::kAbsolute;
  throw ConfigError(str_cat("format must be relative or absolute (got '", text, "')"));
}

std::string to_string(PoseFileFormat format) {
  return format == PoseFileFormat::kRelative ? "relative" : "absolute";
}

namespace {

// The lines of `text` as std::getline splits them ('\n'; no empty last line after a final
// newline).
std::vector<std::string_view> split_lines(std::string_view text) {
  std::vector<std::string_view> lines;
  size_t start = 0;
  while (start < text.size()) {
    size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    lines.push_back(text.substr(start, end - start));
    start = end + 1;
  }
  return lines;
}

// The lines [begin, end) of a file parsed in one format: entries and (skip_invalid) invalid
// lines in order, or (not skip_invalid) the first error.
struct ParsedChunk {
  std::vector<PoseEntry> entries;
  std::vector<std::string> invalid;
  std::optional<std::string> error;
};

}  // namespace

PoseFile parse_pose_text(const std::string& text, const std::string& source,
                         std::optional<PoseFileFormat> format, bool skip_invalid) {
  if (looks_binary(text)) {
    throw InputError(str_cat(source,
                             ": a binary file, expected text lines 'name qw qx qy qz tx "
                             "ty tz' (absolute) or 'anchor query qw ... tz' (relative)"));
  }
  PoseFile file;
  file.source = source;
  const std::vector<std::string_view> lines = split_lines(strip_utf8_bom(text));
  const auto where_of = [&](size_t index) { return str_cat(source, ":", index + 1); };
  // The format comes from the first data line that tells it; the lines before it that do not
  // are invalid.
  size_t first = 0;
  for (; !format && first < lines.size(); ++first) {
    if (is_blank_or_comment(lines[first])) continue;
    const std::string where = where_of(first);
    try {
      const std::vector<std::string> fields = split_pose_fields(lines[first], where);
      format = detect(fields);
      if (format) break;
      throw InputError(str_cat(
          where, ": cannot tell the format from ", fields.size(),
          " fields; expected 'name qw qx qy qz tx ty tz [confidence]' (absolute, 8 or 9) or "
          "'anchor query qw qx qy qz tx ty tz [confidence]' (relative, 9 or 10); or give "
          "--format"));
    } catch (const InputError& e) {
      if (!skip_invalid) throw;
      file.invalid.push_back(e.what());
    }
  }
  // The rest in parallel chunks (a million-line prediction file is rpr score's input), merged in
  // file order; without skip_invalid the error of the earliest bad line is the one thrown.
  constexpr size_t kChunk = 16384;
  const size_t rest = lines.size() - std::min(first, lines.size());
  std::vector<ParsedChunk> chunks((rest + kChunk - 1) / kChunk);
  parallel_for(rest, 0, kChunk, [&](size_t begin, size_t end, int) {
    ParsedChunk& chunk = chunks[begin / kChunk];
    for (size_t i = first + begin; i < first + end; ++i) {
      if (is_blank_or_comment(lines[i])) continue;
      const std::string where = where_of(i);
      try {
        chunk.entries.push_back(parse_entry(split_pose_fields(lines[i], where), *format, where));
      } catch (const InputError& e) {
        if (!skip_invalid) {
          chunk.error = e.what();
          return;
        }
        chunk.invalid.push_back(e.what());
      }
    }
  });
  size_t total = 0;
  for (const ParsedChunk& chunk : chunks) {
    if (chunk.error) throw InputError(*chunk.error);
    total += chunk.entries.size();
  }
  file.entries.reserve(total);
  for (ParsedChunk& chunk : chunks) {
    std::move(chunk.entries.begin(), chunk.entries.end(), std::back_inserter(file.entries));
    std::move(chunk.invalid.begin(), chunk.invalid.end(), std::back_inserter(file.invalid));
  }
  file.format = format.value_or(PoseFileFormat::kAbsolute);
  if (file.entries.empty()) {
    throw InputError(str_cat(
        source, ": no pose lines",
        file.invalid.empty() ? "" : str_cat(" (", file.invalid.size(), " invalid lines skipped)"),
        "; expected one pose per line"));
  }
  return file;
}

PoseFile read_pose_file(const std::string& path, std::optional<PoseFileFormat> format,
                        const std::string& scene, bool skip_invalid) {
  if (!is_file(path)) throw InputError(str_cat(path, ": no such predictions file"));
  const std::string bytes = read_file(path);
  if (bytes.size() >= 4 && bytes.compare(0, 4, "PK\x03\x04") == 0) {
    if (format == PoseFileFormat::kRelative) {
      throw InputError(path + ": a zip archive holds absolute poses (map-free), not relative ones");
    }
    return read_zip(path, format, scene, skip_invalid);
  }
  return parse_pose_text(bytes, path, format, skip_invalid);
}

void write_absolute_pose_file(const std::string& path, const std::vector<std::string>& names,
                              const std::vector<Rigid3>& cam_from_world,
                              const std::string& header) {
  if (names.size() != cam_from_world.size()) {
    throw InputError(
        str_cat(path, ": ", names.size(), " names but ", cam_from_world.size(), " poses"));
  }
  AtomicFile file(path, false);
  std::ostream& out = file.stream();
  out << "# " << header
      << "\n# name qw qx qy qz tx ty tz (world-to-camera: x_cam = R x_world + t)\n";
  char buffer[256];
  for (size_t i = 0; i < names.size(); ++i) {
    const Eigen::Vector4d q = cam_from_world[i].quaternion_wxyz();
    const Eigen::Vector3d& t = cam_from_world[i].translation;
    out << quote_pose_name(names[i]);
    std::snprintf(buffer, sizeof(buffer), " %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n", q[0],
                  q[1], q[2], q[3], t[0], t[1], t[2]);
    out << buffer;
  }
  file.commit();
}

}  // namespace rpr
