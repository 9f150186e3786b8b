#pragma once

// What FitFriction reports (private to identification/src): the stages'
// StageReport from Ceres's summary, and the sentences that say what each stage
// was fitted to. FittedYaml and FitSummaryTable (fit.h) are written beside
// them, in fit_report.cc.

#include <ceres/ceres.h>

#include <cstddef>
#include <string>
#include <vector>

#include "stiction/identification/fit.h"

namespace stiction::identification {

/// Fills `stage` from a solve: n residuals, k free parameters, the RSS
/// without loss function, RMS = sqrt(RSS/n)·residual_scale in the stage's
/// unit, AIC = n·ln(RSS/n) + 2k, BIC = n·ln(RSS/n) + k·ln n, and Ceres's
/// iterations, time, termination and usability.
void FillStage(StageReport& stage, const ceres::Solver::Summary& summary, double rss, std::size_t n,
               std::size_t k, double residual_scale);

/// "a, b, c".
std::string Join(const std::vector<std::string>& items);

/// The static stage's data: the kept plateaus of all, the Huber loss (0:
/// none), and the joint terms held at 0 after the first pass.
std::string StaticStageData(std::size_t kept_plateaus, std::size_t plateaus, double huber_scale_nm,
                            const std::vector<std::string>& negligible_terms,
                            const std::vector<std::string>& unidentifiable_terms);

/// What the dynamic stage's solves were and which one is reported.
struct DynamicStageDescription {
  std::size_t runs{0};
  std::size_t samples{0};
  std::size_t trajectories{0};  // runs fitted as prediction error
  int substeps{0};
  bool richardson_extrapolation{false};
  std::vector<double> observer_hz;  // the schedule's bandwidths that were solved [Hz]
  std::size_t reported_solve{0};    // index into observer_hz
  bool refine_static{false};        // all static parameters refined
  bool static_level{false};         // Fs refined
};
std::string DynamicStageData(const DynamicStageDescription& description);

}  // namespace stiction::identification
