#pragma once
// Shared test helpers: the seeded RNG, random poses, a PoseNear matcher, temporary
// directories and the paths of the repository's data.

#include <gmock/gmock.h>

#include <random>
#include <string>

#include "geometry/rigid3.h"

namespace rpr::test {

// Reseeded before every test by the shared test main.
std::mt19937_64& rng();

// A random rigid transform: uniform rotation, translation uniform in [-scale, scale]^3.
Rigid3 random_pose(double scale = 2.0);

// The repository root (from the RPR_SOURCE_DIR environment variable set by CTest, else the
// compile-time source directory).
std::string source_dir();
// data/real_poses inside the repository.
std::string real_poses_dir();

// True when /usr/bin/python3 imports numpy (the independent reference scripts need it).
bool python_with_numpy();

// A fresh empty directory under the system temp dir, removed when the object dies.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::string& path() const { return path_; }
  std::string file(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

// Writes text to a file (creating parent directories).
void write_file(const std::string& path, const std::string& text);

// Matches a Rigid3 within a rotation tolerance (deg) and a translation tolerance (m), and says
// which one failed.
MATCHER_P3(PoseNear, expected, rot_tol_deg, trans_tol_m, "") {
  const double rot_err = angular_distance_deg(arg, expected);
  const double trans_err = (arg.translation - expected.translation).norm();
  if (rot_err > rot_tol_deg) {
    *result_listener << "rotation differs by " << rot_err << " deg (tolerance " << rot_tol_deg
                     << ")";
    return false;
  }
  if (trans_err > trans_tol_m) {
    *result_listener << "translation differs by " << trans_err << " m (tolerance " << trans_tol_m
                     << ")";
    return false;
  }
  return true;
}

}  // namespace rpr::test
