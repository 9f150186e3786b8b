#include "fit_report.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "stiction/config/config_writers.h"
#include "stiction/core/number_text.h"
#include "stiction/core/validate.h"

namespace stiction::identification {

namespace {

constexpr const char* kSigma2IncludesViscous =
    "sigma2_nm_s_rad is the total viscous damping sigma2 + C: C was held at 0 (C and sigma2 "
    "both multiply the velocity, no experiment separates them; give the joint's C, e.g. "
    "--viscous-nm-s-rad, to get sigma2 alone)";

}  // namespace

void FillStage(StageReport& stage, const ceres::Solver::Summary& summary, double rss, std::size_t n,
               std::size_t k, double residual_scale) {
  stage.residuals = n;
  stage.parameters = k;
  stage.residual_rms = std::sqrt(rss / static_cast<double>(n)) * residual_scale;
  stage.iterations = static_cast<int>(summary.iterations.size()) - 1;
  stage.time_s = summary.total_time_in_seconds;
  stage.termination = ceres::TerminationTypeToString(summary.termination_type);
  stage.message = summary.message;
  stage.usable = summary.IsSolutionUsable();
  const double nd = static_cast<double>(n);
  const double kd = static_cast<double>(k);
  const double log_likelihood_term = nd * std::log(std::max(rss, 1e-300) / nd);
  stage.aic = log_likelihood_term + 2.0 * kd;
  stage.bic = log_likelihood_term + kd * std::log(nd);
}

std::string Join(const std::vector<std::string>& items) {
  std::string out;
  for (const std::string& s : items) out += (out.empty() ? "" : ", ") + s;
  return out;
}

std::string StaticStageData(std::size_t kept_plateaus, std::size_t plateaus, double huber_scale_nm,
                            const std::vector<std::string>& negligible_terms,
                            const std::vector<std::string>& unidentifiable_terms) {
  std::string data =
      "velocity-sweep map, " + std::to_string(kept_plateaus) + " of " + std::to_string(plateaus) +
      " plateaus (slower ones stick-slip)" +
      (huber_scale_nm > 0.0 ? ", Huber loss " + core::FormatValue(huber_scale_nm) + " N·m"
                            : std::string());
  if (!negligible_terms.empty()) data += "; " + Join(negligible_terms) + " negligible, held at 0";
  if (!unidentifiable_terms.empty()) {
    data += "; " + Join(unidentifiable_terms) + " not identifiable with this model, held at 0";
  }
  return data;
}

std::string DynamicStageData(const DynamicStageDescription& d) {
  std::string observers;
  for (const double hz : d.observer_hz) {
    observers += (observers.empty() ? "" : " → ") + core::FormatValue(hz);
  }
  observers += " Hz";
  if (d.reported_solve + 1 < d.observer_hz.size()) {
    observers += "; reported at " + core::FormatValue(d.observer_hz[d.reported_solve]) +
                 " Hz, the lower " + "bandwidths' covariance is rank-deficient";
  }
  return "simulation error of " + std::to_string(d.runs) + " run(s), " + std::to_string(d.samples) +
         " samples, " +
         (d.richardson_extrapolation
              ? std::to_string(d.substeps) + " and " + std::to_string(2 * d.substeps) +
                    " sub-steps per sample, Richardson-extrapolated"
              : std::to_string(d.substeps) + " sub-steps per sample") +
         (d.trajectories > 0 ? ", trajectories as prediction error (observer " + observers + ")"
                             : std::string()) +
         (d.refine_static  ? ", all static parameters refined"
          : d.static_level ? ", with static_nm"
                           : "");
}

std::string FittedYaml(const FitResult& result) {
  if (!result.usable) {
    throw std::invalid_argument("refusing to write an unusable fit: " + result.failure);
  }
  const core::FrictionParams& f = result.friction;
  using config::YamlNumber;
  std::string y =
      "# Friction fitted by `stiction fit` (identification/). The model compensator reads\n"
      "# it as is (type: model, friction_file: <this file>); fit: is metadata.\n"
      "friction:\n";
  y += "  model: " + std::string(core::FrictionModelName(f.model)) + "\n";
  if (f.model == core::FrictionModelType::kLuGre) {
    y += "  sigma0_nm_rad: " + YamlNumber(f.sigma0_nm_rad) + "\n";
    y += "  sigma1_nm_s_rad: " + YamlNumber(f.sigma1_nm_s_rad) + "\n";
  }
  y += "  sigma2_nm_s_rad: " + YamlNumber(f.sigma2_nm_s_rad) + "\n";
  y += "  coulomb_nm: " + YamlNumber(f.coulomb_nm) + "\n";
  if (f.model != core::FrictionModelType::kCoulombViscous) {
    y += "  static_nm: " + YamlNumber(f.static_nm) + "\n";
    y += "  stribeck_velocity_rad_s: " + YamlNumber(f.stribeck_velocity_rad_s) + "\n";
  }
  const ParameterEstimate* viscous = result.Find("viscous_nm_s_rad");
  if (viscous != nullptr && viscous->estimate == 0.0) {
    y += "  # " + std::string(kSigma2IncludesViscous) + "\n";
  }
  y += "fit:\n  data:\n";
  for (const std::string& file : result.data_files)
    y += "    - " + config::DoubleQuoted(file) + "\n";
  y += "  sweep_points: " + std::to_string(result.sweep_points) + "\n";
  y += "  parameters:\n";
  for (const ParameterEstimate& p : result.parameters) {
    y += "    " + p.name + ": {estimate: " + YamlNumber(p.estimate) + ", standard_error: " +
         (p.identifiable ? YamlNumber(p.standard_error) : std::string("null")) +
         ", identifiable: " + (p.identifiable ? "true" : "false") + ", stage: " + p.stage + "}\n";
  }
  y += "  stages:\n";
  for (const StageReport& s : result.stages) {
    y += "    - name: " + s.name + "\n";
    y += "      data: " + config::DoubleQuoted(s.data) + "\n";
    y += "      files: [";
    for (std::size_t i = 0; i < s.files.size(); ++i)
      y += (i ? ", " : "") + config::DoubleQuoted(s.files[i]);
    y += "]\n";
    y += "      residuals: " + std::to_string(s.residuals) + "\n";
    y += "      free_parameters: " + std::to_string(s.parameters) + "\n";
    y += "      residual_rms: " + YamlNumber(s.residual_rms) + "\n";
    y += "      residual_unit: " + config::DoubleQuoted(s.residual_unit) + "\n";
    y += "      iterations: " + std::to_string(s.iterations) + "\n";
    y += "      time_s: " + YamlNumber(s.time_s) + "\n";
    y += "      termination: " + s.termination + "\n";
    y +=
        "      covariance: " + std::string(s.covariance_ok ? "full rank" : "rank-deficient") + "\n";
    y += "      aic: " + YamlNumber(s.aic) + "\n";
    y += "      bic: " + YamlNumber(s.bic) + "\n";
  }
  return y;
}

std::string FitSummaryTable(const FitResult& result) {
  std::string out = "| parameter | estimate | standard error | stage |\n|---|---:|---:|---|\n";
  for (const ParameterEstimate& p : result.parameters) {
    std::string se;
    if (p.stage == "given") {
      se = "(given, held fixed)";
    } else if (p.stage == "negligible") {
      se = "(negligible in the sweep, held at 0)";
    } else if (p.stage == "unidentifiable") {
      se = "(not identifiable with this model, held at 0)";
    } else if (!p.identifiable) {
      se = "not identifiable from this data";
    } else {
      se = "± " + core::Significant(p.standard_error, 3) + " (" +
           core::Significant(100.0 * p.standard_error / std::abs(p.estimate), 2) + " %)";
    }
    out += "| " + p.name + " | " + core::Significant(p.estimate, 6) + " | " + se + " | " + p.stage +
           " |\n";
  }
  const ParameterEstimate* viscous = result.Find("viscous_nm_s_rad");
  if (viscous != nullptr && viscous->estimate == 0.0 && result.Find("sigma2_nm_s_rad")) {
    out += "\n" + std::string(kSigma2IncludesViscous) + "\n";
  }
  out +=
      "\n| stage | data | residual RMS | iterations | time [s] | termination | AIC | BIC |\n"
      "|---|---|---:|---:|---:|---|---:|---:|\n";
  for (const StageReport& s : result.stages) {
    out += "| " + s.name + " | " + s.data + " | " + core::Significant(s.residual_rms, 3) + " " +
           s.residual_unit + " | " + std::to_string(s.iterations) + " | " +
           core::Significant(s.time_s, 3) + " | " + s.termination + " | " +
           core::Significant(s.aic, 6) + " | " + core::Significant(s.bic, 6) + " |\n";
  }
  return out;
}

}  // namespace stiction::identification
