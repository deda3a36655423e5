#include "pmfbc_motion/config/design_report.hpp"

#include <charconv>
#include <cmath>
#include <iomanip>

#include "pmfbc_motion/design/baseline_designer.hpp"
#include "pmfbc_motion/design/frequency_response.hpp"
#include "pmfbc_motion/design/stability_margins.hpp"

namespace pmfbc_motion {

std::string formatNumber(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof(buf), v);
  return std::string(buf, r.ptr);
}

std::string formatList(const std::vector<double>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + formatNumber(v[i]);
  return s + "]";
}

namespace {

std::string tfYaml(const TransferFunction& tf) {
  return "{num: " + formatList(tf.num().coefficients()) +
         ", den: " + formatList(tf.den().coefficients()) + "}";
}

void writeColumns(std::ostream& out, const std::string& name) {
  out << "," << name << "_mag_db," << name << "_phase_deg";
}

void writeValue(std::ostream& out, Complex h) {
  out << "," << formatNumber(magnitudeDb(h)) << "," << formatNumber(phaseDeg(h));
}

std::string yamlNumber(double v) {
  if (std::isinf(v)) return v > 0 ? ".inf" : "-.inf";
  if (std::isnan(v)) return ".nan";
  return formatNumber(v);
}

}  // namespace

void writeDesignYaml(std::ostream& out, const CellDesign& design, const std::string& description,
                     const MachineModel* machine) {
  out << "case: " << design.case_name << "\n";
  if (!description.empty()) out << "description: " << description << "\n";
  out << "sample_time: " << formatNumber(design.sample_time) << "\n";
  out << "matched: " << (design.matched ? "true" : "false") << "\n";
  out << "axes:\n";
  for (const AxisDesign& a : design.axes) {
    out << "  " << a.name << ":\n";
    out << "    feedback: " << tfYaml(a.feedback) << "\n";
    out << "    closed_loop: " << tfYaml(a.closed_loop) << "\n";
    if (!a.feedforward.num().isZero()) out << "    feedforward: " << tfYaml(a.feedforward) << "\n";
    if (a.friction)
      out << "    friction_ff: {coulomb: " << formatNumber(a.friction->coulomb)
          << ", stiction: " << formatNumber(a.friction->stiction)
          << ", stribeck: " << formatNumber(a.friction->stribeck)
          << ", viscous: " << formatNumber(a.friction->viscous)
          << ", band: " << formatNumber(a.friction->band) << "}\n";
    if (a.ddob) {
      out << "    ddob: {q_num: " << formatList(a.ddob->q.num().coefficients())
          << ", q_den: " << formatList(a.ddob->q.den().coefficients())
          << ", nominal_num: " << formatList(a.ddob->nominal.num().coefficients())
          << ", nominal_den: " << formatList(a.ddob->nominal.den().coefficients());
      if (a.lemma31)
        out << ", lemma31_max_pole_radius: " << formatNumber(a.lemma31->max_pole_radius);
      out << "}\n";
    }
    if (machine != nullptr) {
      const std::size_t i = static_cast<std::size_t>(&a - design.axes.data());
      const StabilityMargins m = axisMargins(a, loopPlant(*machine, i));
      out << "    margins: {gain_db: " << yamlNumber(m.gain_margin_db)
          << ", phase_crossover_rad_s: " << yamlNumber(m.phase_crossover)
          << ", phase_deg: " << yamlNumber(m.phase_margin_deg)
          << ", gain_crossover_rad_s: " << yamlNumber(m.gain_crossover)
          << ", modulus: " << yamlNumber(m.modulus_margin) << "}\n";
    }
    if (a.zpetc) {
      out << "    zpetc: {preview: " << a.zpetc->preview
          << ", fir: " << formatList(a.zpetc->fir.coefficients())
          << ", causal_num: " << formatList(a.zpetc->causal.num().coefficients())
          << ", causal_den: " << formatList(a.zpetc->causal.den().coefficients())
          << ", symmetric: " << formatList(a.zpetc->symmetric);
      const auto ft = [&a](double w) { return a.zpetc->at(w) * a.closed_loop.at(w); };
      out << ", unity_gain_band_rad_s: "
          << formatNumber(unityGainBand(ft, 0.5, M_PI / design.sample_time, 1.0)) << "}\n";
    }
  }
  out << "closed_loop: " << tfYaml(design.axes.front().closed_loop) << "\n";
}

