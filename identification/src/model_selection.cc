#include "stiction/identification/model_selection.h"

#include <cmath>
#include <stdexcept>

#include "stiction/core/number_text.h"

namespace stiction::identification {

namespace {

const StageReport* Stage(const FitResult& r, const char* name) {
  for (const StageReport& s : r.stages) {
    if (s.name == name) return &s;
  }
  return nullptr;
}

bool Usable(const Candidate& c) { return c.fitted && c.result.usable; }

}  // namespace

Recommendation RecommendModel(const std::vector<Candidate>& candidates) {
  constexpr double kBicMargin = 2.0;  // "positive" evidence (Kass & Raftery)
  std::size_t best = candidates.size();
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    if (!Usable(candidates[i]) || Stage(candidates[i].result, "static") == nullptr) continue;
    if (best == candidates.size()) {
      best = i;
      continue;
    }
    const StageReport& a = *Stage(candidates[i].result, "static");
    const StageReport& b = *Stage(candidates[best].result, "static");
    const bool simpler = a.parameters < b.parameters;
    const bool richer = a.parameters > b.parameters;
    if ((simpler && a.bic < b.bic + kBicMargin) || (richer && a.bic < b.bic - kBicMargin) ||
        (!simpler && !richer && a.bic < b.bic)) {
      best = i;
    }
  }
  if (best == candidates.size()) throw std::invalid_argument("no usable model fit to recommend");
  Recommendation r;
  r.index = best;
  const StageReport& s = *Stage(candidates[best].result, "static");
  r.reason = std::string(core::FrictionModelName(candidates[best].model)) +
             " has the lowest BIC on the sweep map (" + core::Significant(s.bic, 6) + ", " +
             std::to_string(s.parameters) + " parameters; a richer model must gain more than " +
             core::Significant(kBicMargin, 2) + ")";
  // LuGre's static part is the Stribeck curve: prefer it when it is usable.
  if (candidates[best].model == core::FrictionModelType::kStribeck) {
    for (std::size_t i = 0; i < candidates.size(); ++i) {
      if (candidates[i].model == core::FrictionModelType::kLuGre && Usable(candidates[i])) {
        r.index = i;
        r.reason =
            "lugre: its steady state is the Stribeck curve, which has the lowest BIC on "
            "the sweep map (" +
            core::Significant(s.bic, 6) +
            "), and it alone also models the presliding/trajectory runs (sigma0, sigma1, "
            "inertia)";
      }
    }
  }
  return r;
}

std::string ModelSelectionTable(const std::vector<Candidate>& candidates) {
  std::string out =
      "| model | free parameters | sweep map RMS [N·m] | AIC | BIC | dynamic RMS [rad] | "
      "parameters (± standard error) |\n"
      "|---|---:|---:|---:|---:|---:|---|\n";
  for (const Candidate& c : candidates) {
    const std::string name = core::FrictionModelName(c.model);
    if (!c.fitted) {
      out += "| " + name + " | — | — | — | — | — | not fitted: " + c.why_not + " |\n";
      continue;
    }
    const FitResult& r = c.result;
    const StageReport* s = Stage(r, "static");
    const StageReport* d = Stage(r, "dynamic");
    std::size_t k = 0;
    for (const ParameterEstimate& p : r.parameters) k += p.held() ? 0 : 1;
    std::string parameters;
    for (const ParameterEstimate& p : r.parameters) {
      parameters +=
          (parameters.empty() ? "" : ", ") + p.name + " " + core::Significant(p.estimate, 4) +
          (p.identifiable && !p.held()
               ? " ± " + core::Significant(100.0 * p.standard_error / std::abs(p.estimate), 2) +
                     " %"
           : p.held() ? " (" + p.stage + ")"
                      : " (not identifiable)");
    }
    if (!r.usable) parameters = "not usable: " + r.failure;
    out += "| " + name + " | " + std::to_string(k) + " | " +
           (s ? core::Significant(s->residual_rms, 3) : std::string("—")) + " | " +
           (s ? core::Significant(s->aic, 6) : std::string("—")) + " | " +
           (s ? core::Significant(s->bic, 6) : std::string("—")) + " | " +
           (d ? core::Significant(d->residual_rms, 3) : std::string("—")) + " | " + parameters +
           " |\n";
  }
  return out;
}

}  // namespace stiction::identification
