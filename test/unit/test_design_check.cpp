// The check every design passes before it runs (control/design_check.hpp): the paper's cases pass
// on the machine's true plants within the configured limits, in every config of the package; a
// design that would not run safely is refused with the reason (feedback gains 30 times too high,
// a DDOB filter that is not stable, a ZPETC that scales the reference, another sample time); the
// modulus-margin limit is the margin stability_margins.hpp computes, to the digit.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "pmfbc_motion/control/design_check.hpp"
#include "pmfbc_motion/design/stability_margins.hpp"
#include "test_support.hpp"

namespace pmfbc_motion {
namespace {

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(DesignCheck, EveryCaseOfEveryConfigPassesOnItsPlants) {
  int checked = 0;
  for (const auto& entry : std::filesystem::directory_iterator(test::sourcePath("config"))) {
    if (entry.path().extension() != ".yaml") continue;
    const MachineConfig cfg = loadMachineConfig(entry.path().string());
    for (const std::string& name : cfg.case_names) {
      const CellDesign d = designCell(cfg.machine, cfg.caseSpec(name));
      for (std::size_t i = 0; i < d.axes.size(); ++i) {
        EXPECT_EQ(checkAxisDesign(runtimeDesign(d.axes[i]), loopPlant(cfg.machine, i), 8,
                                  cfg.design_limits),
                  "")
            << entry.path().filename() << " case " << name << " axis " << d.axes[i].name;
        ++checked;
      }
    }
  }
  EXPECT_GE(checked, 6 * 2 * 3) << "the three machine configs, six cases each";
}

TEST(DesignCheck, FeedbackGainsThirtyTimesTooHighAreAnUnstableLoop) {
  const CellDesign d = test::paperCase("vi");
  AxisRuntimeDesign r = runtimeDesign(d.axes[0]);
  r.feedback = TransferFunction(r.feedback.num() * 30.0, r.feedback.den(), r.feedback.sampleTime());
  const std::string why = checkAxisDesign(r, loopPlant(test::paperConfig().machine, 0), 8, {});
  EXPECT_TRUE(contains(why, "the closed loop on the machine's model is unstable")) << why;
}

TEST(DesignCheck, TheModulusMarginLimitIsTheMarginOfTheLoop) {
  const CellDesign d = test::paperCase("vi");
  const TransferFunction plant = loopPlant(test::paperConfig().machine, 1);
  const double margin = axisMargins(d.axes[1], plant).modulus_margin;  // 0.365 (y, case vi)
  EXPECT_NEAR(margin, 0.3654, 1e-4);
  const AxisRuntimeDesign r = runtimeDesign(d.axes[1]);
  EXPECT_EQ(checkAxisDesign(r, plant, 8, DesignLimits{margin - 1e-9}), "");
  const std::string why = checkAxisDesign(r, plant, 8, DesignLimits{0.5});
  EXPECT_TRUE(contains(why,
                       "modulus margin min |1 + L| on the machine's model is 0.365, below "
                       "the 0.500 allowed (peak sensitivity 2.74 above 2.00)"))
      << why;
}

TEST(DesignCheck, RefusesAnUnstableDdobFilterAScalingZpetcAndAnotherSampleTime) {
  const CellDesign d = test::paperCase("vi");
  const TransferFunction plant = loopPlant(test::paperConfig().machine, 0);
  const AxisRuntimeDesign good = runtimeDesign(d.axes[0]);

  AxisRuntimeDesign q = good;
  q.q = TransferFunction(q.q.num(), Polynomial({1.0, -1.5}), q.q.sampleTime());  // pole at 1.5
  EXPECT_TRUE(contains(checkAxisDesign(q, plant, 8, {}), "DDOB filter Q"))
      << checkAxisDesign(q, plant, 8, {});

  AxisRuntimeDesign z = good;
  z.fir = z.fir * 2.0;
  const std::string zwhy = checkAxisDesign(z, plant, 8, {});
  EXPECT_TRUE(contains(zwhy, "the ZPETC's DC gain is 2, not 1")) << zwhy;

  AxisRuntimeDesign t = good;
  t.feedback = TransferFunction(t.feedback.num(), t.feedback.den(), 0.002);
  const std::string twhy = checkAxisDesign(t, plant, 8, {});
  EXPECT_TRUE(contains(twhy, "sampled at 0.002 s, the machine at 0.001 s")) << twhy;

  EXPECT_TRUE(contains(checkAxisDesign(good, plant, 2, {}), "preview")) << "above max_preview";
}

}  // namespace
}  // namespace pmfbc_motion
