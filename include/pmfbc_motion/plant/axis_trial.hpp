// A trial run of one axis's feedback block on a simulated axis (friction, stiction, the encoder:
// simulated_axis.hpp), from rest on the reference's first sample: what a design does on the
// simulated machine, without the cell. The pid_ff tuner scores its candidates with it.
#pragma once

#include <vector>

#include "pmfbc_motion/control/feedback_block.hpp"
#include "pmfbc_motion/plant/simulated_axis.hpp"

namespace pmfbc_motion {

// The RMS of r(k) - a(k) [m], a the measured position, over the reference.
double trialTrackingError(const SimulatedAxisParams& axis, FeedbackBlock block,
                          const std::vector<double>& reference);

}  // namespace pmfbc_motion
