#include "util/install_paths.h"

#include <cstdlib>
#include <filesystem>
#include <system_error>

namespace rpr {
namespace {

namespace fs = std::filesystem;

bool path_exists(const fs::path& path) {
  std::error_code error;
  return fs::exists(path, error);
}

}  // namespace

std::string share_dir() {
  if (const char* env = std::getenv("RPR_SHARE_DIR"); env != nullptr && *env != '\0') {
    if (path_exists(env)) return env;
  }
  std::error_code error;
  const fs::path exe = fs::read_symlink("/proc/self/exe", error);
  if (!error) {
    const fs::path installed = exe.parent_path().parent_path() / "share" / "rpr";
    if (path_exists(installed / "configs")) return installed.string();
  }
#ifdef RPR_SOURCE_TREE
  if (path_exists(fs::path(RPR_SOURCE_TREE) / "configs")) return RPR_SOURCE_TREE;
#endif
  return {};
}

std::string resolve_shipped_path(const std::string& path) {
  if (path.empty() || fs::path(path).is_absolute() || path_exists(path)) return path;
  const std::string share = share_dir();
  if (share.empty()) return path;
  const fs::path shipped = fs::path(share) / path;
  return path_exists(shipped) ? shipped.string() : path;
}

}  // namespace rpr
