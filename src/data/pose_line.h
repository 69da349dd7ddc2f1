#pragma once
// The one tokenizer of pose lines, shared by the pose lists of datasets (data/dataset.h,
// format pose_list; Cambridge rows) and the pose files of other methods (data/pose_file.h,
// rpr score), so that both read a line the same way:
//
//   - A UTF-8 byte-order mark (EF BB BF) at the start of a file is dropped (strip_utf8_bom,
//     applied once to the file's text or first line); anywhere else it is an ordinary byte.
//   - A line whose first non-blank character is '#' is a comment; blank lines are skipped.
//   - Fields are separated by spaces, tabs (and a trailing '\r').
//   - A field that starts with '"' is a quoted string, up to the next unescaped '"'. Inside it
//     `\"` stands for '"' and `\\` for '\'; any other backslash is kept as it is. The closing
//     quote must be followed by a blank or the end of the line, and a quoted field may not be
//     empty. An unquoted field is taken literally (no escapes: `a\b` is `a\b`).
//   - quote_pose_name writes a name so that it reads back as itself: quoted (with the escapes
//     above) when it is empty, holds a blank or a '"', or starts with '#'; else as is.
//
// A quaternion (qw, qx, qy, qz) whose norm is at most kZeroQuaternionNorm (or not finite) is
// "zero": no rotation, refused by every reader of these lines.

#include <string>
#include <string_view>
#include <vector>

namespace rpr {

inline constexpr double kZeroQuaternionNorm = 1e-9;

// `text` without a leading UTF-8 byte-order mark.
std::string_view strip_utf8_bom(std::string_view text);

// True for a blank line or a comment (first non-blank character '#').
bool is_blank_or_comment(std::string_view line);

// The fields of a line (see above). Throws InputError at `where` ("file:line") for an
// unterminated quote, an empty quoted field, or text right after a closing quote.
std::vector<std::string> split_pose_fields(std::string_view line, const std::string& where);

// The name as a field that split_pose_fields reads back as `name`.
std::string quote_pose_name(const std::string& name);

// True when the quaternion (w, x, y, z) is zero in the sense above.
bool is_zero_quaternion(double w, double x, double y, double z);

}  // namespace rpr
