// (c) of the pipeline latency: the core library called directly in one
// thread, paced like the realtime drive bridge, the limit the ROS stack is measured against. Each
// 1 ms period (absolute clock_nanosleep on CLOCK_MONOTONIC, SCHED_FIFO 80, mlockall and the
// bridge's CPU wake-up latency request, 0 us by default, where permitted) it applies the commands
// of k - 1 to the simulated drives, computes the references of k (a circle, before the window, as
// the bridge takes the generator's before publishing), then times what the bridge times: from
// sampling the drives for feedback(k) to holding every axis's command(k), here
// AxisController::step() of each axis. The caches are as cold as the bridge's after its sleep;
// Google Benchmark's hot loop (bench_cycle) is the other bound.
//   pipeline_core CONFIG CASE [CYCLES (100000)] [CPU_DMA_LATENCY (0 us; -1: no request)]
// Prints one line of key=value pairs (seconds): cycles, p50, p99, p999, max, jitter_p999, fifo,
// cpu_dma_latency (the request held [us], -1 for none), then axis0_p50, axis1_p50, ...: to each
// axis's command, as the bridge's axis_latency_p50.
// Percentiles are exact (every sample kept, sorted at the end), not the bridge's bins (0.1 us below
// 100 us).
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

#include "pmfbc_motion/config/machine_config.hpp"
#include "pmfbc_motion/config/simulation_config.hpp"
#include "pmfbc_motion/control/axis_controller.hpp"
#include "pmfbc_motion/drive/cycle_statistics.hpp"
#include "pmfbc_motion/drive/monotonic_clock.hpp"
#include "pmfbc_motion/drive/simulated_drive.hpp"
#include "pmfbc_motion/realtime/cpu_latency_request.hpp"

namespace {

using namespace pmfbc_motion;

constexpr std::size_t kMaxPreview = 8;  // the bridge's ~max_preview default
constexpr std::uint64_t kWarmup = 500;  // the bridge's ~startup_grace: not counted

double quantile(const std::vector<double>& sorted, double q) {
  return sorted[static_cast<std::size_t>(q * static_cast<double>(sorted.size() - 1))];
}

int run(const std::string& config, const std::string& case_name, std::uint64_t cycles,
        std::int32_t cpu_dma_latency) {
  const MachineConfig machine = loadMachineConfig(config);
  const CellSimulationConfig sim = loadSimulationConfig(config);
  const CellDesign cell = designCell(machine.machine, machine.caseSpec(case_name));
  std::vector<AxisController> axes;
  for (const AxisDesign& a : cell.axes) axes.emplace_back(runtimeDesign(a), kMaxPreview);
  SimulatedDrive drive(sim.axis_names, sim.axes);
  const std::size_t n = axes.size();
  const double ts = drive.sampleTime();

  sched_param sp{};
  sp.sched_priority = 80;
  const bool fifo = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp) == 0;
  mlockall(MCL_CURRENT | MCL_FUTURE);
  const CpuLatencyRequest request(cpu_dma_latency);
  if (cpu_dma_latency >= 0 && !request.held())
    std::fprintf(stderr, "pipeline_core: no CPU wake-up latency request: %s\n",
                 request.error().c_str());

  std::vector<AxisReading> readings(n);
  std::vector<double> commands(n, 0.0);
  std::vector<double> references(n, 0.0);
  std::vector<double> latency;
  latency.reserve(cycles);
  std::vector<std::vector<double>> axis_latency(n);
  for (auto& a : axis_latency) a.reserve(cycles);
  std::vector<double> axis_held(n, 0.0);
  CycleStatistics jitter;
  for (AxisController& a : axes) a.prime(0.0);
  double next = monotonicNow() + ts;
  for (std::uint64_t k = 0; k < cycles + kWarmup; ++k) {
    sleepUntil(next);
    jitter.add(monotonicNow() - next);
    next += ts;
    if (k > 0) drive.write(commands);  // the commands of k - 1, at the start of k
    // r(k + P): a 10 mm circle at 0.5 rad/s, one axis a quarter turn behind the other.
    const double angle = 0.5 * ts * static_cast<double>(k + kMaxPreview);
    for (std::size_t i = 0; i < n; ++i) references[i] = 0.01 * std::sin(angle + 1.5707963 * i);
    const double published_at = monotonicNow();
    drive.read(readings);
    double held_at = published_at;
    for (std::size_t i = 0; i < n; ++i) {
      if (k > 0) axes[i].applied(commands[i] * ts);
      commands[i] =
          axes[i].step(references[i], readings[i].position, readings[i].velocity * ts) / ts;
      held_at = monotonicNow();  // the bridge stamps each command's arrival
      axis_held[i] = held_at;
    }
    if (k >= kWarmup) {
      latency.push_back(held_at - published_at);
      for (std::size_t i = 0; i < n; ++i) axis_latency[i].push_back(axis_held[i] - published_at);
    }
    if (monotonicNow() > next) next = monotonicNow() + ts;  // fell behind: do not burst
  }
  std::sort(latency.begin(), latency.end());
  std::printf(
      "cycles=%zu p50=%.9f p99=%.9f p999=%.9f max=%.9f jitter_p999=%.9f fifo=%d "
      "cpu_dma_latency=%d",
      latency.size(), quantile(latency, 0.5), quantile(latency, 0.99), quantile(latency, 0.999),
      latency.back(), jitter.quantile(0.999), fifo ? 1 : 0,
      request.held() ? request.microseconds() : -1);
  for (std::size_t i = 0; i < n; ++i) {
    std::sort(axis_latency[i].begin(), axis_latency[i].end());
    std::printf(" axis%zu_p50=%.9f", i, quantile(axis_latency[i], 0.5));
  }
  std::printf("\n");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr,
                 "usage: pipeline_core CONFIG CASE [CYCLES (100000)] [CPU_DMA_LATENCY (0)]\n");
    return 2;
  }
  const std::uint64_t cycles = argc > 3 ? std::strtoull(argv[3], nullptr, 10) : 100000;
  if (cycles == 0) {
    std::fprintf(stderr, "pipeline_core: CYCLES must be a positive integer, got '%s'\n", argv[3]);
    return 2;
  }
  std::int32_t latency = 0;
  if (argc > 4 && !CpuLatencyRequest::parse(argv[4], &latency)) {
    std::fprintf(stderr,
                 "pipeline_core: CPU_DMA_LATENCY must be -1 or in [0, 1000000] us, got '%s'\n",
                 argv[4]);
    return 2;
  }
  try {
    return run(argv[1], argv[2], cycles, latency);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pipeline_core: %s\n", e.what());
    return 1;
  }
}
