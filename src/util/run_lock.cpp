#include "util/run_lock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <sstream>
#include <thread>

#include "util/error.h"
#include "util/files.h"

namespace rpr {

namespace fs = std::filesystem;

namespace {

std::string parent_of(const std::string& path) {
  const std::string parent = fs::path(path).parent_path().string();
  return parent.empty() ? "." : parent;
}

// The nearest ancestor of `dir` (or dir itself) that exists.
std::string existing_ancestor(const std::string& dir) {
  std::string p = dir;
  std::error_code ec;
  while (!fs::exists(p, ec) && p != "." && p != "/" && !p.empty()) p = parent_of(p);
  return p;
}

// Removes `dir` and its parents up to (not including) `stop` while they are empty.
void remove_empty_dirs(const std::string& dir, const std::string& stop) {
  for (std::string p = dir; !p.empty() && p != stop && p != "." && p != "/"; p = parent_of(p)) {
    if (::rmdir(p.c_str()) != 0) break;
  }
}

std::string read_fd(int fd) {
  std::string text;
  char buffer[4096];
  off_t offset = 0;
  for (;;) {
    const ssize_t n = ::pread(fd, buffer, sizeof(buffer), offset);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    text.append(buffer, static_cast<size_t>(n));
    offset += n;
    if (text.size() > 65536) break;
  }
  return text;
}

bool same_file(int fd, const std::string& path) {
  struct stat opened {};
  struct stat named {};
  return ::fstat(fd, &opened) == 0 && ::stat(path.c_str(), &named) == 0 &&
         opened.st_dev == named.st_dev && opened.st_ino == named.st_ino;
}

std::string now_text() {
  const std::time_t now = std::time(nullptr);
  std::tm local{};
  ::localtime_r(&now, &local);
  char buffer[32];
  std::strftime(buffer, sizeof(buffer), "%Y-%m-%d %H:%M:%S", &local);
  return buffer;
}

std::string host_name() {
  char buffer[256] = {};
  if (::gethostname(buffer, sizeof(buffer) - 1) != 0) return "unknown host";
  return buffer;
}

}  // namespace

std::string LockHolder::describe() const {
  std::string text = command.empty() ? "another rpr process" : str_cat("`", command, "`");
  std::string details;
  if (pid > 0) details = str_cat("PID ", pid);
  if (!host.empty()) details += str_cat(details.empty() ? "" : " ", "on ", host);
  if (!since.empty()) details += str_cat(details.empty() ? "" : ", ", "since ", since);
  return details.empty() ? text : str_cat(text, " (", details, ")");
}

std::string LockHolder::to_text() const {
  return str_cat("pid: ", pid, "\nhost: ", host, "\nsince: ", since, "\ncommand: ", command, "\n");
}

LockHolder LockHolder::parse(const std::string& text) {
  LockHolder holder;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    const size_t colon = line.find(": ");
    if (colon == std::string::npos) continue;
    const std::string key = line.substr(0, colon);
    const std::string value = line.substr(colon + 2);
    if (key == "pid") holder.pid = std::strtol(value.c_str(), nullptr, 10);
    if (key == "host") holder.host = value;
    if (key == "since") holder.since = value;
    if (key == "command") holder.command = value;
  }
  return holder;
}

OutputLock::~OutputLock() { release(); }

OutputLock::OutputLock(OutputLock&& other) noexcept { *this = std::move(other); }

OutputLock& OutputLock::operator=(OutputLock&& other) noexcept {
  if (this != &other) {
    release();
    fd_ = other.fd_;
    other.fd_ = -1;
    lock_file_ = std::move(other.lock_file_);
    created_dir_ = std::move(other.created_dir_);
    stop_dir_ = std::move(other.stop_dir_);
    stale_ = std::move(other.stale_);
  }
  return *this;
}

void OutputLock::release() {
  if (fd_ < 0) return;
  // Unlink while still holding the lock: a process that opened the file meanwhile finds, once it
  // gets the flock, that the path no longer names its file, and starts over.
  if (same_file(fd_, lock_file_)) ::unlink(lock_file_.c_str());
  ::close(fd_);
  fd_ = -1;
  if (!created_dir_.empty()) remove_empty_dirs(created_dir_, stop_dir_);
}

OutputLock OutputLock::directory(const std::string& dir, const std::string& command) {
  const std::string path = normalise_path(dir);
  const std::string existing = existing_ancestor(path);
  const std::string created = existing == path ? "" : path;
  ensure_directory(path);
  return acquire(join_path(path, kLockFileName), dir, command, created, existing);
}

OutputLock OutputLock::beside(const std::string& path, const std::string& command) {
  const std::string target = normalise_path(path);
  const std::string parent = parent_of(target);
  const std::string existing = existing_ancestor(parent);
  const std::string created = existing == parent ? "" : parent;
  ensure_directory(parent);
  return acquire(target + ".lock", path, command, created, existing);
}

OutputLock OutputLock::acquire(const std::string& lock_file, const std::string& what,
                               const std::string& command, const std::string& created_dir,
                               const std::string& stop_dir) {
  auto fail = [&](const std::string& message) {
    if (!created_dir.empty()) remove_empty_dirs(created_dir, stop_dir);
    return InputError(message);
  };
  constexpr int kAttempts = 100;
  for (int attempt = 0; attempt < kAttempts; ++attempt) {
    const int fd = ::open(lock_file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0) {
      const int error = errno;
      if (error == ENOENT) {  // a releasing holder removed the directory it had created
        ensure_directory(parent_of(lock_file));
        continue;
      }
      throw fail(str_cat(lock_file, ": cannot create the lock file (", std::strerror(error), ")"));
    }
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const int error = errno;
      if (error != EWOULDBLOCK) {
        ::close(fd);
        throw fail(str_cat(lock_file, ": cannot lock (", std::strerror(error), ")"));
      }
      // The holder may be between creating the file and writing its name: give it a moment.
      std::string text = read_fd(fd);
      for (int wait = 0; wait < 20 && text.empty(); ++wait) {
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
        text = read_fd(fd);
      }
      ::close(fd);
      throw InputError(str_cat(what, " is in use by ", LockHolder::parse(text).describe(),
                               "; wait for it to finish or choose another --out"));
    }
    if (!same_file(fd, lock_file)) {  // released and removed by its holder meanwhile
      ::close(fd);
      continue;
    }
    OutputLock lock;
    lock.fd_ = fd;
    lock.lock_file_ = lock_file;
    lock.created_dir_ = created_dir;
    lock.stop_dir_ = stop_dir;
    const std::string previous = read_fd(fd);
    if (!previous.empty()) lock.stale_ = LockHolder::parse(previous);

    LockHolder self;
    self.pid = static_cast<long>(::getpid());
    self.host = host_name();
    self.since = now_text();
    self.command = command;
    const std::string text = self.to_text();
    if (::ftruncate(fd, 0) != 0 ||
        ::pwrite(fd, text.data(), text.size(), 0) != static_cast<ssize_t>(text.size())) {
      const int error = errno;
      lock.release();
      throw InputError(
          str_cat(lock_file, ": cannot write the lock file (", std::strerror(error), ")"));
    }
    return lock;
  }
  throw fail(str_cat(lock_file, ": could not take the lock in ", kAttempts,
                     " attempts (other rpr processes keep replacing it)"));
}

}  // namespace rpr
