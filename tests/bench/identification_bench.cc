// Fit time and iterations per model on synthetic recordings of the nominal
// joint (numbers for the closing notes, never pass/fail). Run:
//   build/bin/identification_bench --benchmark_repetitions=3
#include <benchmark/benchmark.h>

#include "stiction/config/config_files.h"
#include "stiction/identification/experiments.h"
#include "stiction/identification/fit.h"

namespace {

using namespace stiction;  // NOLINT: benchmark file

struct Recordings {
  identification::Recording sweep;
  identification::Recording presliding;
  identification::Recording trajectory;  // the paper's sine, 30 s = 30 000 samples
};

const Recordings& Data() {
  static const Recordings data = [] {
    const core::JointParams joint =
        config::LoadJointFile(std::string(STICTION_CONFIG_DIR) + "/joints/nominal.yaml");
    std::vector<core::LaneSample> s;
    std::vector<core::LaneSample> p;
    std::vector<core::LaneSample> t;
    identification::RunVelocitySweep(joint, {}, 1,
                                     [&](const core::LaneSample& x) { s.push_back(x); });
    identification::RunPresliding(joint, {}, 1, [&](const core::LaneSample& x) { p.push_back(x); });
    identification::RunTrajectoryExperiment(joint, {}, 1,
                                            [&](const core::LaneSample& x) { t.push_back(x); });
    return Recordings{identification::RecordingFromSamples(s, "sweep"),
                      identification::RecordingFromSamples(p, "presliding"),
                      identification::RecordingFromSamples(t, "trajectory")};
  }();
  return data;
}

void Report(benchmark::State& state, const identification::FitResult& r) {
  int iterations = 0;
  for (const auto& stage : r.stages) iterations += stage.iterations;
  state.counters["ceres_iterations"] = iterations;
  state.counters["usable"] = r.usable ? 1 : 0;
}

void Fit(benchmark::State& state, core::FrictionModelType model,
         std::vector<identification::Recording> data, bool refine) {
  identification::FitOptions options;
  options.model = model;
  options.refine_static_in_dynamic_stage = refine;
  identification::FitResult r;
  for (auto _ : state) {
    r = identification::FitFriction(data, options);
    benchmark::DoNotOptimize(r.usable);
  }
  Report(state, r);
  if (const auto* s0 = r.Find("sigma0_nm_rad")) state.counters["sigma0"] = s0->estimate;
}

void BM_FitCoulombViscous(benchmark::State& state) {
  Fit(state, core::FrictionModelType::kCoulombViscous, {Data().sweep}, false);
}
void BM_FitStribeck(benchmark::State& state) {
  Fit(state, core::FrictionModelType::kStribeck, {Data().sweep}, false);
}
void BM_FitLuGreSweepPlusPresliding(benchmark::State& state) {
  Fit(state, core::FrictionModelType::kLuGre, {Data().sweep, Data().presliding}, false);
}
// The whole-trajectory LuGre fit: σ0, σ1, M and Fs from the simulation error
// of the 30 000-sample paper run (static part from the sweep).
void BM_FitLuGreWholeTrajectory30k(benchmark::State& state) {
  Fit(state, core::FrictionModelType::kLuGre, {Data().sweep, Data().trajectory}, false);
}

// All seven parameters from presliding + trajectory (36 600 samples), from
// the sweep's estimate (fit --refine-static).
void BM_FitLuGreRefinedAllThree(benchmark::State& state) {
  Fit(state, core::FrictionModelType::kLuGre, {Data().sweep, Data().presliding, Data().trajectory},
      true);
}

BENCHMARK(BM_FitCoulombViscous)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FitStribeck)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FitLuGreSweepPlusPresliding)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FitLuGreWholeTrajectory30k)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_FitLuGreRefinedAllThree)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
