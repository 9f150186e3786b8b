#include "stiction/core/compensator.h"
#include "stiction/core/config_readers.h"
#include "stiction/core/config_writers.h"

namespace stiction::core {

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

}  // namespace stiction::core
