// The one exception type of the design library: a design that cannot be made (bad coefficients,
// unstable plant or loop, a numerical routine that failed) throws it with the reason. Designs run
// at configure time only; the per-cycle runtime never throws.
#pragma once

#include <stdexcept>
#include <string>

namespace pmfbc_motion {

class DesignError : public std::runtime_error {
 public:
  explicit DesignError(const std::string& what) : std::runtime_error(what) {}
};

}  // namespace pmfbc_motion
