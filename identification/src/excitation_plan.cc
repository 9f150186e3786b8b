#include "stiction/identification/excitation_plan.h"

#include <cmath>
#include <cstdio>

#include "stiction/core/errors.h"
#include "stiction/core/number_text.h"
#include "stiction/core/validate.h"

namespace stiction::identification {

namespace {

// Rows from t = 0 to `duration_s` inclusive at `rate_hz`.
std::size_t Rows(double duration_s, double rate_hz) {
  return static_cast<std::size_t>(std::floor(duration_s * rate_hz + 1e-9)) + 1;
}

}  // namespace

void ExcitationLimits::Validate() const {
  if (max_speed_rad_s) core::RequirePositive("max_speed_rad_s", *max_speed_rad_s);
  if (max_torque_nm) core::RequirePositive("max_torque_nm", *max_torque_nm);
  if (duration_s) core::RequirePositive("duration_s", *duration_s);
  core::RequirePositive("sample_rate_hz", sample_rate_hz);
}

ExcitationPlan PlanExcitation(const core::VelocitySweepProfile& sweep,
                              const core::TorqueProfileParams& presliding,
                              const ExcitationLimits& limits) {
  limits.Validate();
  ExcitationPlan plan;
  plan.sweep = sweep;
  plan.presliding = presliding;
  plan.sample_rate_hz = limits.sample_rate_hz;
  core::VelocitySweepProfile& s = plan.sweep;
  core::TorqueProfileParams& p = plan.presliding;

  if (limits.max_speed_rad_s) {
    const double v = *limits.max_speed_rad_s;
    if (!(v > s.min_speed_rad_s)) {
      throw core::ValidationError("max_speed_rad_s",
                                  "max_speed_rad_s = " + core::Significant(v, 4) +
                                      " must be above the sweep's slowest speed " +
                                      core::Significant(s.min_speed_rad_s, 4) + " rad/s");
    }
    if (v < s.max_speed_rad_s) {
      s.max_speed_rad_s = v;
      plan.adjustments.push_back("sweep: fastest plateau " + core::Significant(v, 4) + " rad/s");
    }
  }
  if (limits.max_torque_nm) p = CapPreslidingTorque(p, *limits.max_torque_nm, &plan.adjustments);
  if (limits.duration_s) {
    const double d = *limits.duration_s;
    if (s.Duration() > d) {
      // Fewer speeds per decade first, then a faster slowest speed (the
      // slowest plateaus are the longest, and mostly stick-slip anyway).
      while (s.Duration() > d && s.speeds_per_decade > 2) --s.speeds_per_decade;
      const double factor = std::pow(10.0, 1.0 / s.speeds_per_decade);
      while (s.Duration() > d && s.min_speed_rad_s * factor < s.max_speed_rad_s / 10.0) {
        s.min_speed_rad_s *= factor;
      }
      if (s.Duration() > d) {
        throw core::ValidationError(
            "duration_s", "duration_s = " + core::Significant(d, 4) + ": the shortest sweep (" +
                              core::Significant(s.min_speed_rad_s, 4) + " to " +
                              core::Significant(s.max_speed_rad_s, 4) + " rad/s, " +
                              std::to_string(s.speeds_per_decade) + " speeds per decade) takes " +
                              core::Significant(s.Duration(), 4) + " s");
      }
      plan.adjustments.push_back(
          "sweep: " + std::to_string(s.speeds_per_decade) + " speeds per decade from " +
          core::Significant(s.min_speed_rad_s, 4) + " rad/s, " +
          core::Significant(s.Duration(), 4) + " s (--duration-s " + core::Significant(d, 4) + ")");
    }
    if (p.Duration() > d) {
      const double fixed = 3.0 * p.rest_s + 4.0 * p.step_hold_s;
      if (!(d > fixed)) {
        throw core::ValidationError("duration_s",
                                    "duration_s = " + core::Significant(d, 4) +
                                        ": the presliding profile's rests and holds alone take " +
                                        core::Significant(fixed, 4) + " s");
      }
      p.ramp_rate_nm_s = 4.0 * p.peak_torque_nm / (d - fixed);
      plan.adjustments.push_back("presliding: ramps at " + core::Significant(p.ramp_rate_nm_s, 4) +
                                 " N·m/s, " + core::Significant(p.Duration(), 4) +
                                 " s (--duration-s " + core::Significant(d, 4) + ")");
    }
  }
  s.Validate("sweep");
  p.Validate("presliding");
  return plan;
}

core::TorqueProfileParams CapPreslidingTorque(const core::TorqueProfileParams& presliding,
                                              double max_torque_nm,
                                              std::vector<std::string>* adjustments) {
  core::RequirePositive("max_torque_nm", max_torque_nm);
  core::TorqueProfileParams p = presliding;
  if (max_torque_nm >= p.peak_torque_nm) return p;
  p.peak_torque_nm = max_torque_nm;
  p.step_torque_nm = std::min(p.step_torque_nm, p.peak_torque_nm / 2.0);
  if (adjustments != nullptr) {
    adjustments->push_back("presliding: peak torque " + core::Significant(p.peak_torque_nm, 4) +
                           " N·m, steps " + core::Significant(p.step_torque_nm, 4) + " N·m");
  }
  return p;
}

std::string ExperimentThatIdentifies(const std::string& parameter) {
  if (parameter == "coulomb_nm" || parameter == "static_nm" ||
      parameter == "stribeck_velocity_rad_s" || parameter == "sigma2_nm_s_rad") {
    return "a velocity sweep with more steady plateaus, on both sides of the Stribeck velocity "
           "(stiction excite --plan; a stiffer loop keeps the slow ones from stick-slipping)";
  }
  if (parameter == "sigma0_nm_rad" || parameter == "sigma1_nm_s_rad" ||
      parameter == "inertia_kg_m2") {
    return "a presliding run: open-loop torque ramps and steps below break-away, from rest "
           "(stiction excite --plan writes one)";
  }
  return "";
}

std::string SweepReferenceCsv(const ExcitationPlan& plan) {
  core::TrajectoryParams params;
  params.type = core::TrajectoryType::kVelocitySweep;
  params.sweep = plan.sweep;
  const core::Trajectory trajectory(params);
  std::string out = "time_s,position_rad,velocity_rad_s,acceleration_rad_s2\n";
  const std::size_t rows = Rows(plan.sweep.Duration(), plan.sample_rate_hz);
  char line[128];
  for (std::size_t k = 0; k < rows; ++k) {
    const double t = static_cast<double>(k) / plan.sample_rate_hz;
    const core::Setpoint sp = trajectory.At(t);
    std::snprintf(line, sizeof(line), "%.6f,%.10g,%.10g,%.10g\n", t, sp.position_rad,
                  sp.velocity_rad_s, sp.acceleration_rad_s2);
    out += line;
  }
  return out;
}

std::string PreslidingTorqueCsv(const ExcitationPlan& plan) {
  std::string out = "time_s,torque_nm\n";
  const std::size_t rows = Rows(plan.presliding.Duration(), plan.sample_rate_hz);
  char line[64];
  for (std::size_t k = 0; k < rows; ++k) {
    const double t = static_cast<double>(k) / plan.sample_rate_hz;
    std::snprintf(line, sizeof(line), "%.6f,%.10g\n", t, plan.presliding.TorqueAt(t));
    out += line;
  }
  return out;
}

std::string ExcitationReadme(const ExcitationPlan& plan) {
  const core::VelocitySweepProfile& s = plan.sweep;
  const core::TorqueProfileParams& p = plan.presliding;
  std::string r;
  r += "Identification experiments for your drive (written by `stiction excite --plan`)\n";
  r += "================================================================================\n\n";
  r += "Two experiments, each a CSV with one row per " +
       core::Significant(1e3 / plan.sample_rate_hz, 4) + " ms (" +
       core::Significant(plan.sample_rate_hz, 4) + " Hz), SI units:\n\n";
  r += "1. velocity_sweep_reference.csv (time_s, position_rad, velocity_rad_s,\n"
       "   acceleration_rad_s2), " +
       core::Significant(s.Duration(), 4) + " s.\n" +
       "   Play it as the position (or velocity) reference of the drive's own closed loop,\n"
       "   from rest. Constant-velocity plateaus at " +
       std::to_string(s.Speeds().size()) + " speeds from " +
       core::Significant(s.min_speed_rad_s, 4) + " to " + core::Significant(s.max_speed_rad_s, 4) +
       " rad/s\n   (" + (s.both_directions ? "each forward, then backward" : "forward only") +
       "), accelerations up to " + core::Significant(s.max_acceleration_rad_s2, 4) +
       " rad/s², each plateau held " + core::Significant(s.min_plateau_s, 4) + " to " +
       core::Significant(s.max_plateau_s, 4) + " s,\n   at rest " +
       core::Significant(s.dwell_s, 4) +
       " s between them. The fit takes the mean torque over the second half of\n"
       "   each plateau: the steady-state friction map (Fc, Fs, vs, sigma2).\n"
       "   Use a stiff position loop; its torque limit must exceed the friction at the\n"
       "   fastest speed.\n\n";
  r += "2. presliding_torque.csv (time_s, torque_nm), " + core::Significant(p.Duration(), 4) +
       " s.\n"
       "   Play it as the torque (current) command in open loop, from rest, with the\n"
       "   position loop off: ramps to +/-" +
       core::Significant(p.peak_torque_nm, 4) + " N·m at " +
       core::Significant(p.ramp_rate_nm_s, 4) + " N·m/s, then steps of +/-" +
       core::Significant(p.step_torque_nm, 4) + " N·m held " + core::Significant(p.step_hold_s, 4) +
       " s.\n"
       "   It must stay below the joint's break-away torque: if the joint slides (moves\n"
       "   more than a few mrad), rerun the plan with a lower --max-torque-nm. The fit\n"
       "   takes sigma0, sigma1 and the inertia from the simulation error of this run.\n\n";
  r += "What to record, in both runs\n----------------------------\n"
       "  - time (s or ms; irregular sampling is resampled, and said so)\n"
       "  - the encoder position (rad, deg or counts), unfiltered\n"
       "  - the torque actually applied (N·m, mN·m or per-mille of rated torque): the\n"
       "    measured motor current times the torque constant, not the command, if the\n"
       "    drive reports it\n"
       "  - optionally the drive's velocity estimate\n"
       "at 1 kHz or faster (2 kHz or more recommended; at least the rate of the drive's\n"
       "servo loop), every sample, from the start of the run to its end. Other columns\n"
       "may stay in the file.\n\n";
  r += "Then fit\n--------\n"
       "  stiction fit --data sweep_log.csv --data presliding_log.csv \\\n"
       "      --columns time=t,position=pos,torque=tau --units position=deg,torque=mNm,time=ms \\\n"
       "      --model lugre --out fitted.yaml --plots plots\n"
       "with your log's column names and units; `fit` prints which experiment it found in\n"
       "each file (or give --experiment sweep|presliding).\n";
  if (!plan.adjustments.empty()) {
    r += "\nAdjusted to the limits given\n----------------------------\n";
    for (const std::string& a : plan.adjustments) r += "  - " + a + "\n";
  }
  return r;
}

}  // namespace stiction::identification
