// Uses the installed stiction libraries: the LuGre model, one step of the
// paper's SRWNN compensator (read from the installed config) and a Stribeck
// fit (Ceres) of an in-process velocity sweep of the nominal joint. Prints one
// "key value" line per result.
//   stiction_consumer PREFIX/share/stiction/config
#include <cstdio>
#include <string>
#include <vector>

#include "stiction/config/config_files.h"
#include "stiction/core/compensator_params.h"
#include "stiction/core/friction.h"
#include "stiction/core/scenario.h"
#include "stiction/identification/experiments.h"
#include "stiction/identification/fit.h"
#include "stiction/identification/recording.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s CONFIG_DIR\n", argv[0]);
    return 2;
  }
  const std::string config_dir = argv[1];
  namespace core = stiction::core;
  namespace config = stiction::config;
  namespace id = stiction::identification;

  // LuGre sliding at 0.1 rad/s settles on the Stribeck curve:
  // Fc + (Fs − Fc)·exp(−(v/vs)²) + σ2·v = 0.85 + 0.35·e^−100 + 0.03 = 0.88 N·m.
  const core::FrictionParams friction;  // the nominal joint's
  const auto lugre = core::MakeFrictionModel(friction);
  double f_nm = 0.0;
  for (int i = 0; i < 2000; ++i) f_nm = lugre->StepAtVelocity(0.1, 1e-3);
  std::printf("lugre_friction_nm %.9g\n", f_nm);

  // One step of the paper's SRWNN (weights from zero, so f̂ = 0): τ = kv·r.
  const auto srwnn = core::MakeCompensator(
      config::LoadCompensatorFile(config_dir + "/compensators/srwnn_paper.yaml"));
  core::ControlInput in;
  in.desired.position_rad = 0.01;
  const core::ControlOutput out = srwnn->Update(in, 1e-3);
  std::printf("srwnn_torque_nm %.9g\n", out.torque_nm);
  std::printf("srwnn_tracking_error_rad %.9g\n", out.tracking_error_rad);

  // A velocity sweep of the nominal joint, fitted with the Stribeck model.
  const core::JointParams joint;
  id::VelocitySweepParams sweep;
  sweep.profile.speeds_per_decade = 2;
  std::vector<core::LaneSample> samples;
  id::RunVelocitySweep(joint, sweep, 1, [&](const core::LaneSample& s) { samples.push_back(s); });
  id::FitOptions options;
  options.model = core::FrictionModelType::kStribeck;
  const id::FitResult fit = id::FitFriction({id::RecordingFromSamples(samples, "sweep")}, options);
  std::printf("fit_usable %d\n", fit.usable ? 1 : 0);
  std::printf("fit_coulomb_nm %.9g\n", fit.friction.coulomb_nm);
  std::printf("fit_static_nm %.9g\n", fit.friction.static_nm);
  std::printf("fit_sigma2_nm_s_rad %.9g\n", fit.friction.sigma2_nm_s_rad);
  return fit.usable ? 0 : 1;
}
