#pragma once

#include <string>
#include <vector>

#include "stiction/identification/fit.h"
#include "stiction/identification/recording.h"

namespace stiction::cli {

/// `stiction fit --plots DIR`: writes, for a usable fit, each figure's data
/// (CSV), its gnuplot script and — with gnuplot — its PNG into `dir`:
///  - static_map: each sweep plateau's mean torque against its speed with
///    ± one standard deviation of the torque, and the fitted curve;
///  - run_<N>_<stem>: per presliding/trajectory run, measured against
///    simulated position (the run replayed through the fitted joint, as the
///    fit's residual replays it), the residual underneath, and the applied
///    torque with the simulated friction;
///  - parameters: each parameter's 95 % confidence half-width (1.96 standard
///    errors) in % of its estimate, labelled with the estimate.
/// Returns the PNG paths written. Throws std::runtime_error when gnuplot is
/// missing or fails (the scripts and data stay for a rerun).
std::vector<std::string> WriteFitPlots(const std::string& dir,
                                       const std::vector<identification::Recording>& recordings,
                                       const identification::FitResult& result,
                                       const identification::FitOptions& options);

}  // namespace stiction::cli
