#pragma once

#include <memory>
#include <string>

#include "stiction/core/compensator.h"
#include "stiction/core/model_compensator.h"
#include "stiction/core/srwnn.h"

namespace stiction::core {

enum class CompensatorType { kPd, kSrwnn, kModel, kTorqueProfile };
/// "pd", "srwnn", "model", "torque-profile".
const char* CompensatorTypeName(CompensatorType type);

/// The configuration of one compensator, as loaded from
/// config/compensators/*.yaml. Only the part named by `type` is used.
struct CompensatorParams {
  CompensatorType type{CompensatorType::kPd};
  FeedbackParams feedback;  // pd (the srwnn keeps its own copy in srwnn.feedback)
  SrwnnParams srwnn;
  ModelCompensatorParams model;        // model (keeps its own copy in model.feedback)
  TorqueProfileParams torque_profile;  // torque-profile (open loop, identification)
  void Validate(const std::string& prefix = "") const;
};

/// Validates and builds the compensator.
std::unique_ptr<Compensator> MakeCompensator(const CompensatorParams& params);

}  // namespace stiction::core
