#pragma once

// Does the fitted model explain the data? Each stage's residual against two
// figures measured from the same data: the noise floor (what an exact model
// would still leave: the measurement's own scatter) and the size of what the
// stage fits. A model that explains the data leaves a residual at the noise
// floor, or one too small to matter; a friction behaviour the model lacks
// (asymmetry, position dependence, hysteresis, drift) leaves more than both.

#include <string>
#include <vector>

#include "stiction/identification/fit.h"
#include "stiction/identification/recording.h"

namespace stiction::identification {

struct AdequacyOptions {
  /// The residual is noise while it is within this factor of the noise floor.
  double min_noise_ratio{3.0};
  /// The residual is too small to matter while it is within this fraction of
  /// the stage's scale (the fitted Coulomb level; the RMS excursion of the
  /// simulated runs): the model explains 99 % of what it fits.
  double max_unexplained_fraction{0.01};
  void Validate() const;  // throws core::ValidationError
};

/// One stage's verdict.
struct StageAdequacy {
  std::string stage;  // "static" | "dynamic"
  std::string unit;   // "N·m" | "rad"
  double residual_rms{0.0};
  /// What an exact model would leave, measured from the data:
  ///  - static: the RMS over the steady sweep plateaus of the standard error
  ///    of each plateau's mean torque, s_τ/√n (white-noise estimate; noise
  ///    correlated over the loop's bandwidth makes the true floor higher);
  ///  - dynamic: the encoder's reading noise in the simulated runs,
  ///    √(σ² + q²/12): σ = 1.4826·median|Δ²θm|/√6 (second differences, robust
  ///    to the motion), q the smallest nonzero step of θm (quantisation).
  double noise_floor{0.0};
  /// What the residual is compared with: static, the fitted Coulomb level Fc
  /// [N·m]; dynamic, the RMS of θm − θm(0) over the simulated runs [rad].
  double scale{0.0};
  std::string scale_name;
  double noise_ratio{0.0};           // residual / noise floor (inf for a zero floor)
  double unexplained_fraction{0.0};  // residual / scale
  /// noise_ratio ≤ min_noise_ratio or unexplained_fraction ≤
  /// max_unexplained_fraction.
  bool explained{true};
  std::string verdict;  // one sentence with the numbers
};

struct FitAdequacy {
  std::vector<StageAdequacy> stages;
  bool explained{true};  // every stage
};

/// The verdict for each stage of `result` (a usable fit of `recordings` with
/// `options`). Stages without data to measure a floor (a drive log that is
/// all one plateau) report a zero floor. Throws core::ValidationError for bad
/// `adequacy` options.
FitAdequacy AssessFit(const FitResult& result, const std::vector<Recording>& recordings,
                      const FitOptions& options, const AdequacyOptions& adequacy = {});

/// The report's lines, as `stiction fit` prints them (and writes them as
/// comments into the fitted file): a headline ("the lugre model explains the
/// data" or "... does NOT explain the data ...") and one line per stage.
std::string FitAdequacyText(const FitAdequacy& adequacy, core::FrictionModelType model);

}  // namespace stiction::identification
