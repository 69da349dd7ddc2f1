#pragma once
// The synthetic sweep of the report tests (report_test.cpp, html_report_test.cpp): 40 pairs with
// overlaps 0.1 .. 0.49 (thresholds 0.5 and above have no pairs), the model 10% short of the truth.

#include <vector>

#include "metrics/sweep.h"
#include "test_util.h"

namespace rpr::test {

inline SweepResult small_sweep(const SweepOptions& options,
                               std::vector<PairPrediction>* predictions, NaivePrediction* naive) {
  naive->translation = Eigen::Vector3d(0.2, 0, 0);
  for (int i = 0; i < 40; ++i) {
    PairPrediction p;
    p.score = 0.1 + 0.01 * i;
    p.truth = random_pose(0.5);
    p.model = Rigid3(p.truth.rotation, p.truth.translation * 0.9);
    p.naive = naive->as_pose();
    predictions->push_back(p);
  }
  return sweep_thresholds(*predictions, *naive, options);
}

}  // namespace rpr::test
