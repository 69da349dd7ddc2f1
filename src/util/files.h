#pragma once
// File helpers: atomic writes (write to a temporary file beside the target, then rename), so an
// interrupted run never leaves a half-written result (SPEC section 8).

#include <fstream>
#include <string>

namespace rpr {

// Creates the directory and its parents; throws InputError naming the path on failure.
void ensure_directory(const std::string& path);

// True when the path exists and is a directory.
bool is_directory(const std::string& path);

// True when the path exists and is a regular file.
bool is_file(const std::string& path);

// Writes a file atomically: open(), write through stream(), then commit() renames the
// temporary file onto the target. Without commit() (an exception, an early return) the
// temporary file is removed and the target is left as it was.
class AtomicFile {
 public:
  explicit AtomicFile(std::string path, bool binary = true);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ofstream& stream() { return out_; }
  // Flushes, checks for write errors (a full disk), and renames onto the target.
  void commit();
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::string tmp_path_;
  std::ofstream out_;
  bool committed_ = false;
};

// Writes the whole text atomically.
void write_text_atomic(const std::string& path, const std::string& text);

// Joins two path components with one '/'.
std::string join_path(const std::string& a, const std::string& b);

}  // namespace rpr
