#include "util/files.h"

#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <filesystem>

#include "util/error.h"

namespace rpr {

namespace fs = std::filesystem;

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

AtomicFile::AtomicFile(std::string path, bool binary) : path_(std::move(path)) {
  static std::atomic<int> counter{0};
  tmp_path_ = str_cat(path_, ".tmp.", ::getpid(), ".", counter++);
  out_.open(tmp_path_, binary ? std::ios::binary | std::ios::trunc : std::ios::trunc);
  if (!out_) throw InputError(str_cat(path_, ": cannot open for writing"));
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    out_.close();
    std::remove(tmp_path_.c_str());
  }
}

void AtomicFile::commit() {
  out_.flush();
  const bool ok = static_cast<bool>(out_);
  out_.close();
  if (!ok) {
    std::remove(tmp_path_.c_str());
    committed_ = true;
    throw InputError(str_cat(path_, ": write failed (disk full or not writable)"));
  }
  std::error_code ec;
  fs::rename(tmp_path_, path_, ec);
  if (ec) {
    std::remove(tmp_path_.c_str());
    committed_ = true;
    throw InputError(
        str_cat(path_, ": cannot move the written file into place (", ec.message(), ")"));
  }
  committed_ = true;
}

void write_text_atomic(const std::string& path, const std::string& text) {
  AtomicFile file(path, false);
  file.stream() << text;
  file.commit();
}

std::string join_path(const std::string& a, const std::string& b) {
  if (a.empty()) return b;
  if (a.back() == '/') return a + b;
  return a + "/" + b;
}

}  // namespace rpr
