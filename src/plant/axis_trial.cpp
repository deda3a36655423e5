#include "pmfbc_motion/plant/axis_trial.hpp"

#include <cmath>

namespace pmfbc_motion {

double trialTrackingError(const SimulatedAxisParams& params, FeedbackBlock block,
                          const std::vector<double>& reference) {
  if (reference.empty()) return 0.0;
  SimulatedAxisParams p = params;
  p.initial_position = reference.front();
  SimulatedAxis axis(p);
  double sum = 0.0;
  for (double r : reference) {
    const double a = axis.measuredPosition();
    sum += (r - a) * (r - a);
    axis.apply(block.step(r, a));
  }
  return std::sqrt(sum / static_cast<double>(reference.size()));
}

}  // namespace pmfbc_motion
