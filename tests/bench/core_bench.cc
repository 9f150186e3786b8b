// Core benchmarks. Goals (issue "Core"): SRWNN step ≤ 150 ns, plant step with
// LuGre ≤ 500 ns per 1 ms servo cycle, whole paper scenario ≥ 1000× real time
// per lane.
#include <benchmark/benchmark.h>

#include <cmath>

#include "stiction/config/config_files.h"
#include "stiction/core/compensator_params.h"
#include "stiction/core/joint.h"
#include "stiction/core/scenario.h"

namespace {

using namespace stiction::core;    // NOLINT: benchmark file, not a header
using namespace stiction::config;  // NOLINT: the same

const std::string kConfig = STICTION_CONFIG_DIR;

void BM_SrwnnStep(benchmark::State& state, const char* file) {
  const CompensatorParams p = LoadCompensatorFile(kConfig + "/compensators/" + file);
  std::unique_ptr<Compensator> srwnn = MakeCompensator(p);
  const Trajectory trajectory(LoadScenarioFile(kConfig + "/scenarios/paper.yaml").trajectory);
  std::uint64_t k = 0;
  for (auto _ : state) {
    ControlInput in;
    const double t = 1e-3 * static_cast<double>(k % 6000);
    in.desired = trajectory.At(t);
    in.measured_position_rad = in.desired.position_rad - 1e-4 * std::sin(t);
    benchmark::DoNotOptimize(srwnn->Update(in, 1e-3));
    ++k;
  }
}
BENCHMARK_CAPTURE(BM_SrwnnStep, paper, "srwnn_paper.yaml");
// The default srwnn: the same network and the running-peak input scales.
BENCHMARK_CAPTURE(BM_SrwnnStep, self_scaling, "srwnn.yaml");

void BM_PlantStepLuGre(benchmark::State& state) {
  const JointParams joint = LoadJointFile(kConfig + "/joints/nominal.yaml");
  JointPlant plant(joint, LoadParams{}, {}, 1);
  std::uint64_t k = 0;
  for (auto _ : state) {
    // A torque that keeps the joint moving back and forth through stick.
    const double torque = 1.3 * std::sin(2e-3 * static_cast<double>(k % 3142));
    plant.Step(torque, 1e-3);
    benchmark::DoNotOptimize(plant.state().position_rad);
    ++k;
  }
  state.counters["substeps"] = joint.integration_substeps;
}
BENCHMARK(BM_PlantStepLuGre);

void BM_PaperScenarioLane(benchmark::State& state) {
  const ScenarioParams s = LoadScenarioFile(kConfig + "/scenarios/paper.yaml");
  const LaneSpec& lane = s.lanes[static_cast<std::size_t>(state.range(0))];
  for (auto _ : state) {
    benchmark::DoNotOptimize(RunLane(s, lane).metrics.peak_error_rad);
  }
  state.SetLabel(lane.name);
  // Simulated seconds per wall second.
  state.counters["x_real_time"] = benchmark::Counter(
      s.duration_s * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_PaperScenarioLane)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
