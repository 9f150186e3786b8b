#include "stiction/config/config_readers.h"
#include "stiction/config/config_writers.h"
#include "stiction/core/compensator.h"

namespace stiction::config {

// The core names this file uses (config fills core's params structs).
using core::CompensatorParams;
using core::FeedbackParams;
using core::PdCompensator;

FeedbackParams ReadFeedback(StrictMap map) {
  FeedbackParams p;
  p.lambda_per_s = map.Number("lambda_per_s");
  p.kv_nm_s_rad = map.Number("kv_nm_s_rad");
  p.error_rate_filter_hz = map.Number("error_rate_filter_hz", 0.0);
  map.Finish();
  return p;
}

CompensatorKind PdKind() {
  return {PdCompensator::kType,
          "PD-type baseline: tau = kv*r, r = e_dot + Lambda*e",
          true,
          "pd.yaml",
          [](StrictMap& map) {
            return CompensatorParams::Of<PdCompensator>(ReadFeedback(map.Section("feedback")));
          },
          [](const CompensatorParams& params, const std::string&) {
            return WriteFeedback(params.Get<PdCompensator>());
          }};
}

}  // namespace stiction::config
