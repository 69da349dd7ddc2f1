#pragma once
// File helpers: atomic writes (write to a temporary file beside the target, then rename), so an
// interrupted run never leaves a half-written result (SPEC section 8).
//
// Temporary files are named "<target>.tmp.<pid>.<n>" (pid: the writing process). A process
// killed mid-write (SIGKILL, power loss) leaves such a file, never a partial file under the
// target's name; remove_stale_temp_files() clears those of dead processes. A failed write (a
// full disk, a read-only or unwritable directory) throws InputError naming the target and the
// system's reason ("No space left on device"), removes the temporary file and leaves the
// previous target untouched. Renames are not followed by fsync: the guarantee covers a killed
// process, not a machine that loses power.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <ostream>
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
// temporary file is removed and the target is left as it was. Every write(2), close(2) and
// rename(2) is checked; the first failure's errno is kept and reported by commit().
class AtomicFile {
 public:
  // `binary` is kept for the callers' intent: there is no text translation on POSIX.
  explicit AtomicFile(std::string path, bool binary = true);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ostream& stream() { return out_; }
  // Flushes, checks for write errors (a full disk), closes and renames onto the target; on
  // failure throws InputError "<path>: write failed (<strerror>)" and removes the temporary.
  void commit();
  const std::string& path() const { return path_; }
  const std::string& temp_path() const { return tmp_path_; }

 private:
  class Buffer;
  std::string path_;
  std::string tmp_path_;
  std::unique_ptr<Buffer> buffer_;
  std::ostream out_;
  bool committed_ = false;
};

// Writes the whole text atomically.
void write_text_atomic(const std::string& path, const std::string& text);

// Writes the bytes atomically.
void write_bytes_atomic(const std::string& path, const void* data, size_t size);

// A fresh temporary path beside `path` in AtomicFile's naming, for a file that another program
// writes (a gnuplot figure): let it write there, then commit_file(tmp, path).
std::string temp_path_beside(const std::string& path);

// Renames `tmp` onto `path` (atomically replacing it); on failure removes tmp and throws
// InputError naming path and the system's reason.
void commit_file(const std::string& tmp, const std::string& path);

// Removes, under `dir` (recursively), the temporary files "<name>.tmp.<pid>.<n>" of
// AtomicFile writers whose process no longer runs; returns how many were removed. Files of live
// processes are left alone, so it is safe beside other writers.
size_t remove_stale_temp_files(const std::string& dir);

// Test hook (also set by the environment variable RPR_FAIL_WRITES_AFTER_BYTES=N, read once):
// AtomicFile writes fail with ENOSPC ("No space left on device") once this process has written
// `bytes` more bytes through them, as on a disk that fills up. A negative value switches it off.
void set_write_failure_after_bytes(int64_t bytes);

// Joins two path components with one '/'.
std::string join_path(const std::string& a, const std::string& b);

// The path without "." / ".." components (lexically, std::filesystem::lexically_normal) and
// without a trailing '/', so "runs/x/", "runs/./x" and "runs/x" compare equal; "" and "./" give
// ".". Symbolic links are not resolved.
std::string normalise_path(const std::string& path);

// The whole file, byte for byte. Throws InputError "<path>: cannot be opened for reading
// (<reason>)" when it is missing or unreadable (a directory included) and "<path>: read error
// (<reason>)" when reading fails part-way; an empty file gives "".
std::string read_file(const std::string& path);

}  // namespace rpr
