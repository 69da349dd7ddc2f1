#include "test_util.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>

namespace rpr::test {

std::mt19937_64& rng() {
  static std::mt19937_64 generator(12345);
  return generator;
}

Rigid3 random_pose(double scale) {
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(-scale, scale);
  Eigen::Quaterniond q(normal(rng()), normal(rng()), normal(rng()), normal(rng()));
  return Rigid3(q.normalized(), Eigen::Vector3d(uniform(rng()), uniform(rng()), uniform(rng())));
}

std::string source_dir() {
  if (const char* dir = std::getenv("RPR_SOURCE_DIR")) return dir;
  return RPR_SOURCE_DIR_DEFAULT;
}

std::string real_poses_dir() { return source_dir() + "/data/real_poses"; }

bool python_with_numpy() {
  return std::system("/usr/bin/python3 -c 'import numpy' >/dev/null 2>&1") == 0;
}

TempDir::TempDir() {
  std::string pattern = (std::filesystem::temp_directory_path() / "rpr_test_XXXXXX").string();
  if (!::mkdtemp(pattern.data())) throw std::runtime_error("mkdtemp failed");
  path_ = pattern;
}

TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

void write_file(const std::string& path, const std::string& text) {
  std::filesystem::create_directories(std::filesystem::path(path).parent_path());
  std::ofstream out(path, std::ios::binary);
  out << text;
}

}  // namespace rpr::test
