// Design-time benchmark: the paper's six cases together, and
// PMFBC + DDOB + optimal ZPETC for three axes with 8th-order plants. Targets: < 5 ms and < 20 ms.
// Run with `make bench`; the config is parsed once, outside the timed loop.
#include <benchmark/benchmark.h>

#include "../test/unit/random_plants.hpp"
#include "pmfbc_motion/config/machine_config.hpp"

namespace {

using namespace pmfbc_motion;

void paperSixCases(benchmark::State& state) {
  const MachineConfig cfg =
      loadMachineConfig(std::string(PMFBC_SOURCE_DIR) + "/config/dyna1007.yaml");
  for (auto _ : state) {
    for (const std::string& name : cfg.case_names) {
      CellDesign d = designCell(cfg.machine, cfg.caseSpec(name));
      benchmark::DoNotOptimize(d);
    }
  }
}
BENCHMARK(paperSixCases)->Unit(benchmark::kMillisecond);

void threeAxesEighthOrder(benchmark::State& state) {
  std::mt19937 rng(8);
  MachineModel m;
  m.sample_time = 1e-3;
  for (const char* name : {"x", "y", "z"}) {
    m.axis_names.push_back(name);
    m.plants.push_back(test::randomVelocityLoop(rng, 8, m.sample_time));
  }
  m.nominal = m.plants;
  CaseSpec spec;
  spec.name = "3 axes, 8th order";
  spec.ddob = DdobOptions{5, 500.0};
  spec.zpetc = ZpetcOptions{2, 500.0, 400, 0.8};
  Polynomial bu({1.0});
  for (const TransferFunction& v : m.plants) bu *= splitZeros(v.num(), 0.8).unacceptable;
  spec.alpha = Polynomial({0.02 / bu.sum()});
  designCell(m, spec);  // throws here, not in the loop, if this alpha were not stable
  for (auto _ : state) {
    CellDesign d = designCell(m, spec);
    benchmark::DoNotOptimize(d);
  }
}
BENCHMARK(threeAxesEighthOrder)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
