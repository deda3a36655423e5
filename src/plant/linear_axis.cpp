#include "pmfbc_motion/plant/linear_axis.hpp"

#include "pmfbc_motion/design/design_error.hpp"

namespace pmfbc_motion {
namespace {

IirFilter advanceFilter(const TransferFunction& v) {
  const TransferFunction n = v.normalized();
  if (n.num()[0] != 0.0)
    throw DesignError(
        "simulated axis: the velocity loop must have a one-sample delay (num[0] == 0)");
  std::vector<double> shifted(n.num().coefficients().begin() + 1, n.num().coefficients().end());
  if (shifted.empty()) shifted.push_back(0.0);
  return IirFilter(Polynomial(shifted), n.den());
}

}  // namespace

LinearAxis::LinearAxis(const TransferFunction& velocity_loop, double initial_position)
    : advance_(advanceFilter(velocity_loop)), position_(initial_position) {}

}  // namespace pmfbc_motion
