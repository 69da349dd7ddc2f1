#include "util/files.h"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <streambuf>

#include "util/error.h"

namespace rpr {

namespace fs = std::filesystem;

namespace {

// The write-failure test hook: a byte budget shared by every AtomicFile of the process.
constexpr int64_t kNoBudget = -1;
std::atomic<int64_t> g_write_budget{kNoBudget};
std::atomic<int64_t> g_bytes_written{0};
std::once_flag g_budget_from_env;

void read_budget_from_env() {
  std::call_once(g_budget_from_env, [] {
    if (const char* text = std::getenv("RPR_FAIL_WRITES_AFTER_BYTES")) {
      char* end = nullptr;
      const long long bytes = std::strtoll(text, &end, 10);
      if (end != text && *end == '\0') g_write_budget = bytes;
    }
  });
}

// How many of `size` bytes the hook lets through (all of them when it is off).
size_t allowed_bytes(size_t size) {
  const int64_t budget = g_write_budget.load();
  if (budget < 0) return size;
  const int64_t before = g_bytes_written.fetch_add(static_cast<int64_t>(size));
  if (before >= budget) return 0;
  return static_cast<size_t>(std::min<int64_t>(budget - before, static_cast<int64_t>(size)));
}

bool all_digits(const std::string& text) {
  if (text.empty()) return false;
  for (char c : text) {
    if (c < '0' || c > '9') return false;
  }
  return true;
}

// The pid of an AtomicFile temporary "<name>.tmp.<pid>.<n>", or 0 for any other name.
long temp_file_pid(const std::string& name) {
  const size_t last = name.rfind('.');
  if (last == std::string::npos || last == 0) return 0;
  const size_t middle = name.rfind('.', last - 1);
  if (middle == std::string::npos || middle < 4) return 0;
  if (name.compare(middle - 4, 4, ".tmp") != 0) return 0;
  const std::string pid = name.substr(middle + 1, last - middle - 1);
  if (!all_digits(pid) || !all_digits(name.substr(last + 1)) || pid.size() > 9) return 0;
  return std::strtol(pid.c_str(), nullptr, 10);
}

bool process_alive(long pid) { return ::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM; }

}  // namespace

// An output stream buffer on a file descriptor that keeps the errno of the first failed
// write(2) or close(2) (std::ofstream loses it).
class AtomicFile::Buffer : public std::streambuf {
 public:
  Buffer() { setp(data_, data_ + sizeof(data_)); }
  ~Buffer() override { close(); }

  bool open(const std::string& path) {
    fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
    if (fd_ < 0) error_ = errno;
    return fd_ >= 0;
  }

  // Flushes and closes; false (with error() set) when anything failed since open().
  bool close() {
    if (fd_ < 0) return error_ == 0;
    flush_buffer();
    if (::close(fd_) != 0 && error_ == 0) error_ = errno;
    fd_ = -1;
    return error_ == 0;
  }

  int error() const { return error_; }

 protected:
  int_type overflow(int_type c) override {
    if (!flush_buffer()) return traits_type::eof();
    if (!traits_type::eq_int_type(c, traits_type::eof())) {
      *pptr() = traits_type::to_char_type(c);
      pbump(1);
    }
    return traits_type::not_eof(c);
  }

  int sync() override { return flush_buffer() ? 0 : -1; }

 private:
  bool flush_buffer() {
    const bool ok = write_all(pbase(), static_cast<size_t>(pptr() - pbase()));
    setp(data_, data_ + sizeof(data_));
    return ok;
  }

  bool write_all(const char* data, size_t size) {
    if (error_ != 0 || fd_ < 0) return false;
    const size_t allowed = allowed_bytes(size);
    size_t done = 0;
    while (done < allowed) {
      const ssize_t n = ::write(fd_, data + done, allowed - done);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) {
        error_ = errno;
        return false;
      }
      done += static_cast<size_t>(n);
    }
    if (allowed < size) {
      error_ = ENOSPC;  // the test hook's simulated full disk
      return false;
    }
    return true;
  }

  char data_[1 << 16];
  int fd_ = -1;
  int error_ = 0;
};

