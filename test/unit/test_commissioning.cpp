// Commissioning from identified models (identify/commissioning.hpp): the identified velocity
// loops replace the config's by axis name, optionally reduced for the design; case (vi) designed
// on the models identified from the simulated axes (friction on, bias PRBS) has predicted margins
// close to the ones of the design on the true plants, and on the 5 m/min circle its RMS contour
// and tracking errors are within 20 % of the cell designed from the true models (eq. 5-6); the
// near pole-zero pairs of the fits are what has to go first.
#include <gtest/gtest.h>

#include "cell_simulation.hpp"
#include "identify_support.hpp"
#include "pmfbc_motion/design/design_error.hpp"
#include "pmfbc_motion/identify/commissioning.hpp"

namespace pmfbc_motion {
namespace {

MachineModel modelsOf(const std::vector<std::string>& names,
                      const std::vector<TransferFunction>& plants) {
  MachineModel m;
  m.sample_time = test::kTs;
  m.axis_names = names;
  m.plants = plants;
  m.nominal = plants;
  return m;
}

TEST(Commissioning, IdentifiedModelsReplaceTheConfigsByAxisName) {
  const MachineModel& cfg = test::paperConfig().machine;
  const TransferFunction hidden({0.0, 0.25, 0.15}, {1.0, -0.7, 0.12}, test::kTs);
  const MachineModel m = withIdentifiedModels(cfg, modelsOf({"y"}, {hidden}), {});
  EXPECT_EQ(m.plants[1].num().coefficients(), hidden.num().coefficients());
  EXPECT_EQ(m.nominal[1].den().coefficients(), hidden.den().coefficients());
  EXPECT_EQ(m.plants[0].num().coefficients(), cfg.plants[0].num().coefficients()) << "x kept";
  EXPECT_EQ(m.nominal[0].num().coefficients(), cfg.nominal[0].num().coefficients()) << "x kept";
  // Reduced for the design: the 5th-order true X loop as a DC-matched 3rd-order nominal model.
  const MachineModel r = withIdentifiedModels(cfg, modelsOf({"x"}, {cfg.plants[0]}), {0.05, 3});
  EXPECT_EQ(r.nominal[0].den().degree(), 3u);
  EXPECT_NEAR(r.nominal[0].dcGain(), cfg.plants[0].dcGain(), 1e-12);
  EXPECT_EQ(r.plants[0].den().degree(), 5u) << "the margins are checked on the full model";
  // A 2nd-order model is not "reduced" to 3.
  EXPECT_EQ(
      withIdentifiedModels(cfg, modelsOf({"y"}, {hidden}), {0.05, 3}).nominal[1].den().degree(),
      2u);

  const auto refused = [&](const MachineModel& found, const std::string& part) {
    try {
      withIdentifiedModels(cfg, found, {});
      ADD_FAILURE() << "accepted; expected a refusal naming '" << part << "'";
    } catch (const IdentifyError& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  };
  refused(modelsOf({"q"}, {hidden}), "identified axis 'q' is unknown");
  refused(modelsOf({}, {}), "name no axes");
  MachineModel slow = modelsOf({"x"}, {TransferFunction({0.0, 0.25}, {1.0, -0.7}, 2e-3)});
  slow.sample_time = 2e-3;
  refused(slow, "sample_time");
}

TEST(Commissioning, CaseViFromIdentifiedModelsWithinTwentyPercentOfTheTrueModelsDesign) {
  const MachineConfig& cfg = test::paperConfig();
  const MachineModel& truth = cfg.machine;
  const CaseSpec& vi = cfg.caseSpec("vi");
  const Excitation e = prbsExcitation(PrbsSpec{0.03, 0.02, 12, 1, 2, 200}, test::kTs, {0.1, 0.3});
  std::vector<TransferFunction> found;
  for (std::size_t i = 0; i < truth.axis_names.size(); ++i)
    found.push_back(
        test::identifyFrom(
            test::run(truth.plants[i], e, true, 0.5e-6, 11 + static_cast<std::uint32_t>(i)), e)
            .model);
  const Commissioning from_truth =
      commission(truth, modelsOf(truth.axis_names, truth.plants), vi, {});
  const Commissioning from_found = commission(truth, modelsOf(truth.axis_names, found), vi, {});
  const Commissioning reduced = commission(truth, modelsOf(truth.axis_names, found), vi, {0.05, 3});
  for (std::size_t i = 0; i < truth.axis_names.size(); ++i) {
    const StabilityMargins& t = from_truth.margins[i];
    const StabilityMargins& f = from_found.margins[i];
    std::printf(
        "case vi %s predicted margins: true models %.2f dB / %.1f deg / %.3f, identified "
        "%.2f dB / %.1f deg / %.3f, identified reduced to 3 %.2f dB / %.1f deg / %.3f\n",
        truth.axis_names[i].c_str(), t.gain_margin_db, t.phase_margin_deg, t.modulus_margin,
        f.gain_margin_db, f.phase_margin_deg, f.modulus_margin, reduced.margins[i].gain_margin_db,
        reduced.margins[i].phase_margin_deg, reduced.margins[i].modulus_margin);
    EXPECT_NEAR(f.gain_margin_db, t.gain_margin_db, 1.0) << truth.axis_names[i];
    EXPECT_NEAR(f.phase_margin_deg, t.phase_margin_deg, 5.0) << truth.axis_names[i];
    // The prediction holds on the true plant: the identified design's actual margins.
    const StabilityMargins actual = axisMargins(from_found.design.axes[i], truth.plants[i]);
    EXPECT_NEAR(actual.gain_margin_db, f.gain_margin_db, 1.0) << truth.axis_names[i];
    EXPECT_NEAR(actual.phase_margin_deg, f.phase_margin_deg, 5.0) << truth.axis_names[i];
  }
  const double feed = 5.0 / 60.0;
  const test::Errors t = test::runCircle(from_truth.design, "true models", feed);
  const test::Errors f = test::runCircle(from_found.design, "identified", feed);
  const test::Errors r = test::runCircle(reduced.design, "ident. red 3", feed);
  const test::Errors c = test::runCircle(designCell(truth, vi), "config (7-8)", feed);
  EXPECT_NEAR(f.contour_rms, t.contour_rms, 0.2 * t.contour_rms);
  EXPECT_NEAR(f.tracking_rms, t.tracking_rms, 0.2 * t.tracking_rms);
  // Reduced to the paper's third order, against the paper's reduced models (eq. 7-8) of the true
  // plants: like for like.
  EXPECT_NEAR(r.contour_rms, c.contour_rms, 0.2 * c.contour_rms);
  EXPECT_NEAR(r.tracking_rms, c.tracking_rms, 0.2 * c.tracking_rms);
  // Without the cancellation the spurious pairs of the 6th-order fits (a zero pair at radius 0.88
  // on X, a zero at -0.98 on Y, each next to a pole) enter every axis's PMFBC loop: the matched
  // closed loop is unstable.
  EXPECT_THROW(commission(truth, modelsOf(truth.axis_names, found), vi, {0.0, 0}), DesignError);
  EXPECT_GT(from_found.cancelled[0] + from_found.cancelled[1], 0u);
}

}  // namespace
}  // namespace pmfbc_motion