void writeBodeCsv(std::ostream& out, const CellDesign& design, const MachineModel& machine,
                  double w_max, std::size_t points) {
  out << "w_rad_s";
  for (const AxisDesign& a : design.axes) {
    writeColumns(out, a.name + "_T");
    writeColumns(out, a.name + "_T_true_plant");
    writeColumns(out, a.name + "_plant");
    writeColumns(out, a.name + "_nominal");
    if (a.ddob) writeColumns(out, a.name + "_QN");
    if (a.zpetc) writeColumns(out, a.name + "_FT");
  }
  out << "\n";
  std::vector<TransferFunction> true_loops;
  for (std::size_t i = 0; i < design.axes.size(); ++i)
    true_loops.push_back(
        design.axes[i].feedback.series(positionPlant(loopPlant(machine, i))).feedback());
  for (double w : logSpace(1.0, w_max, points)) {
    out << formatNumber(w);
    for (std::size_t i = 0; i < design.axes.size(); ++i) {
      const AxisDesign& a = design.axes[i];
      writeValue(out, a.closed_loop.at(w));
      writeValue(out, true_loops[i].at(w));
      writeValue(out, machine.plants[i].at(w));
      writeValue(out, machine.nominal[i].at(w));
      if (a.ddob)
        writeValue(out,
                   a.ddob->q.at(w) * a.ddob->nominal.num().onUnitCircle(w, design.sample_time));
      if (a.zpetc) writeValue(out, a.zpetc->at(w) * a.closed_loop.at(w));
    }
    out << "\n";
  }
}

void writeReductionReport(std::ostream& out, const std::string& label,
                          const std::vector<std::string>& axes,
                          const std::vector<TransferFunction>& full,
                          const std::vector<TransferFunction>& given,
                          const std::vector<TransferFunction>& reduced, double w_max) {
  const std::vector<double> w = logSpace(1.0, w_max, 1000);
  out << label << ":\n";
  out << "  up_to_rad_s: " << formatNumber(w_max) << "\n";
  for (std::size_t i = 0; i < axes.size(); ++i) {
    const TransferFunction g = given[i].normalized();
    const TransferFunction r = reduced[i].normalized();
    out << "  " << axes[i] << ":\n";
    out << "    printed_num:  " << formatList(g.num().coefficients()) << "\n";
    out << "    computed_num: " << formatList(r.num().coefficients()) << "\n";
    out << "    printed_den:  " << formatList(g.den().coefficients()) << "\n";
    out << "    computed_den: " << formatList(r.den().coefficients()) << "\n";
    double dn = 0.0;
    double dd = 0.0;
    for (std::size_t k = 0; k < std::max(g.num().size(), r.num().size()); ++k)
      dn = std::max(dn, std::abs(g.num()[k] - r.num()[k]));
    for (std::size_t k = 0; k < std::max(g.den().size(), r.den().size()); ++k)
      dd = std::max(dd, std::abs(g.den()[k] - r.den()[k]));
    const auto at = [](const TransferFunction& tf) { return [tf](double v) { return tf.at(v); }; };
    out << "    max_num_difference: " << formatNumber(dn) << "\n";
    out << "    max_den_difference: " << formatNumber(dd) << "\n";
    out << "    max_response_difference_computed_vs_printed: "
        << formatNumber(maxRelativeDifference(at(r), at(g), w)) << "\n";
    out << "    max_response_difference_printed_vs_full: "
        << formatNumber(maxRelativeDifference(at(g), at(full[i]), w)) << "\n";
    out << "    max_response_difference_computed_vs_full: "
        << formatNumber(maxRelativeDifference(at(r), at(full[i]), w)) << "\n";
  }
}

}  // namespace pmfbc_motion
