// Golden-section search for the minimum of f on [lo, hi] (f unimodal there): the bracket it
// narrows to, below 1e-15 wide or after 100 steps.
#pragma once

#include <utility>

namespace pmfbc_motion {

template <class F>
std::pair<double, double> goldenSection(const F& f, double lo, double hi) {
  constexpr double kGolden = 0.6180339887498949;
  double x1 = hi - kGolden * (hi - lo), x2 = lo + kGolden * (hi - lo);
  double f1 = f(x1), f2 = f(x2);
  for (int it = 0; it < 100 && hi - lo > 1e-15; ++it) {
    if (f1 <= f2) {
      hi = x2, x2 = x1, f2 = f1;
      x1 = hi - kGolden * (hi - lo), f1 = f(x1);
    } else {
      lo = x1, x1 = x2, f1 = f2;
      x2 = lo + kGolden * (hi - lo), f2 = f(x2);
    }
  }
  return {lo, hi};
}

}  // namespace pmfbc_motion
