#include "pmfbc_motion/design/baseline_designer.hpp"

#include <cmath>
#include <sstream>

#include "pmfbc_motion/design/design_error.hpp"
#include "pmfbc_motion/design/pmfbc_designer.hpp"

namespace pmfbc_motion {

std::vector<TransferFunction> proportionalControllers(const std::vector<double>& gains,
                                                      double sample_time) {
  std::vector<TransferFunction> k;
  for (std::size_t i = 0; i < gains.size(); ++i) {
    if (!(gains[i] > 0.0) || !std::isfinite(gains[i])) {
      std::ostringstream msg;
      msg << "proportional gain of axis " << i << " must be finite and > 0, got " << gains[i];
      throw DesignError(msg.str());
    }
    k.emplace_back(Polynomial({gains[i]}), Polynomial({1.0}), sample_time);
  }
  return k;
}

std::vector<double> matchedDcGains(const std::vector<TransferFunction>& velocity_loops,
                                   std::size_t reference_axis, double reference_gain) {
  if (reference_axis >= velocity_loops.size())
    throw DesignError("matched DC gain: reference axis index out of range");
  std::vector<double> dc;
  for (std::size_t i = 0; i < velocity_loops.size(); ++i) {
    dc.push_back(velocity_loops[i].dcGain());
    if (!(dc.back() > 0.0) || !std::isfinite(dc.back())) {
      std::ostringstream msg;
      msg << "matched DC gain: velocity loop of axis " << i << " has DC gain " << dc.back()
          << " (must be finite and > 0)";
      throw DesignError(msg.str());
    }
  }
  std::vector<double> gains;
  gains.reserve(dc.size());
  for (double g : dc) gains.push_back(reference_gain * dc[reference_axis] / g);
  return gains;
}

Polynomial positionLoopCharacteristic(const TransferFunction& controller,
                                      const TransferFunction& velocity_loop) {
  return controller.den() * velocity_loop.den() * Polynomial({1.0, -1.0}) +
         controller.num() * velocity_loop.num();
}

TransferFunction closedPositionLoop(const TransferFunction& controller,
                                    const TransferFunction& velocity_loop) {
  TransferFunction t = controller.series(positionPlant(velocity_loop)).feedback();
  if (!t.isStable()) {
    std::ostringstream msg;
    msg << "closed position loop is not stable (max pole radius " << t.maxPoleRadius() << ")";
    throw DesignError(msg.str());
  }
  return t;
}

}  // namespace pmfbc_motion
