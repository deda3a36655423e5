// The /cell/design message and the core's design types, both ways. Everything that arrives is
// validated here: a message with non-finite or degenerate coefficients is rejected with the field
// named, never handed to a block.
#pragma once

#include <pmfbc_motion/CellDesignCoefficients.h>

#include <string>

#include "pmfbc_motion/control/axis_controller.hpp"
#include "pmfbc_motion/design/cell_designer.hpp"

namespace pmfbc_motion {

CellDesignCoefficients toMessage(const CellDesign& design, std::uint32_t design_id,
                                 std::uint64_t switch_cycle, std::size_t max_preview,
                                 const std::string& description);

// Throws DesignError naming the axis and field (e.g. "axis y: q_den: non-finite coefficient").
AxisRuntimeDesign fromMessage(const AxisCoefficients& axis, double sample_time);

// The entry for `axis`, or nullptr.
const AxisCoefficients* findAxis(const CellDesignCoefficients& design, const std::string& axis);

}  // namespace pmfbc_motion
