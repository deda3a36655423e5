// Text forms of a cell design: the YAML the pmfbc_design tool prints (and the ROS designer can
// log; a ZPETC also reports the band [rad/s] where |F·T| stays within 0.5 dB, in 1 rad/s steps),
// the Bode CSV behind the paper's Figs. 2-6, 9 and 11, and the reduction report comparing a
// balanced truncation with the printed reduced models.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "pmfbc_motion/design/cell_designer.hpp"

namespace pmfbc_motion {

// Shortest decimal that reads back to the same double.
std::string formatNumber(double v);
std::string formatList(const std::vector<double>& v);

// With `machine`, each axis also gets `margins` (design/stability_margins.hpp) of its loop on the
// machine's plants (with its transport delay): gain [dB] and phase [deg] margins with their
// frequencies [rad/s], and min |1 + L|; .inf where a curve never crosses.
void writeDesignYaml(std::ostream& out, const CellDesign& design, const std::string& description,
                     const MachineModel* machine = nullptr);

// One row per frequency (log-spaced over [1, w_max] rad/s): for each axis the designed closed loop
// T, the closed loop on the true plant, the plant and its nominal model, Q·N_n (DDOB) and F·T
// (ZPETC) as magnitude [dB] and phase [deg].
void writeBodeCsv(std::ostream& out, const CellDesign& design, const MachineModel& machine,
                  double w_max, std::size_t points = 400);

// Under `label`: per axis the coefficients of `given` (e.g. the printed eq. 7-8) and `reduced`, the
// largest coefficient differences and the largest relative frequency-response differences
// (reduced vs given, given vs full, reduced vs full) up to w_max.
void writeReductionReport(std::ostream& out, const std::string& label,
                          const std::vector<std::string>& axes,
                          const std::vector<TransferFunction>& full,
                          const std::vector<TransferFunction>& given,
                          const std::vector<TransferFunction>& reduced, double w_max);

}  // namespace pmfbc_motion
