#include "pmfbc_motion/design/friction_ff.hpp"

#include <string>

#include "pmfbc_motion/design/design_error.hpp"

namespace pmfbc_motion {

void checkFrictionFeedforward(const FrictionFeedforward& f) {
  const std::pair<const char*, double> values[] = {{"coulomb", f.coulomb},
                                                   {"stiction", f.stiction},
                                                   {"stribeck", f.stribeck},
                                                   {"viscous", f.viscous},
                                                   {"band", f.band}};
  for (const auto& [name, v] : values)
    if (!std::isfinite(v) || v < 0.0)
      throw DesignError(std::string("friction_ff: ") + name + " must be finite and >= 0 (is " +
                        std::to_string(v) + ")");
  if (f.stiction < f.coulomb) throw DesignError("friction_ff: stiction must be >= coulomb");
  if (!(f.stribeck > 0.0)) throw DesignError("friction_ff: stribeck must be > 0");
  if (!(f.band > 0.0)) throw DesignError("friction_ff: band must be > 0");
}

}  // namespace pmfbc_motion
