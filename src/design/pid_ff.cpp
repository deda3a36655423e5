#include "pmfbc_motion/design/pid_ff.hpp"

#include <cmath>
#include <string>

#include "pmfbc_motion/design/design_error.hpp"

namespace pmfbc_motion {

PidFfController pidFfController(const PidFfGains& g, double ts) {
  if (!(ts > 0.0) || !std::isfinite(ts)) throw DesignError("pid_ff: sample_time must be > 0");
  const std::pair<const char*, double> gains[] = {{"p", g.p},     {"i", g.i},     {"d", g.d},
                                                  {"ff0", g.ff0}, {"ff1", g.ff1}, {"ff2", g.ff2}};
  for (const auto& [name, value] : gains)
    if (!std::isfinite(value) || value < 0.0)
      throw DesignError(std::string("pid_ff: ") + name + " must be finite and >= 0 (is " +
                        std::to_string(value) + ")");
  if (!(g.p > 0.0)) throw DesignError("pid_ff: p must be > 0");
  // T·(P + D (1 - z^-1) / T) (1 - z^-1) + T·I·T over (1 - z^-1), when I > 0.
  const Polynomial diff({1.0, -1.0});
  const Polynomial pd = Polynomial({ts * g.p}) + Polynomial({g.d}) * diff;
  const TransferFunction k =
      g.i > 0.0 ? TransferFunction(pd * diff + Polynomial({ts * ts * g.i}), diff, ts)
                : TransferFunction(pd, Polynomial({1.0}), ts);
  const Polynomial f = Polynomial({ts * g.ff0}) + Polynomial({g.ff1}) * diff +
                       Polynomial({g.ff2 / ts}) * diff * diff;
  return PidFfController{k, TransferFunction(f, Polynomial({1.0}), ts)};
}

}  // namespace pmfbc_motion
