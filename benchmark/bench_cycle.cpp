// Per-cycle cost of the runtime blocks: each block's step() on the paper's
// designs (PMFBC of the full-order case iii, DDOB with case v's 7th-order Q, ZPETC of case vi with
// its preview), one axis's whole chain (case vi), and the compute of a full 3-axis cycle (case vi
// of config/dyna1007_3axis.yaml: three chains and the simulated axes' sampling left out). Target:
// the 3-axis cycle under 1 us. Inputs are a slow sine, so no value settles to a constant.
#include <benchmark/benchmark.h>

#include <cmath>

#include "pmfbc_motion/config/machine_config.hpp"
#include "pmfbc_motion/control/axis_controller.hpp"

namespace {

using namespace pmfbc_motion;

constexpr std::size_t kMaxPreview = 8;

AxisRuntimeDesign design(const std::string& config, const std::string& case_name, std::size_t i) {
  const MachineConfig cfg = loadMachineConfig(std::string(PMFBC_SOURCE_DIR) + "/config/" + config);
  return runtimeDesign(designCell(cfg.machine, cfg.caseSpec(case_name)).axes[i]);
}

double input(std::uint64_t k) {
  return 0.03 * std::sin(1e-3 * static_cast<double>(k));
}

void pmfbcFullOrder(benchmark::State& state) {
  FeedbackBlock b(design("dyna1007.yaml", "iii", 0).feedback);
  std::uint64_t k = 0;
  for (auto _ : state) {
    const double x = input(++k);
    benchmark::DoNotOptimize(b.step(x, 0.999 * x));
  }
}
BENCHMARK(pmfbcFullOrder);

void ddobSeventhOrderQ(benchmark::State& state) {
  const AxisRuntimeDesign d = design("dyna1007.yaml", "v", 0);
  DdobBlock b(d.q, d.nominal);
  std::uint64_t k = 0;
  for (auto _ : state) {
    const double x = input(++k);
    b.applied(x);
    benchmark::DoNotOptimize(b.step(x, 0.99 * x));
  }
}
BENCHMARK(ddobSeventhOrderQ);

void zpetcWithPreview(benchmark::State& state) {
  const AxisRuntimeDesign d = design("dyna1007.yaml", "vi", 0);
  ZpetcBlock b(kMaxPreview, d.preview, d.fir, d.causal);
  std::uint64_t k = 0;
  for (auto _ : state) benchmark::DoNotOptimize(b.step(input(++k)));
}
BENCHMARK(zpetcWithPreview);

void axisChainCaseVi(benchmark::State& state) {
  AxisController c(design("dyna1007.yaml", "vi", 0), kMaxPreview);
  std::uint64_t k = 0;
  for (auto _ : state) {
    const double x = input(++k);
    benchmark::DoNotOptimize(c.step(x, 0.999 * x, 1e-4 * x));
  }
}
BENCHMARK(axisChainCaseVi);

void threeAxisCycleCaseVi(benchmark::State& state) {
  std::vector<AxisController> axes;
  for (std::size_t i = 0; i < 3; ++i)
    axes.emplace_back(design("dyna1007_3axis.yaml", "vi", i), kMaxPreview);
  std::uint64_t k = 0;
  double out[3];
  for (auto _ : state) {
    const double x = input(++k);
    for (std::size_t i = 0; i < 3; ++i) out[i] = axes[i].step(x, 0.999 * x, 1e-4 * x);
    benchmark::DoNotOptimize(out);
  }
}
BENCHMARK(threeAxisCycleCaseVi);

}  // namespace

// Off the cycle, at a design switch: one axis's blocks made from a design (case vi), what a block
// nodelet or the chain does when a design comes (with inline dispatch, maybe on the bridge's
// thread).
void axisBlocksFromDesignCaseVi(benchmark::State& state) {
  const AxisRuntimeDesign d = design("dyna1007.yaml", "vi", 0);
  for (auto _ : state) benchmark::DoNotOptimize(makeAxisBlocks(d, kMaxPreview));
}
BENCHMARK(axisBlocksFromDesignCaseVi);

BENCHMARK_MAIN();
