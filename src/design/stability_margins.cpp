#include "pmfbc_motion/design/stability_margins.hpp"

#include <cmath>

#include "pmfbc_motion/design/design_error.hpp"
#include "pmfbc_motion/design/pmfbc_designer.hpp"

namespace pmfbc_motion {
namespace {

constexpr double kPi = 3.14159265358979323846;

// The root of f in [a, b] (f(a), f(b) of opposite signs), by bisection on log w.
template <typename F>
double bisect(const F& f, double a, double b) {
  double fa = f(a);
  for (int i = 0; i < 60; ++i) {
    const double m = std::sqrt(a * b);
    const double fm = f(m);
    if ((fm < 0) == (fa < 0)) {
      a = m;
      fa = fm;
    } else {
      b = m;
    }
  }
  return std::sqrt(a * b);
}

}  // namespace

StabilityMargins loopMargins(const FrequencyResponse& loop, double sample_time, double w_min,
                             std::size_t points) {
  if (!(sample_time > 0.0)) throw DesignError("loopMargins: sample_time must be > 0");
  const double nyquist = kPi / sample_time;
  if (!(w_min > 0.0 && w_min < nyquist))
    throw DesignError("loopMargins: w_min must be in (0, pi / sample_time)");
  if (points < 2) throw DesignError("loopMargins: need at least 2 frequencies");
  const std::vector<double> w = logSpace(w_min, nyquist, points);
  const auto magnitude = [&](double v) { return std::abs(loop(v)) - 1.0; };
  const auto imaginary = [&](double v) { return loop(v).imag(); };
  StabilityMargins m;
  const auto phaseCrossing = [&](double v) {
    const Complex l = loop(v);
    if (l.real() >= 0.0 || std::abs(l) >= 1.0) return;
    const double gm = -20.0 * std::log10(std::abs(l));
    if (gm < m.gain_margin_db) {
      m.gain_margin_db = gm;
      m.phase_crossover = v;
    }
  };
  std::vector<Complex> l(w.size());
  for (std::size_t i = 0; i < w.size(); ++i) {
    l[i] = loop(w[i]);
    const double s = std::abs(1.0 + l[i]);
    if (s < m.modulus_margin) {
      m.modulus_margin = s;
      m.modulus_frequency = w[i];
    }
  }
  for (std::size_t i = 0; i + 1 < w.size(); ++i) {
    if ((std::abs(l[i]) < 1.0) != (std::abs(l[i + 1]) < 1.0)) {
      const double v = bisect(magnitude, w[i], w[i + 1]);
      double pm = phaseDeg(loop(v)) + 180.0;
      if (pm > 180.0) pm -= 360.0;
      if (std::abs(pm) < std::abs(m.phase_margin_deg)) {
        m.phase_margin_deg = pm;
        m.gain_crossover = v;
      }
    }
    if ((l[i].imag() < 0.0) != (l[i + 1].imag() < 0.0))
      phaseCrossing(bisect(imaginary, w[i], w[i + 1]));
  }
  // A real-coefficient loop is real at the Nyquist frequency: a crossing there when negative.
  phaseCrossing(nyquist);
  return m;
}

FrequencyResponse axisLoop(const AxisDesign& axis, const TransferFunction& plant) {
  const TransferFunction kp = axis.feedback.series(positionPlant(plant));
  if (!axis.ddob) return [kp](double w) { return kp.at(w); };
  const DdobDesign& d = *axis.ddob;
  return [kp, d, plant](double w) {
    const double t = kp.sampleTime();
    const Complex zi = std::polar(1.0, -w * t);
    const Complex q = d.q.at(w);
    const Complex dn = d.nominal.den().evaluate(zi);
    const Complex nn = d.nominal.num().evaluate(zi);
    return (kp.at(w) + q * dn * plant.at(w)) / (1.0 - q * nn);
  };
}

StabilityMargins axisMargins(const AxisDesign& axis, const TransferFunction& plant) {
  return loopMargins(axisLoop(axis, plant), plant.sampleTime());
}

}  // namespace pmfbc_motion
