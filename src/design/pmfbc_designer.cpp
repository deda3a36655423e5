#include "pmfbc_motion/design/pmfbc_designer.hpp"

#include <algorithm>
#include <sstream>

#include "pmfbc_motion/design/design_error.hpp"

namespace pmfbc_motion {

TransferFunction positionPlant(const TransferFunction& velocity_loop) {
  return TransferFunction(velocity_loop.num(), velocity_loop.den() * Polynomial({1.0, -1.0}),
                          velocity_loop.sampleTime());
}

PmfbcDesign designPmfbc(const std::vector<TransferFunction>& velocity_loops,
                        const PmfbcOptions& options) {
  if (velocity_loops.empty()) throw DesignError("PMFBC: no axes");
  const double radius = options.unacceptable_zero_radius;
  if (!(radius > 0.0 && radius <= 1.0)) {
    std::ostringstream msg;
    msg << "PMFBC: unacceptable_zero_radius must be in (0, 1] (a larger radius would cancel "
           "unstable zeros), got "
        << radius;
    throw DesignError(msg.str());
  }
  if (options.alpha.empty() || !options.alpha.allFinite() || options.alpha.isZero())
    throw DesignError("PMFBC: alpha must be a nonzero finite polynomial");

  const double ts = velocity_loops.front().sampleTime();
  std::vector<TransferFunction> v;
  PmfbcDesign design{
      {}, {}, TransferFunction({0.0}, {1.0}, ts), TransferFunction({0.0}, {1.0}, ts)};
  std::size_t max_delay = 0;
  for (std::size_t i = 0; i < velocity_loops.size(); ++i) {
    const TransferFunction vi = velocity_loops[i].normalized();
    if (!vi.isStable()) {
      std::ostringstream msg;
      msg << "PMFBC: velocity loop of axis " << i << " is not stable (max pole radius "
          << vi.maxPoleRadius() << "); PMFBC cancels its poles";
      throw DesignError(msg.str());
    }
    design.splits.push_back(splitZeros(vi.num(), radius));
    max_delay = std::max(max_delay, design.splits.back().delay);
    v.push_back(vi);
  }

  Polynomial all_unacceptable({1.0});
  for (const ZeroSplit& s : design.splits) all_unacceptable *= s.unacceptable;

  for (std::size_t i = 0; i < v.size(); ++i) {
    Polynomial num =
        options.alpha * v[i].den() * Polynomial::delay(max_delay - design.splits[i].delay);
    for (std::size_t j = 0; j < v.size(); ++j)
      if (j != i) num *= design.splits[j].unacceptable;
    design.feedback.emplace_back(num, design.splits[i].acceptable, ts);
  }

  design.loop_gain = TransferFunction(
      Polynomial::delay(max_delay) * options.alpha * all_unacceptable, Polynomial({1.0, -1.0}), ts);
  design.closed_loop = design.loop_gain.feedback();
  if (!design.closed_loop.isStable()) {
    std::ostringstream msg;
    msg << "PMFBC: the matched closed loop is not stable (max pole radius "
        << design.closed_loop.maxPoleRadius() << "); choose a smaller alpha";
    throw DesignError(msg.str());
  }
  return design;
}

}  // namespace pmfbc_motion
