#include "pmfbc_motion/design/ddob_designer.hpp"

#include <cmath>
#include <sstream>

#include "pmfbc_motion/design/butterworth.hpp"
#include "pmfbc_motion/design/design_error.hpp"

namespace pmfbc_motion {

DdobDesign designDdob(const TransferFunction& nominal_velocity_loop, const DdobOptions& options) {
  const TransferFunction nominal = nominal_velocity_loop.normalized();
  if (!nominal.isStable()) {
    std::ostringstream msg;
    msg << "DDOB: nominal plant is not stable (max pole radius " << nominal.maxPoleRadius() << ")";
    throw DesignError(msg.str());
  }
  if (nominal.num()[0] != 0.0)
    throw DesignError(
        "DDOB: nominal plant has no delay (N_n[0] != 0): the observer loop would be "
        "algebraic");
  ZeroSplit split = splitZeros(nominal.num(), 1.0);
  for (const Complex& z : split.unacceptable_zeros) {
    if (std::abs(std::abs(z) - 1.0) < 1e-9) {
      std::ostringstream msg;
      msg << "DDOB: nominal plant has a zero on the unit circle (" << z << "): Q cannot be stable";
      throw DesignError(msg.str());
    }
  }
  TransferFunction lpf =
      butterworthLowPass(options.lpf_order, options.lpf_cutoff, nominal.sampleTime());
  TransferFunction q =
      TransferFunction(lpf.num(), lpf.den() * split.acceptable * split.unacceptable.reflected(),
                       nominal.sampleTime())
          .normalized();
  if (!q.isStable()) {
    std::ostringstream msg;
    msg << "DDOB: Q is not stable (max pole radius " << q.maxPoleRadius() << ")";
    throw DesignError(msg.str());
  }
  return DdobDesign{q, lpf, nominal, split};
}

Lemma31Result checkLemma31(const DdobDesign& ddob, const TransferFunction& true_velocity_loop) {
  Lemma31Result r;
  const TransferFunction plant = true_velocity_loop.normalized();
  if (!plant.isStable()) {
    r.reason = "the true plant N/D is not stable";
    return r;
  }
  if (!ddob.q.isStable()) {
    r.reason = "Q is not stable";
    return r;
  }
  const Polynomial& nn = ddob.nominal.num();
  const Polynomial& dn = ddob.nominal.den();
  const Polynomial r_num = dn * plant.num() - nn * plant.den();
  const Polynomial characteristic = ddob.q.den() * plant.den() + ddob.q.num() * r_num;
  if (characteristic[0] == 0.0) {
    r.reason = "the equivalent loop is algebraic";
    return r;
  }
  for (const Complex& p : characteristic.roots())
    r.max_pole_radius = std::max(r.max_pole_radius, std::abs(p));
  r.stable = r.max_pole_radius < 1.0;
  if (!r.stable) {
    std::ostringstream msg;
    msg << "the equivalent loop S (Fig. 8) has a pole at radius " << r.max_pole_radius
        << ": the nominal model is too far from the plant for this Q";
    r.reason = msg.str();
  }
  return r;
}

}  // namespace pmfbc_motion
