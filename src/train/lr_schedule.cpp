#include "train/lr_schedule.h"

#include <algorithm>
#include <cmath>

#include "util/constants.h"

namespace rpr {

double scheduled_lr(const TrainOptions& options, int64_t step, int epoch, int64_t total_steps) {
  double factor = 1.0;
  switch (options.schedule) {
    case LrSchedule::kConstant:
      break;
    case LrSchedule::kStep:
      factor = std::pow(options.step_gamma, epoch / options.step_epochs);
      break;
    case LrSchedule::kCosine: {
      const double span =
          static_cast<double>(std::max<int64_t>(1, total_steps - options.warmup_steps));
      const double progress =
          std::clamp(static_cast<double>(step - options.warmup_steps) / span, 0.0, 1.0);
      factor = options.min_lr_factor +
               (1.0 - options.min_lr_factor) * 0.5 * (1.0 + std::cos(kPi * progress));
      break;
    }
  }
  if (step < options.warmup_steps) factor *= static_cast<double>(step + 1) / options.warmup_steps;
  return options.lr * factor;
}

}  // namespace rpr
