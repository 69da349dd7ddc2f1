#pragma once
// Cameras along a corridor for the pair-mining tests (pair_mining_test.cpp,
// pair_mining_reference_test.cpp).

#include <random>
#include <string>
#include <vector>

#include "data/dataset.h"
#include "test_util.h"

namespace rpr::test {

// A few hundred cameras along a corridor, looking roughly forward with jitter: a mix of
// overlapping, partially overlapping and distant pairs.
inline std::vector<Frame> corridor(int n, double length) {
  std::vector<Frame> frames;
  std::uniform_real_distribution<double> jitter(-1, 1);
  for (int i = 0; i < n; ++i) {
    Frame f;
    f.name = "frame-" + std::to_string(i);
    const double angle = 0.3 * jitter(rng());
    const Eigen::Quaterniond q(Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(0.1 * jitter(rng()), Eigen::Vector3d::UnitX()));
    f.world_from_cam =
        Rigid3(q, Eigen::Vector3d(0.5 * jitter(rng()), 0.1 * jitter(rng()), length * i / n));
    frames.push_back(f);
  }
  return frames;
}

}  // namespace rpr::test
