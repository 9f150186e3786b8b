#pragma once

// Model selection on the same data (`stiction fit --model a,b,c`): one row per
// fitted model — AIC/BIC, residual RMS, parameters with their errors — and a
// recommendation with its reason.

#include <string>
#include <vector>

#include "stiction/identification/fit.h"

namespace stiction::identification {

/// One candidate: a model, and its fit or why it could not be fitted.
struct Candidate {
  core::FrictionModelType model{core::FrictionModelType::kLuGre};
  bool fitted{false};  // false: `why_not` says why (e.g. no presliding data)
  std::string why_not;
  FitResult result;
};

struct Recommendation {
  std::size_t index{0};  // into the candidates
  std::string reason;
};

/// The recommended candidate among the usable ones. Every model is fitted
/// to the same sweep points, so their static stages compare by BIC (n·ln(RSS/n)
/// + k·ln n): the lowest wins, unless it is within 2 of a model with fewer
/// parameters (then the simpler one). LuGre's static stage is the Stribeck
/// curve, so the two tie there; LuGre is recommended over Stribeck when its
/// dynamic stage is usable, since it alone also models the presliding and
/// trajectory runs. Throws std::invalid_argument when no candidate is usable.
Recommendation RecommendModel(const std::vector<Candidate>& candidates);

/// The Markdown table: model, free parameters, the static stage's residual
/// RMS, AIC and BIC, the dynamic stage's residual RMS, and each parameter as
/// estimate ± relative standard error; rows that could not be fitted say why.
std::string ModelSelectionTable(const std::vector<Candidate>& candidates);

}  // namespace stiction::identification
