#include "pmfbc_motion/identify/commissioning.hpp"

#include <algorithm>
#include <cmath>

#include "pmfbc_motion/design/balanced_truncation.hpp"
#include "pmfbc_motion/identify/excitation.hpp"

namespace pmfbc_motion {
namespace {

MachineModel prepare(const MachineModel& machine, const MachineModel& identified,
                     const ModelPreparation& preparation, std::vector<std::size_t>* cancelled) {
  if (identified.axis_names.empty() || identified.plants.size() != identified.axis_names.size())
    throw IdentifyError("the identified models name no axes");
  if (std::abs(identified.sample_time - machine.sample_time) > 1e-12 * machine.sample_time)
    throw IdentifyError("the identified models' sample_time " +
                        std::to_string(identified.sample_time) + " s is not the machine's " +
                        std::to_string(machine.sample_time) + " s");
  MachineModel m = machine;
  for (std::size_t j = 0; j < identified.axis_names.size(); ++j) {
    const std::string& name = identified.axis_names[j];
    const auto it = std::find(m.axis_names.begin(), m.axis_names.end(), name);
    if (it == m.axis_names.end()) throw IdentifyError("identified axis '" + name + "' is unknown");
    const auto i = static_cast<std::size_t>(it - m.axis_names.begin());
    const MinimalRealization v =
        cancelNearPoleZeroPairs(identified.plants[j], preparation.cancel_tolerance);
    if (cancelled) cancelled->push_back(v.cancelled);
    m.plants[i] = v.model;
    const std::size_t order = std::max(v.model.den().degree(), v.model.num().degree());
    const std::size_t r = preparation.reduce_order;
    m.nominal[i] = r > 0 && r < order ? balancedTruncation(v.model, r, true).model : v.model;
  }
  return m;
}

}  // namespace

MachineModel withIdentifiedModels(const MachineModel& machine, const MachineModel& identified,
                                  const ModelPreparation& preparation) {
  return prepare(machine, identified, preparation, nullptr);
}

Commissioning commission(const MachineModel& machine, const MachineModel& identified,
                         const CaseSpec& spec, const ModelPreparation& preparation) {
  Commissioning c;
  c.machine = prepare(machine, identified, preparation, &c.cancelled);
  c.design = designCell(c.machine, spec);
  for (std::size_t i = 0; i < c.design.axes.size(); ++i)
    c.margins.push_back(axisMargins(c.design.axes[i], loopPlant(c.machine, i)));
  return c;
}

}  // namespace pmfbc_motion
