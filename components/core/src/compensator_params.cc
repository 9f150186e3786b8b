#include "stiction/core/compensator_params.h"

#include "stiction/core/errors.h"
#include "stiction/core/validate.h"

namespace stiction::core {

void CompensatorParams::Validate(const std::string& prefix) const {
  if (settings == nullptr) {
    throw ValidationError(JoinKey(prefix, "type"),
                          JoinKey(prefix, "type") + ": no compensator is configured");
  }
  settings->Validate(prefix);
}

std::unique_ptr<Compensator> MakeCompensator(const CompensatorParams& params) {
  params.Validate();
  return params.settings->Make();
}

}  // namespace stiction::core
