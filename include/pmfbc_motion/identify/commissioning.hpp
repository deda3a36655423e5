// From identified models to a design, before anything is used ("excite, record, fit, reduce,
// design, show, and only then use"): the machine with the identified velocity
// loops in place of the config's, a controller case designed on it, and each axis's predicted
// stability margins (design/stability_margins.hpp) on the identified model. Nothing here touches a
// running cell: the identifier reports the prediction, the cell designer applies it on request.
#pragma once

#include <cstddef>
#include <vector>

#include "pmfbc_motion/design/cell_designer.hpp"
#include "pmfbc_motion/design/minimal_realization.hpp"
#include "pmfbc_motion/design/stability_margins.hpp"

namespace pmfbc_motion {

struct ModelPreparation {
  // Pole-zero pairs closer than this in the z-plane are cancelled first (design/
  // minimal_realization.hpp): a fit of too high an order leaves such pairs, and PMFBC would carry
  // one outside the unacceptable radius into every axis's loop.
  double cancel_tolerance = 0.05;
  // > 0 and below the model's order: the nominal (design) model is the DC-matched balanced
  // truncation to this order, as the paper's eq. (7)-(8) are of eq. (5)-(6).
  std::size_t reduce_order = 0;
};

// `identified` holds models by axis name (any subset of the machine's axes; the others keep the
// config's models). Each identified model, its near pole-zero pairs cancelled, becomes the axis's
// plant (what Lemma 3.1 and the margins are checked on) and its nominal model, or the reduced
// model as the nominal one. Throws IdentifyError for an axis the machine does not have, another
// sample time or no models; DesignError for a model that cannot be reduced.
MachineModel withIdentifiedModels(const MachineModel& machine, const MachineModel& identified,
                                  const ModelPreparation& preparation);

struct Commissioning {
  MachineModel machine;                   // withIdentifiedModels
  std::vector<std::size_t> cancelled;     // pole-zero pairs cancelled, per identified axis
  CellDesign design;                      // the case designed on it
  std::vector<StabilityMargins> margins;  // per axis, on the identified (plant) model
};

// Throws IdentifyError (as above) or DesignError for a case that cannot be designed.
Commissioning commission(const MachineModel& machine, const MachineModel& identified,
                         const CaseSpec& spec, const ModelPreparation& preparation);

}  // namespace pmfbc_motion
