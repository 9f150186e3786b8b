#include "stiction/identification/fit_adequacy.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "stiction/core/errors.h"
#include "stiction/core/number_text.h"

namespace stiction::identification {

namespace {

std::string Times(double ratio) {
  return std::isinf(ratio) ? std::string("∞×") : core::Significant(ratio, 3) + "×";
}

std::string Percent(double fraction) { return core::Significant(100.0 * fraction, 3) + " %"; }

double Median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  const auto mid = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), mid, values.end());
  return *mid;
}

bool IsDynamic(RecordingKind kind) {
  return kind == RecordingKind::kPresliding || kind == RecordingKind::kTrajectory;
}

// The static stage's floor: RMS over the steady plateaus of s_τ/√n [N·m].
double SweepNoiseFloor(const std::vector<Recording>& recordings, const FitOptions& options) {
  double sum = 0.0;
  std::size_t points = 0;
  for (const Recording& r : recordings) {
    if (ClassifyRecording(r, options.min_plateau_samples) != RecordingKind::kVelocitySweep) {
      continue;
    }
    for (const SweepPoint& p :
         ExtractSweepPoints(r, options.settled_fraction, options.min_plateau_samples)) {
      if (!p.steady || p.samples == 0) continue;
      sum += p.torque_std_nm * p.torque_std_nm / static_cast<double>(p.samples);
      ++points;
    }
  }
  return points == 0 ? 0.0 : std::sqrt(sum / static_cast<double>(points));
}

struct DynamicData {
  double noise_floor_rad{0.0};
  double excursion_rms_rad{0.0};
};

// The dynamic stage's floor (reading noise and quantisation of θm) and scale
// (RMS of θm − θm(0)), over the presliding and trajectory runs.
DynamicData MeasureDynamicRuns(const std::vector<Recording>& recordings,
                               const FitOptions& options) {
  std::vector<double> second_differences;
  double smallest_step = std::numeric_limits<double>::infinity();
  double sum_squares = 0.0;
  std::size_t samples = 0;
  for (const Recording& r : recordings) {
    if (!IsDynamic(ClassifyRecording(r, options.min_plateau_samples))) continue;
    const std::vector<double>& x = r.measured_position_rad;
    for (std::size_t i = 0; i < x.size(); ++i) {
      sum_squares += (x[i] - x.front()) * (x[i] - x.front());
      ++samples;
      if (i >= 1 && x[i] != x[i - 1])
        smallest_step = std::min(smallest_step, std::abs(x[i] - x[i - 1]));
      if (i >= 2) second_differences.push_back(std::abs(x[i] - 2.0 * x[i - 1] + x[i - 2]));
    }
  }
  DynamicData d;
  if (samples == 0) return d;
  const double sigma = 1.4826 * Median(second_differences) / std::sqrt(6.0);
  const double q = std::isfinite(smallest_step) ? smallest_step : 0.0;
  d.noise_floor_rad = std::sqrt(sigma * sigma + q * q / 12.0);
  d.excursion_rms_rad = std::sqrt(sum_squares / static_cast<double>(samples));
  return d;
}

void Judge(StageAdequacy& s, const AdequacyOptions& options, const std::string& what,
           const std::string& floor_name, const std::string& lacks) {
  s.noise_ratio = s.noise_floor > 0.0
                      ? s.residual_rms / s.noise_floor
                      : (s.residual_rms > 0.0 ? std::numeric_limits<double>::infinity() : 0.0);
  s.unexplained_fraction =
      s.scale > 0.0 ? s.residual_rms / s.scale : std::numeric_limits<double>::infinity();
  const bool noise = s.noise_ratio <= options.min_noise_ratio;
  const bool small = s.unexplained_fraction <= options.max_unexplained_fraction;
  s.explained = noise || small;
  const std::string residual = what + ": residual " + core::Significant(s.residual_rms, 3) + " " +
                               s.unit + " RMS is " + Percent(s.unexplained_fraction) + " of " +
                               s.scale_name + " (" + core::Significant(s.scale, 3) + " " + s.unit +
                               ") and " + Times(s.noise_ratio) + " the noise floor " +
                               core::Significant(s.noise_floor, 3) + " " + s.unit + " (" +
                               floor_name + ")";
  if (noise) {
    s.verdict = residual + ": within " + core::Significant(options.min_noise_ratio, 3) +
                "× the floor, what is left is measurement noise; the model explains it";
  } else if (small) {
    s.verdict = residual + ": a systematic error remains, but under " +
                Percent(options.max_unexplained_fraction) + "; the model explains it";
  } else {
    s.verdict = residual + ": the model does NOT explain it; " + lacks;
  }
}

}  // namespace

void AdequacyOptions::Validate() const {
  if (!(std::isfinite(min_noise_ratio) && min_noise_ratio >= 1.0)) {
    throw core::ValidationError(
        "min_noise_ratio",
        "min_noise_ratio = " + core::Significant(min_noise_ratio, 3) + " must be finite and >= 1");
  }
  if (!(std::isfinite(max_unexplained_fraction) && max_unexplained_fraction > 0.0 &&
        max_unexplained_fraction < 1.0)) {
    throw core::ValidationError(
        "max_unexplained_fraction",
        "max_unexplained_fraction = " + core::Significant(max_unexplained_fraction, 3) +
            " must be in (0, 1)");
  }
}

FitAdequacy AssessFit(const FitResult& result, const std::vector<Recording>& recordings,
                      const FitOptions& options, const AdequacyOptions& adequacy) {
  adequacy.Validate();
  FitAdequacy out;
  for (const StageReport& stage : result.stages) {
    StageAdequacy s;
    s.stage = stage.name;
    s.unit = stage.residual_unit;
    s.residual_rms = stage.residual_rms;
    if (stage.name == "static") {
      s.noise_floor = SweepNoiseFloor(recordings, options);
      s.scale = std::abs(result.friction.coulomb_nm);
      s.scale_name = "the fitted Coulomb level Fc";
      Judge(s, adequacy, "sweep map", "the plateau means' standard error",
            "the steady-state friction differs from the model's curve in a way the model "
            "cannot follow (direction-dependent levels, position-dependent ripple, drift "
            "during the sweep)");
    } else {
      const DynamicData d = MeasureDynamicRuns(recordings, options);
      s.noise_floor = d.noise_floor_rad;
      s.scale = d.excursion_rms_rad;
      s.scale_name = "the runs' RMS excursion";
      Judge(s, adequacy, "presliding/trajectory runs", "the encoder's reading noise",
            "the simulated response departs from the recorded one (presliding hysteresis, "
            "break-away or its direction dependence are not the model's)");
    }
    out.explained = out.explained && s.explained;
    out.stages.push_back(std::move(s));
  }
  return out;
}

std::string FitAdequacyText(const FitAdequacy& adequacy, core::FrictionModelType model) {
  const std::string name = core::FrictionModelName(model);
  std::string out;
  if (adequacy.explained) {
    out = "the fitted " + name +
          " model explains the data (every stage's residual is at "
          "the noise floor or under the stated fraction):\n";
  } else {
    std::string stages;
    for (const StageAdequacy& s : adequacy.stages) {
      if (!s.explained) stages += (stages.empty() ? "" : ", ") + s.stage;
    }
    out = "the fitted " + name + " model does NOT explain the data (stage " + stages +
          "): the joint has friction this model cannot represent; a compensator built on it "
          "leaves that part uncompensated (compare it with a model-free lane on this joint):\n";
  }
  for (const StageAdequacy& s : adequacy.stages) out += "  " + s.stage + ": " + s.verdict + "\n";
  return out;
}

}  // namespace stiction::identification
