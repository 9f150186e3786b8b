#pragma once

// What the fit tests share (fit_test, joint_terms_test, continuous_time_test):
// the nominal joint, the seeded excitation data, estimate lookup and the
// nominal fit's tolerances. Test targets define STICTION_CONFIG_DIR.
#include <gtest/gtest.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "stiction/config/config_files.h"
#include "stiction/identification/experiments.h"
#include "stiction/identification/fit.h"

namespace stiction::identification::fit_test {

inline const std::string kConfig = STICTION_CONFIG_DIR;

inline core::JointParams Nominal() {
  return config::LoadJointFile(kConfig + "/joints/nominal.yaml");
}

// The nominal joint file integrates in 10 sub-steps per period: tests on its
// data fit with that very discretisation (the simulator recovering its own
// parameters). The continuous-time default is tested on data made at 200
// sub-steps (continuous_time_test.cc).
inline FitOptions SameDiscretisation() {
  FitOptions options;
  options.simulation_substeps = 10;
  options.richardson_extrapolation = false;
  return options;
}

struct Data {
  Recording sweep;
  Recording presliding;
};

/// The velocity sweep and the presliding run on `joint` (encoder noise seed `seed`).
inline Data Excite(const core::JointParams& joint, std::uint64_t seed) {
  std::vector<core::LaneSample> sweep;
  std::vector<core::LaneSample> presliding;
  RunVelocitySweep(joint, VelocitySweepParams{}, seed,
                   [&](const core::LaneSample& s) { sweep.push_back(s); });
  RunPresliding(joint, PreslidingParams{}, seed,
                [&](const core::LaneSample& s) { presliding.push_back(s); });
  return {RecordingFromSamples(sweep, "sweep"), RecordingFromSamples(presliding, "presliding")};
}

inline const ParameterEstimate& Get(const FitResult& r, const std::string& name) {
  const ParameterEstimate* p = r.Find(name);
  if (p == nullptr) throw std::runtime_error("no estimate " + name);
  return *p;
}

/// Friction and inertia within the nominal fit's relative tolerances
/// (FitFriction.RecoversNominalLuGreFromNoiseFreeData), σ1 within `sigma1_tolerance`.
inline void ExpectFrictionAndInertiaRecovered(const FitResult& r, const core::JointParams& joint,
                                              double sigma1_tolerance) {
  const core::FrictionParams& t = joint.friction;
  const std::pair<const char*, std::pair<double, double>> checks[] = {
      {"coulomb_nm", {t.coulomb_nm, 0.02}},
      {"static_nm", {t.static_nm, 0.02}},
      {"sigma2_nm_s_rad", {t.sigma2_nm_s_rad, 0.02}},
      {"stribeck_velocity_rad_s", {t.stribeck_velocity_rad_s, 0.05}},
      {"sigma0_nm_rad", {t.sigma0_nm_rad, 0.10}},
      {"sigma1_nm_s_rad", {t.sigma1_nm_s_rad, sigma1_tolerance}},
      {"inertia_kg_m2", {joint.inertia_kg_m2, 0.05}}};
  for (const auto& [name, truth] : checks) {
    EXPECT_NEAR(Get(r, name).estimate, truth.first, truth.second * truth.first) << name;
  }
}

}  // namespace stiction::identification::fit_test
