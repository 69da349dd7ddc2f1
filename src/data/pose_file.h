#pragma once
// Pose files of other methods, read for `rpr score` (SPEC section 6, "Other methods'
// predictions"). One entry per line, read by the pose-line tokenizer of data/pose_line.h (the
// same rules as a dataset's pose list): a leading UTF-8 byte-order mark is dropped, blank lines
// and lines starting with '#' are skipped, fields are separated by blanks, and a name holding
// blanks or '"', or starting with '#', is double-quoted with `\"` and `\\` escapes.
//
//   relative:  anchor query qw qx qy qz tx ty tz [confidence]
//              the predicted relative pose, Hamilton (w, x, y, z), metres; anchor_from_query
//              (rpr's label: x_in_anchor = R x_in_query + t) or, by option, query_from_anchor
//   absolute:  name qw qx qy qz tx ty tz [confidence]
//              world-to-camera, x_cam = R x_world + t (COLMAP, hloc, map-free)
//
// A .zip is read as map-free's submission: members pose_<scene>.txt in the absolute format.
// Parsing checks syntax only (column counts, numbers, finite values, a non-zero quaternion,
// binary content); names are resolved against a dataset by protocol/score.h.

#include <optional>
#include <string>
#include <vector>

#include "geometry/rigid3.h"

namespace rpr {

enum class PoseFileFormat { kRelative, kAbsolute };
// "relative" / "absolute"; throws ConfigError otherwise.
PoseFileFormat parse_pose_file_format(const std::string& text);
std::string to_string(PoseFileFormat format);

// One line of a pose file.
struct PoseEntry {
  std::string first;   // absolute: the image name; relative: the anchor
  std::string second;  // relative: the query; absolute: empty
  Rigid3 pose;         // as written: cam_from_world (absolute) or the relative pose
  double confidence = NAN;
  std::string where;  // "file:line" (or "archive.zip:member:line")
};

struct PoseFile {
  PoseFileFormat format = PoseFileFormat::kAbsolute;
  std::string source;                // the file (and zip member) read
  std::vector<PoseEntry> entries;    // in file order
  std::vector<std::string> invalid;  // "file:line: why" of lines skipped (skip_invalid)
};

// Reads a pose file (or a map-free .zip; `scene` picks pose_<scene>.txt when the archive holds
// several). `format`: detected when absent: 8 fields or 9 with a numeric second field is
// absolute, 9 with a name second or 10 is relative. Throws InputError naming the file and line
// for a wrong column count, a non-number, NaN/Inf, a zero quaternion (norm <=
// kZeroQuaternionNorm), an unterminated or empty quote,
// an empty file (no entries), a binary file, a zip without pose_*.txt; with `skip_invalid`
// the bad lines are listed in PoseFile::invalid instead (empty and binary files still throw).
PoseFile read_pose_file(const std::string& path, std::optional<PoseFileFormat> format,
                        const std::string& scene, bool skip_invalid);

// The same, from text already in memory (`source` names it in messages).
PoseFile parse_pose_text(const std::string& text, const std::string& source,
                         std::optional<PoseFileFormat> format, bool skip_invalid);

// Writes an absolute pose file: one "name qw qx qy qz tx ty tz" line per pose (cam_from_world,
// %.17g), with a '#' header line; atomically. Names are written by quote_pose_name
// (data/pose_line.h), so that read_pose_file reads back exactly these names.
void write_absolute_pose_file(const std::string& path, const std::vector<std::string>& names,
                              const std::vector<Rigid3>& cam_from_world, const std::string& header);

}  // namespace rpr
