#pragma once

#include <memory>
#include <string>

#include "stiction/core/compensator.h"
#include "stiction/core/enum_names.h"
#include "stiction/core/friction.h"

namespace stiction::core {

/// How the model compensator turns the fitted friction model into F̂.
enum class FrictionObserverType {
  /// Canudas de Wit's LuGre observer: the bristle estimate ẑ follows
  /// dẑ/dt = θ̇d − σ0|θ̇d|ẑ/g(θ̇d), integrated by the backward-Euler update of
  /// FrictionModel::StepAtVelocity, and F̂ = σ0ẑ + σ1 dẑ/dt + σ2 θ̇d. Needs a
  /// lugre friction model.
  kLuGre,
  /// Static feedforward F̂ = g(θ̇d)·sgn(θ̇d) + σ2·θ̇d (the model's steady-state
  /// curve; for a lugre model, the Stribeck curve it settles on).
  kStatic,
};
/// `observer:` of a model compensator.
inline constexpr EnumName<FrictionObserverType> kFrictionObserverNames[] = {
    {FrictionObserverType::kLuGre, "lugre"},
    {FrictionObserverType::kStatic, "static"},
};
/// "lugre", "static".
const char* FrictionObserverName(FrictionObserverType type);

/// Model-based compensator parameters (config/compensators/model_*.yaml).
struct ModelCompensatorParams {
  FeedbackParams feedback;     // kv, Λ and the ė filter, as for pd
  double inertia_kg_m2{0.02};  // M̂, the inertia of the θ̈d feedforward [kg·m²]
  FrictionParams friction;     // the fitted model (fitted.yaml's friction:)
  FrictionObserverType observer{FrictionObserverType::kLuGre};
  int observer_substeps{10};  // backward-Euler ẑ sub-steps per servo period
  std::string friction_file;  // where `friction` came from (reports), may be empty
  /// Throws ValidationError naming `prefix.<field>`.
  void Validate(const std::string& prefix = "") const;
};

/// Model-based friction compensation
///   τ = kv·r + M̂·θ̈d + F̂,
/// r = ė + Λe from FilteredError, F̂ from the fitted friction model evaluated
/// on the desired velocity θ̇d (see FrictionObserverType).
///
/// Why θ̇d and not an estimated velocity: the only velocity signal is the
/// backward difference of a quantised encoder (at 2^20 counts/rev one count
/// per 1 ms cycle is 6e-3 rad/s, comparable to the Stribeck velocity), and the
/// bristle dynamics (σ0|v|/g up to 1e3 1/s) would turn that noise straight
/// into F̂. The desired velocity is smooth and known one cycle ahead; while the
/// loop tracks, it is the joint's velocity up to the tracking error, which the
/// kv·r term handles.
///
/// Planned torque (ControlOutput::planned_torque_nm). Given the reference over
/// the coming periods (ControlInput::planned_reference), the h-th entry is
///   τ(k+1+h) = kv·r(k) + M̂·θ̈d(k+1+h) + F̂(k+1+h):
/// the feedback term held (no new measurement arrives while the joint plays
/// the plan) and the feedforward exactly as Update() would compute it from the
/// planned θ̇d, θ̈d — for the lugre observer, ẑ carried forward through the
/// planned velocities with the same sub-steps, in a second model, so that ẑ
/// itself is untouched. On a joint that follows the reference (e = 0) the plan
/// is the commands Update() will send. Across a velocity reversal it flips the
/// friction feedforward where a held torque would keep the old sign, a 2·Fc
/// error for the whole burst of missing commands.
///
/// Update() never throws and never allocates; a non-finite input is rejected
/// (previous output held, counted, no plan) like every compensator.
class ModelCompensator final : public Compensator {
 public:
  /// Validates; throws ValidationError.
  explicit ModelCompensator(const ModelCompensatorParams& params);
  ControlOutput Update(const ControlInput& input, double servo_period_s) override;
  void Reset() override;
  static constexpr const char* kType = "model";
  using Params = ModelCompensatorParams;
  static void ValidateParams(const Params& params, const std::string& prefix) {
    params.Validate(prefix);
  }
  const char* type() const override { return kType; }
  bool plans_torque() const override { return true; }
  const ModelCompensatorParams& params() const { return params_; }
  /// The observer's bristle estimate ẑ [rad] (0 for the static observer).
  double bristle_estimate_rad() const;

 private:
  /// Fills out.planned_torque_nm from the planned reference (see above).
  void Plan(const ReferenceHorizon& reference, double feedback_nm, ControlOutput& out);

  ModelCompensatorParams params_;
  FilteredError error_;
  std::unique_ptr<FrictionModel> friction_;  // owns ẑ for the lugre observer
  std::unique_ptr<FrictionModel> forecast_;  // the same model, run ahead for the plan
};

}  // namespace stiction::core
