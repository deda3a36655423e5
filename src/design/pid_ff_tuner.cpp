#include "pmfbc_motion/design/pid_ff_tuner.hpp"

#include <cmath>
#include <limits>
#include <optional>
#include <sstream>

#include "pmfbc_motion/design/baseline_designer.hpp"
#include "pmfbc_motion/design/design_error.hpp"
#include "pmfbc_motion/design/pmfbc_designer.hpp"
#include "pmfbc_motion/design/stability_margins.hpp"

namespace pmfbc_motion {
namespace {

// The filters S = 1 / (1 + K P) and S·P over the loop's characteristic polynomial, and Ms.
struct Loop {
  TransferFunction s, sp;
  double ms;
};

std::optional<Loop> closeLoop(const PidFfGains& g, const TransferFunction& v) {
  const double ts = v.sampleTime();
  const PidFfController c = pidFfController(g, ts);
  const Polynomial& kd = c.feedback.den();
  const Polynomial ch = positionLoopCharacteristic(c.feedback, v);
  const TransferFunction s(kd * v.den() * Polynomial({1.0, -1.0}), ch, ts);
  if (!s.isStable()) return std::nullopt;
  const TransferFunction kp = c.feedback.series(positionPlant(v));
  const StabilityMargins m = loopMargins([kp](double w) { return kp.at(w); }, ts);
  return Loop{s, TransferFunction(kd * v.num(), ch, ts), 1.0 / m.modulus_margin};
}

// e0 = S r, b1 = S P (1 - z^-1) r, b2 = S P (1 - z^-1)^2 r / T: e = e0 - FF1 b1 - FF2 b2
// (F r = FF1 (1 - z^-1) r + FF2 (1 - z^-1)^2 r / T with FF0 = 0).
struct Basis {
  std::vector<double> e0, b1, b2;
};

Basis basis(const Loop& loop, const std::vector<double>& r, double ts) {
  std::vector<double> d1(r.size(), 0.0), d2(r.size(), 0.0);
  for (std::size_t k = 1; k < r.size(); ++k) d1[k] = r[k] - r[k - 1];
  for (std::size_t k = 1; k < r.size(); ++k) d2[k] = (d1[k] - d1[k - 1]) / ts;
  return Basis{loop.s.simulate(r), loop.sp.simulate(d1), loop.sp.simulate(d2)};
}

// The RMS of e0 - ff1 b1 - ff2 b2.
double linearError(const Basis& b, double ff1, double ff2) {
  double sum = 0.0;
  for (std::size_t k = 0; k < b.e0.size(); ++k) {
    const double e = b.e0[k] - ff1 * b.b1[k] - ff2 * b.b2[k];
    sum += e * e;
  }
  return std::sqrt(sum / static_cast<double>(b.e0.size()));
}

// FF1, FF2 >= 0 minimising |e0 - f1 b1 - f2 b2|.
std::pair<double, double> fitFeedforward(const Basis& b) {
  double a11 = 0, a12 = 0, a22 = 0, c1 = 0, c2 = 0;
  for (std::size_t k = 0; k < b.e0.size(); ++k) {
    a11 += b.b1[k] * b.b1[k];
    a12 += b.b1[k] * b.b2[k];
    a22 += b.b2[k] * b.b2[k];
    c1 += b.b1[k] * b.e0[k];
    c2 += b.b2[k] * b.e0[k];
  }
  const double det = a11 * a22 - a12 * a12;
  double f1 = det > 0.0 ? (c1 * a22 - c2 * a12) / det : 0.0;
  double f2 = det > 0.0 ? (a11 * c2 - a12 * c1) / det : 0.0;
  if (f1 < 0.0 || f2 < 0.0) {  // the best on an edge of the allowed quadrant
    const double only1 = a11 > 0.0 ? std::max(0.0, c1 / a11) : 0.0;
    const double only2 = a22 > 0.0 ? std::max(0.0, c2 / a22) : 0.0;
    const auto cost = [&](double x, double y) {
      return a11 * x * x + 2.0 * a12 * x * y + a22 * y * y - 2.0 * (c1 * x + c2 * y);
    };
    if (cost(only1, 0.0) <= cost(0.0, only2))
      f1 = only1, f2 = 0.0;
    else
      f1 = 0.0, f2 = only2;
  }
  return {f1, f2};
}

std::vector<double> relative(const std::vector<double>& r) {
  std::vector<double> out(r);
  for (double& x : out) x -= r.front();
  return out;
}

struct Candidate {
  PidFfGains gains;
  double ms = std::numeric_limits<double>::infinity();
  double error = std::numeric_limits<double>::infinity();  // inf: not allowed
};

}  // namespace

double predictedRmsError(const PidFfGains& gains, const TransferFunction& plant,
                         const std::vector<double>& reference) {
  const std::optional<Loop> loop = closeLoop(gains, plant);
  if (!loop) return std::numeric_limits<double>::infinity();
  return linearError(basis(*loop, relative(reference), plant.sampleTime()), gains.ff1, gains.ff2);
}

PidFfTuning tunePidFf(const TransferFunction& plant, const std::vector<double>& reference,
                      double max_sensitivity, const PidFfScore& score) {
  if (reference.size() < 3) throw DesignError("pid_ff tuning: the reference needs >= 3 samples");
  for (double x : reference)
    if (!std::isfinite(x)) throw DesignError("pid_ff tuning: a non-finite reference sample");
  if (!(max_sensitivity > 1.0) || !std::isfinite(max_sensitivity))
    throw DesignError("pid_ff tuning: the peak sensitivity bound must be finite and > 1");
  const double ts = plant.sampleTime();
  const std::vector<double> r = relative(reference);
  double least_ms = std::numeric_limits<double>::infinity();
  const auto evaluate = [&](double p, double i) {
    Candidate c;
    c.gains.p = p;
    c.gains.i = i;
    const std::optional<Loop> loop = closeLoop(c.gains, plant);
    if (!loop) return c;
    least_ms = std::min(least_ms, loop->ms);
    c.ms = loop->ms;
    if (!(loop->ms <= max_sensitivity)) return c;
    const Basis b = basis(*loop, r, ts);
    const auto [f1, f2] = fitFeedforward(b);
    c.gains.ff1 = f1;
    c.gains.ff2 = f2;
    c.error = score ? score(c.gains) : linearError(b, f1, f2);
    if (!std::isfinite(c.error)) c.error = std::numeric_limits<double>::infinity();
    return c;
  };
  // Pgain 1 to 1000 1/s; Igain 0, or Pgain times 0.1 to 1000 rad/s (the PI zero's corner).
  Candidate best;
  for (int a = 0; a <= 36; ++a) {
    const double p = std::pow(10.0, a / 12.0);
    for (int b = -1; b <= 24; ++b) {
      const double corner = b < 0 ? 0.0 : 0.1 * std::pow(10.0, b / 6.0);
      const Candidate c = evaluate(p, corner * p);
      if (c.error < best.error) best = c;
    }
  }
  if (!std::isfinite(best.error)) {
    std::ostringstream msg;
    msg << "pid_ff tuning: no gains meet the peak sensitivity bound Ms <= " << max_sensitivity
        << " (the least found: " << least_ms << ")";
    throw DesignError(msg.str());
  }
  // Pattern search in log(P), log(I / P) from the best grid point, halving the step.
  double lp = std::log(best.gains.p);
  double li = best.gains.i > 0.0 ? std::log(best.gains.i / best.gains.p) : 0.0;
  const bool integral = best.gains.i > 0.0;
  for (double step = std::log(10.0) / 24.0; step > 1e-4; step *= 0.5) {
    bool moved = true;
    while (moved) {
      moved = false;
      for (const auto& [dp, di] : {std::pair{1.0, 0.0}, {-1.0, 0.0}, {0.0, 1.0}, {0.0, -1.0}}) {
        if (!integral && di != 0.0) continue;
        const double np = lp + dp * step, ni = li + di * step;
        const Candidate c = evaluate(std::exp(np), integral ? std::exp(ni) * std::exp(np) : 0.0);
        if (c.error < best.error) {
          best = c, lp = np, li = ni, moved = true;
          break;
        }
      }
    }
  }
  return PidFfTuning{best.gains, best.ms, best.error};
}

}  // namespace pmfbc_motion
