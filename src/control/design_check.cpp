#include "pmfbc_motion/control/design_check.hpp"

#include <cmath>
#include <cstdio>

#include "pmfbc_motion/design/baseline_designer.hpp"
#include "pmfbc_motion/design/design_error.hpp"
#include "pmfbc_motion/design/pmfbc_designer.hpp"
#include "pmfbc_motion/design/stability_margins.hpp"

namespace pmfbc_motion {
namespace {

std::string format(const char* fmt, double a, double b = 0.0, double c = 0.0, double d = 0.0) {
  char buf[200];
  std::snprintf(buf, sizeof(buf), fmt, a, b, c, d);
  return buf;
}

// The characteristic polynomial of the loop (the file's header of design_check.hpp).
Polynomial characteristic(const AxisRuntimeDesign& d, const TransferFunction& plant) {
  if (!d.ddob) return positionLoopCharacteristic(d.feedback, plant);
  const Polynomial integrator({1.0, -1.0});
  const Polynomial& kn = d.feedback.num();
  const Polynomial& kd = d.feedback.den();
  const Polynomial& vn = plant.num();
  const Polynomial& vd = plant.den();
  const Polynomial& qn = d.q.num();
  const Polynomial& qd = d.q.den();
  const Polynomial& nn = d.nominal.num();
  const Polynomial& dn = d.nominal.den();
  return kd * vd * integrator * (qd - qn * nn) + kd * integrator * qn * dn * vn + kn * vn * qd;
}

// L broken at the plant input (stability_margins.hpp's axisLoop, on the coefficients as sent).
FrequencyResponse loop(const AxisRuntimeDesign& d, const TransferFunction& plant) {
  const TransferFunction kp = d.feedback.series(positionPlant(plant));
  if (!d.ddob) return [kp](double w) { return kp.at(w); };
  return [kp, d, plant](double w) {
    const Complex zi = std::polar(1.0, -w * kp.sampleTime());
    return (kp.at(w) + d.q.at(w) * d.nominal.den().evaluate(zi) * plant.at(w)) /
           (1.0 - d.q.at(w) * d.nominal.num().evaluate(zi));
  };
}

}  // namespace

std::string checkAxisDesign(const AxisRuntimeDesign& d, const TransferFunction& plant,
                            std::size_t max_preview, const DesignLimits& limits) {
  const double ts = plant.sampleTime();
  if (std::abs(d.feedback.sampleTime() - ts) > 1e-12 * ts)
    return format("sampled at %g s, the machine at %g s", d.feedback.sampleTime(), ts);
  try {
    makeAxisBlocks(d, max_preview);  // finite, realisable, every filter stable
  } catch (const DesignError& e) {
    return e.what();
  }
  double radius = 0.0;
  for (const Complex& r : characteristic(d, plant).roots()) radius = std::max(radius, std::abs(r));
  if (!(radius < 1.0))
    return format("the closed loop on the machine's model is unstable (a pole at |z| = %.4f)",
                  radius);
  const StabilityMargins m = loopMargins(loop(d, plant), ts);
  if (!(m.modulus_margin >= limits.min_modulus_margin))
    return format(
        "its modulus margin min |1 + L| on the machine's model is %.3f, below the %.3f allowed "
        "(peak sensitivity %.2f above %.2f)",
        m.modulus_margin, limits.min_modulus_margin, 1.0 / m.modulus_margin,
        1.0 / limits.min_modulus_margin);
  if (d.zpetc) {
    const double dc = d.fir.evaluate(1.0).real() * d.causal.at(0.0).real();
    if (!(std::abs(dc - 1.0) <= 1e-6))
      return format("the ZPETC's DC gain is %.9g, not 1 (it would scale the contour)", dc);
  }
  return "";
}

}  // namespace pmfbc_motion
