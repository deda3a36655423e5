#include "pmfbc_motion/design/cell_designer.hpp"

#include <sstream>

#include "pmfbc_motion/design/baseline_designer.hpp"
#include "pmfbc_motion/design/design_error.hpp"

namespace pmfbc_motion {
namespace {

[[noreturn]] void fail(const CaseSpec& spec, const std::string& where, const std::string& why) {
  std::ostringstream msg;
  msg << "case " << spec.name << (where.empty() ? "" : ", ") << where << ": " << why;
  throw DesignError(msg.str());
}

TransferFunction delayed(const TransferFunction& v, std::size_t d) {
  return d == 0 ? v : TransferFunction(Polynomial::delay(d) * v.num(), v.den(), v.sampleTime());
}

}  // namespace

TransferFunction loopPlant(const MachineModel& machine, std::size_t axis) {
  return delayed(machine.plants.at(axis), machine.transport_delay);
}

TransferFunction loopNominal(const MachineModel& machine, std::size_t axis) {
  return delayed(machine.nominal.at(axis), machine.transport_delay);
}

CellDesign designCell(const MachineModel& given, const CaseSpec& spec) {
  const std::size_t n = given.axis_names.size();
  if (n == 0 || given.plants.size() != n || given.nominal.size() != n)
    fail(spec, "",
         "the machine needs the same number (>= 1) of axis names, plants and nominal models");
  MachineModel machine = given;  // the loops the controllers see
  for (std::size_t i = 0; i < n; ++i) {
    machine.plants[i] = loopPlant(given, i);
    machine.nominal[i] = loopNominal(given, i);
  }
  const std::vector<TransferFunction>& design_plants =
      spec.model == DesignModel::kPlant ? machine.plants : machine.nominal;

  CellDesign cell;
  cell.case_name = spec.name;
  cell.sample_time = machine.sample_time;
  std::vector<TransferFunction> feedback;
  std::vector<TransferFunction> feedforward;
  std::vector<TransferFunction> closed;
  try {
    switch (spec.feedback) {
      case FeedbackKind::kProportional:
      case FeedbackKind::kMatchedDcGain: {
        std::vector<double> gains = spec.gains;
        if (spec.feedback == FeedbackKind::kMatchedDcGain)
          gains = matchedDcGains(design_plants, spec.reference_axis, spec.reference_gain);
        if (gains.size() != n) throw DesignError("gains: need one gain per axis");
        feedback = proportionalControllers(gains, machine.sample_time);
        for (std::size_t i = 0; i < n; ++i)
          closed.push_back(closedPositionLoop(feedback[i], design_plants[i]));
        break;
      }
      case FeedbackKind::kPmfbc: {
        PmfbcDesign p =
            designPmfbc(design_plants, PmfbcOptions{spec.alpha, machine.unacceptable_zero_radius});
        feedback = p.feedback;
        closed.assign(n, p.closed_loop);
        cell.matched = true;
        break;
      }
      case FeedbackKind::kPidFf: {
        if (spec.pid.size() != n) throw DesignError("pid: need one set of gains per axis");
        if (spec.ddob || spec.zpetc)
          throw DesignError("pid_ff is the conventional baseline: no DDOB or ZPETC with it");
        for (std::size_t i = 0; i < n; ++i) {
          const PidFfController c = pidFfController(spec.pid[i], machine.sample_time);
          feedback.push_back(c.feedback);
          feedforward.push_back(c.feedforward);
          // T = (K + F) P / (1 + K P) = (Kn + F Kd) Vn / (Kd Vd (1 - z^-1) + Kn Vn), F an FIR.
          const Polynomial& kn = c.feedback.num();
          const Polynomial& kd = c.feedback.den();
          const TransferFunction& v = design_plants[i];
          closed.emplace_back((kn + c.feedforward.num() * kd) * v.num(),
                              positionLoopCharacteristic(c.feedback, v), machine.sample_time);
          if (!closed.back().isStable())
            throw DesignError("axis " + machine.axis_names[i] + ": the closed loop is unstable");
        }
        break;
      }
    }
  } catch (const DesignError& e) {
    fail(spec, "feedback", e.what());
  }
  try {
    if (spec.friction) checkFrictionFeedforward(*spec.friction);
  } catch (const DesignError& e) {
    fail(spec, "", e.what());
  }

  for (std::size_t i = 0; i < n; ++i) {
    const std::string& axis = machine.axis_names[i];
    AxisDesign a{
        axis,
        feedback[i],
        closed[i],
        feedforward.empty() ? TransferFunction({0.0}, {1.0}, machine.sample_time) : feedforward[i],
        std::nullopt,
        std::nullopt,
        std::nullopt,
        std::nullopt};
    try {
      if (spec.ddob) {
        a.ddob = designDdob(design_plants[i], *spec.ddob);
        a.lemma31 = checkLemma31(*a.ddob, machine.plants[i]);
      }
      a.friction = spec.friction;
      if (spec.zpetc) {
        ZpetcOptions z = *spec.zpetc;
        z.unacceptable_zero_radius = machine.unacceptable_zero_radius;
        a.zpetc = designZpetc(closed[i], z);
      }
    } catch (const DesignError& e) {
      fail(spec, "axis " + axis, e.what());
    }
    if (a.lemma31 && !a.lemma31->stable)
      fail(spec, "axis " + axis + " DDOB", "Lemma 3.1 fails: " + a.lemma31->reason);
    cell.axes.push_back(std::move(a));
  }
  return cell;
}

}  // namespace pmfbc_motion