void ensure_directory(const std::string& path) {
  std::error_code ec;
  fs::create_directories(path, ec);
  if (ec || !fs::is_directory(path)) {
    throw InputError(str_cat(path, ": cannot create directory (", ec.message(), ")"));
  }
}

bool is_directory(const std::string& path) {
  std::error_code ec;
  return fs::is_directory(path, ec);
}

bool is_file(const std::string& path) {
  std::error_code ec;
  return fs::is_regular_file(path, ec);
}

std::string temp_path_beside(const std::string& path) {
  static std::atomic<int> counter{0};
  return str_cat(path, ".tmp.", ::getpid(), ".", counter++);
}

void commit_file(const std::string& tmp, const std::string& path) {
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const int error = errno;
    ::unlink(tmp.c_str());
    throw InputError(
        str_cat(path, ": cannot move the written file into place (", std::strerror(error), ")"));
  }
}

AtomicFile::AtomicFile(std::string path, bool /*binary*/)
    : path_(std::move(path)), buffer_(std::make_unique<Buffer>()), out_(buffer_.get()) {
  read_budget_from_env();
  tmp_path_ = temp_path_beside(path_);
  if (!buffer_->open(tmp_path_)) {
    throw InputError(
        str_cat(path_, ": cannot open for writing (", std::strerror(buffer_->error()), ")"));
  }
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    buffer_->close();
    ::unlink(tmp_path_.c_str());
  }
}

void AtomicFile::commit() {
  committed_ = true;  // from here on the temporary file is removed or renamed by commit()
  out_.flush();
  const bool closed = buffer_->close();
  if (!closed || !out_) {
    ::unlink(tmp_path_.c_str());
    throw InputError(str_cat(path_, ": write failed (",
                             closed ? "stream error" : std::strerror(buffer_->error()),
                             "); the previous file, if any, is unchanged"));
  }
  commit_file(tmp_path_, path_);
}

void write_text_atomic(const std::string& path, const std::string& text) {
  write_bytes_atomic(path, text.data(), text.size());
}

void write_bytes_atomic(const std::string& path, const void* data, size_t size) {
  AtomicFile file(path);
  file.stream().write(static_cast<const char*>(data), static_cast<std::streamsize>(size));
  file.commit();
}

size_t remove_stale_temp_files(const std::string& dir) {
  size_t removed = 0;
  std::error_code ec;
  fs::recursive_directory_iterator it(dir, fs::directory_options::skip_permission_denied, ec);
  for (; !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
    std::error_code type_ec;
    if (!it->is_regular_file(type_ec)) continue;
    const long pid = temp_file_pid(it->path().filename().string());
    if (pid <= 0 || pid == ::getpid() || process_alive(pid)) continue;
    std::error_code remove_ec;
    if (fs::remove(it->path(), remove_ec)) ++removed;
  }
  return removed;
}

void set_write_failure_after_bytes(int64_t bytes) {
  read_budget_from_env();
  g_bytes_written = 0;
  g_write_budget = bytes < 0 ? kNoBudget : bytes;
}

std::string join_path(const std::string& a, const std::string& b) {
  if (a.empty()) return b;
  if (a.back() == '/') return a + b;
  return a + "/" + b;
}

std::string normalise_path(const std::string& path) {
  std::string text = fs::path(path).lexically_normal().string();
  while (text.size() > 1 && text.back() == '/') text.pop_back();
  return text.empty() ? "." : text;
}

std::string read_file(const std::string& path) {
  // Opened with open(2) so that a directory (which ifstream opens on Linux) is refused, and so
  // that the message carries the system's reason.
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    throw InputError(str_cat(path, ": cannot be opened for reading (", std::strerror(errno), ")"));
  }
  std::string text;
  char buffer[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd, buffer, sizeof(buffer));
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int error = errno;
      ::close(fd);
      throw InputError(str_cat(path, ": read error (", std::strerror(error), ")"));
    }
    if (n == 0) break;
    text.append(buffer, static_cast<size_t>(n));
  }
  ::close(fd);
  return text;
}

}  // namespace rpr
