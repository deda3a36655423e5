#include "design_conversion.hpp"

#include <cmath>

#include "pmfbc_motion/design/design_error.hpp"

namespace pmfbc_motion {
namespace {

// Far above any design's (the paper's longest filter has 12), far below what would take a block
// long to check or run: a message from anyone may carry a polynomial of any length.
constexpr std::size_t kMaxCoefficients = 64;

std::vector<double> coefficients(const TransferFunction& tf, bool num) {
  return num ? tf.num().coefficients() : tf.den().coefficients();
}

TransferFunction transferFunction(const std::string& axis, const char* name,
                                  const std::vector<double>& num, const std::vector<double>& den,
                                  double ts) {
  const auto check = [&](const std::vector<double>& c, const char* part) {
    if (c.empty()) throw DesignError("axis " + axis + ": " + name + "_" + part + ": empty");
    if (c.size() > kMaxCoefficients)
      throw DesignError("axis " + axis + ": " + name + "_" + part + ": " +
                        std::to_string(c.size()) + " coefficients, more than " +
                        std::to_string(kMaxCoefficients));
    for (double x : c)
      if (!std::isfinite(x))
        throw DesignError("axis " + axis + ": " + name + "_" + part + ": non-finite coefficient");
  };
  check(num, "num");
  check(den, "den");
  if (den[0] == 0.0) throw DesignError("axis " + axis + ": " + name + "_den[0] is 0");
  return TransferFunction(Polynomial(num), Polynomial(den), ts);
}

}  // namespace

CellDesignCoefficients toMessage(const CellDesign& design, std::uint32_t design_id,
                                 std::uint64_t switch_cycle, std::size_t max_preview,
                                 const std::string& description) {
  CellDesignCoefficients m;
  m.design_id = design_id;
  m.case_name = design.case_name;
  m.description = description;
  m.switch_cycle = switch_cycle;
  m.sample_time = design.sample_time;
  m.matched = design.matched;
  m.max_preview = static_cast<std::uint32_t>(max_preview);
  for (const AxisDesign& a : design.axes) {
    AxisCoefficients c;
    c.axis = a.name;
    c.feedback_num = coefficients(a.feedback, true);
    c.feedback_den = coefficients(a.feedback, false);
    c.closed_loop_num = coefficients(a.closed_loop, true);
    c.closed_loop_den = coefficients(a.closed_loop, false);
    if (!a.feedforward.num().isZero()) {
      c.feedforward_num = coefficients(a.feedforward, true);
      c.feedforward_den = coefficients(a.feedforward, false);
    }
    if (a.friction)
      c.friction_ff = {a.friction->coulomb, a.friction->stiction, a.friction->stribeck,
                       a.friction->viscous, a.friction->band};
    c.ddob = a.ddob.has_value();
    if (a.ddob) {
      c.q_num = coefficients(a.ddob->q, true);
      c.q_den = coefficients(a.ddob->q, false);
      c.nominal_num = coefficients(a.ddob->nominal, true);
      c.nominal_den = coefficients(a.ddob->nominal, false);
    }
    c.zpetc = a.zpetc.has_value();
    if (a.zpetc) {
      c.preview = static_cast<std::uint32_t>(a.zpetc->preview);
      c.fir = a.zpetc->fir.coefficients();
      c.causal_num = coefficients(a.zpetc->causal, true);
      c.causal_den = coefficients(a.zpetc->causal, false);
    }
    m.axes.push_back(c);
  }
  return m;
}

AxisRuntimeDesign fromMessage(const AxisCoefficients& c, double ts) {
  if (!(ts > 0.0) || !std::isfinite(ts)) throw DesignError("sample_time must be > 0");
  AxisRuntimeDesign d;
  d.feedback = transferFunction(c.axis, "feedback", c.feedback_num, c.feedback_den, ts);
  d.feedforward = TransferFunction({0.0}, {1.0}, ts);
  if (!c.feedforward_num.empty() || !c.feedforward_den.empty())
    d.feedforward =
        transferFunction(c.axis, "feedforward", c.feedforward_num, c.feedforward_den, ts);
  if (!c.friction_ff.empty()) {
    if (c.friction_ff.size() != 5)
      throw DesignError("axis " + c.axis +
                        ": friction_ff: " + std::to_string(c.friction_ff.size()) +
                        " numbers, not 5 (coulomb, stiction, stribeck, viscous, band)");
    const std::vector<double>& f = c.friction_ff;
    d.friction = FrictionFeedforward{f[0], f[1], f[2], f[3], f[4]};
    try {
      checkFrictionFeedforward(*d.friction);
    } catch (const DesignError& e) {
      throw DesignError("axis " + c.axis + ": " + e.what());
    }
  }
  d.ddob = c.ddob;
  if (c.ddob) {
    d.q = transferFunction(c.axis, "q", c.q_num, c.q_den, ts);
    d.nominal = transferFunction(c.axis, "nominal", c.nominal_num, c.nominal_den, ts);
  }
  d.zpetc = c.zpetc;
  if (c.zpetc) {
    d.preview = c.preview;
    for (double x : c.fir)
      if (!std::isfinite(x)) throw DesignError("axis " + c.axis + ": fir: non-finite coefficient");
    if (c.fir.empty()) throw DesignError("axis " + c.axis + ": fir: empty");
    if (c.fir.size() > kMaxCoefficients)
      throw DesignError("axis " + c.axis + ": fir: more than " + std::to_string(kMaxCoefficients) +
                        " coefficients");
    if (c.preview > kMaxCoefficients)
      throw DesignError("axis " + c.axis + ": preview " + std::to_string(c.preview) +
                        " is more than " + std::to_string(kMaxCoefficients));
    d.fir = Polynomial(c.fir);
    d.causal = transferFunction(c.axis, "causal", c.causal_num, c.causal_den, ts);
  }
  return d;
}

const AxisCoefficients* findAxis(const CellDesignCoefficients& design, const std::string& axis) {
  for (const AxisCoefficients& a : design.axes)
    if (a.axis == axis) return &a;
  return nullptr;
}

}  // namespace pmfbc_motion
