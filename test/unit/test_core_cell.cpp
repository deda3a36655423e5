// The whole core in closed loop, as the paper's experiment runs it: the designed controllers of
// each case on the simulated DYNA 1007 axes (true 5th-order loops, friction with stiction, 1 um
// encoder) following the 30 mm circle at 5 m/min. Checks the figures DESIGN.md derived
// independently for case (i) and the paper's orderings of the cases (Tables 1-2).
#include <gtest/gtest.h>

#include "cell_simulation.hpp"

namespace pmfbc_motion {
namespace {

using test::Errors;

Errors runCircle(const std::string& case_name, double feed) {
  const MachineConfig& cfg = test::paperConfig();
  return test::runCircle(designCell(cfg.machine, cfg.caseSpec(case_name)), "case " + case_name,
                         feed);
}

TEST(CoreCell, CaseIOnTheFastCircleMatchesTheIndependentSimulation) {
  // DESIGN.md: 0.14 mm RMS contour, 0.43 mm roundness, 1.1 mm RMS tracking (paper: 0.13,
  // 0.41, 1.02).
  const Errors i = runCircle("i", 5.0 / 60.0);
  EXPECT_NEAR(i.contour_rms, 0.14e-3, 0.015e-3);
  EXPECT_NEAR(i.roundness, 0.43e-3, 0.04e-3);
  EXPECT_NEAR(i.tracking_rms, 1.1e-3, 0.1e-3);
}

TEST(CoreCell, TheCasesOrderAsInThePaper) {
  const double fast = 5.0 / 60.0;
  const Errors i = runCircle("i", fast);
  const Errors iv = runCircle("iv", fast);
  const Errors v = runCircle("v", fast);
  const Errors vi = runCircle("vi", fast);
  EXPECT_LT(iv.contour_rms, i.contour_rms / 5.0) << "matched loops contour far better";
  EXPECT_LT(v.contour_rms, i.contour_rms / 3.0) << "DDOB: contour below a third of case (i)'s";
  EXPECT_LT(v.roundness, iv.roundness) << "DDOB removes the friction's roundness error";
  EXPECT_LT(vi.tracking_rms, i.tracking_rms / 100.0) << "ZPETC: tracking below 1/100 of case (i)'s";
  EXPECT_LT(vi.contour_rms, v.contour_rms);
  EXPECT_NEAR(iv.tracking_rms, i.tracking_rms, 0.2 * i.tracking_rms)
      << "feedback alone keeps the servo lag";
  // Low speed, where friction dominates: the DDOB's gain is largest (Table 2).
  const Errors iv_slow = runCircle("iv", 0.6 / 60.0);
  const Errors v_slow = runCircle("v", 0.6 / 60.0);
  EXPECT_LT(v_slow.contour_rms, iv_slow.contour_rms / 5.0);
  // Deterministic: the same run gives the same numbers, bit for bit.
  const Errors again = runCircle("vi", fast);
  EXPECT_EQ(again.contour_rms, vi.contour_rms);
  EXPECT_EQ(again.tracking_rms, vi.tracking_rms);
}

}  // namespace
}  // namespace pmfbc_motion
