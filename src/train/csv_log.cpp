#include "train/csv_log.h"

#include <charconv>
#include <string_view>
#include <vector>

#include "util/error.h"
#include "util/files.h"
#include "util/text.h"

namespace rpr {

namespace {

// The whole field as a decimal integer, or false ("12abc", "", " 12" are not).
bool parse_int64_strict(std::string_view field, int64_t* value) {
  const char* end = field.data() + field.size();
  const auto [ptr, error] = std::from_chars(field.data(), end, *value);
  return error == std::errc() && ptr == end && !field.empty();
}

}  // namespace

CsvLog::CsvLog(std::string path, std::string header)
    : path_(std::move(path)), header_(std::move(header)) {}

void CsvLog::open(bool resume, int64_t max_step, int step_column) {
  std::string text = header_ + "\n";
  dropped_rows_ = 0;
  if (resume && is_file(path_)) {
    const std::string previous = read_file(path_);
    size_t begin = previous.find('\n');  // past the header
    while (begin != std::string::npos && begin + 1 < previous.size()) {
      ++begin;
      const size_t end = previous.find('\n', begin);
      // No newline: the last line was torn by a kill mid-write.
      if (end == std::string::npos) {
        ++dropped_rows_;
        break;
      }
      const std::string_view line(previous.data() + begin, end - begin);
      begin = end;
      if (line.empty()) continue;
      const std::vector<std::string_view> fields = split_char(line, ',');
      int64_t step = 0;
      if (static_cast<size_t>(step_column) < fields.size() &&
          parse_int64_strict(fields[static_cast<size_t>(step_column)], &step) && step <= max_step) {
        text.append(line).append("\n");
      } else {
        ++dropped_rows_;
      }
    }
  }
  write_text_atomic(path_, text);
  out_.open(path_, std::ios::app);
  if (!out_) throw InputError(str_cat(path_, ": cannot open for appending"));
}

void CsvLog::append(const std::string& row) {
  out_ << row << "\n";
  out_.flush();
  if (!out_) throw InputError(str_cat(path_, ": write failed (disk full or not writable)"));
}

}  // namespace rpr
