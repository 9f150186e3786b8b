#include "stiction/core/compensator_factory.h"

namespace stiction::core {

const char* CompensatorTypeName(CompensatorType type) {
  switch (type) {
    case CompensatorType::kPd:
      return "pd";
    case CompensatorType::kSrwnn:
      return "srwnn";
    case CompensatorType::kModel:
      return "model";
    case CompensatorType::kTorqueProfile:
      return "torque-profile";
  }
  return "unknown";
}

void CompensatorParams::Validate(const std::string& prefix) const {
  switch (type) {
    case CompensatorType::kPd:
      feedback.Validate(prefix.empty() ? "feedback" : prefix + ".feedback");
      break;
    case CompensatorType::kSrwnn:
      srwnn.Validate(prefix);
      break;
    case CompensatorType::kModel:
      model.Validate(prefix);
      break;
    case CompensatorType::kTorqueProfile:
      torque_profile.Validate(prefix.empty() ? "torque_profile" : prefix + ".torque_profile");
      break;
  }
}

std::unique_ptr<Compensator> MakeCompensator(const CompensatorParams& params) {
  params.Validate();
  switch (params.type) {
    case CompensatorType::kPd:
      return std::make_unique<PdCompensator>(params.feedback);
    case CompensatorType::kSrwnn:
      return std::make_unique<SrwnnCompensator>(params.srwnn);
    case CompensatorType::kModel:
      return std::make_unique<ModelCompensator>(params.model);
    case CompensatorType::kTorqueProfile:
      return std::make_unique<TorqueProfileCompensator>(params.torque_profile);
  }
  return nullptr;
}

}  // namespace stiction::core
