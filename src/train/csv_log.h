#pragma once
// The CSV logs of a training run (log_steps.csv, log_epochs.csv, log_validation_scenes.csv):
// append-only, flushed row by row, so a killed run keeps every row written before the kill.
//
// On resume the log is cut back to the checkpoint: a row is kept when it is complete (ends with
// a newline) and its step column parses as a whole integer (no "12abc") that is <= the
// checkpoint's step. A torn last line (the process was killed
// mid-write) and rows of the interrupted continuation are dropped.

#include <cstdint>
#include <fstream>
#include <string>

namespace rpr {

class CsvLog {
 public:
  // `header`: the first line, without the newline ("step,epoch,loss,...").
  CsvLog(std::string path, std::string header);

  // Fresh run (resume false): the file is the header only. Resume: the header, then the rows of
  // the previous file that pass the rules above for column `step_column` (0-based) and
  // `max_step`. Rewritten atomically, then opened for appending; throws InputError naming the
  // file when it cannot be read or opened.
  void open(bool resume, int64_t max_step, int step_column);

  // Appends one row (without the newline) and flushes; throws InputError on a failed write.
  void append(const std::string& row);

  // How many rows open() dropped from the previous file (torn, malformed or past max_step).
  size_t dropped_rows() const { return dropped_rows_; }

 private:
  std::string path_;
  std::string header_;
  std::ofstream out_;
  size_t dropped_rows_ = 0;
};

}  // namespace rpr
