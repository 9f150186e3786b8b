// libFuzzer target: the joint's command path. The input is a sequence of
// records, each one control byte followed by one CDR payload of a
// wire::TorqueCommand (the size fastddsgen reserves for it; the last record
// may be short). Each payload goes through TorqueCommandPubSubType::deserialize
// as a received sample would, then through the joint's CommandGate, and the
// control byte closes the real-time answer window and steps the plant:
//   bit 0: close the window of cycle k and step the plant (k -> k+1)
//   bit 1: the controller's liveliness is lost at that close
//   bit 6: make the command answer the current state k (reach the accept path)
//   bit 7: give the command the joint's lane id
//   bits 2-5: extra periods that pass before the close (late cycles, timeouts)
// Invariants (abort on violation): a rejected command is never applied (the
// held torque and the applied count do not change); an applied torque is
// finite and within twice the limit; the plant never applies more than the
// limit; the safe state applies zero; the joint's state stays finite.

#include <fastcdr/exceptions/Exception.h>
#include <stiction/wire/stictionPubSubTypes.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "stiction/core/joint.h"
#include "stiction/joint/command_gate.h"

namespace {

using stiction::joint::CommandGate;
using stiction::joint::CommandVerdict;
using stiction::joint::GateCommand;

constexpr std::uint32_t kLaneId = 0x5eed;
constexpr double kServoPeriodS = 1e-3;
constexpr std::int64_t kPeriodNs = 1'000'000;

void Require(bool condition) {
  if (!condition) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static stiction::wire::TorqueCommandPubSubType type;
  const std::size_t payload_size = type.m_typeSize;
  const stiction::core::JointParams joint;  // the nominal joint
  stiction::core::JointPlant plant(joint, {}, {}, 1);
  CommandGate gate({kLaneId, joint.torque_limit_nm, 20'000'000, 10});
  std::uint64_t k = 0;
  std::int64_t now_ns = 0;
  std::uint64_t rejected = 0;
  GateCommand newest;
  bool have_new = false;
  double last_applied_torque = 0.0;  // torque_nm of the last applied command
  gate.StartDisarmed(now_ns);

  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(payload_size));
  std::size_t at = 0;
  while (at < size) {
    const std::uint8_t control = data[at++];
    const std::size_t n = std::min(payload_size, size - at);
    std::memcpy(payload.data, data + at, n);
    payload.length = static_cast<std::uint32_t>(n);
    at += n;

    stiction::wire::TorqueCommand wire;
    bool received = false;
    try {
      received = type.deserialize(&payload, &wire);
    } catch (const eprosima::fastcdr::exception::Exception&) {
      // Fast CDR's generated deserialize() lets BadParamException (an unknown
      // encapsulation) escape; the sample is not a command either way.
      received = false;
    }
    if (received) {
      GateCommand cmd{wire.lane_id(), wire.answers_sequence(), wire.torque_nm(),
                      wire.planned_periods(), wire.planned_torque_nm()};
      if (control & 0x80) cmd.lane_id = kLaneId;
      if (control & 0x40) cmd.answers_sequence = k;
      const double held = gate.held_torque_nm();
      const double last_applied = last_applied_torque;
      const std::uint64_t applied = gate.counters().applied;
      const CommandVerdict verdict = gate.Screen(cmd, k);
      Require(gate.Check(cmd, k) == verdict);  // screening does not change the verdict
      if (verdict == CommandVerdict::kAccept) {
        Require(cmd.lane_id == kLaneId && std::isfinite(cmd.torque_nm) &&
                std::abs(cmd.torque_nm) <= 2.0 * joint.torque_limit_nm &&
                cmd.answers_sequence <= k);
        newest = cmd;
        have_new = true;
      } else if (verdict == CommandVerdict::kDuplicate) {
        // The applied answer again: dropped, neither applied nor a rejection.
        Require(cmd.torque_nm == last_applied && gate.counters().rejected == rejected);
      } else {
        ++rejected;
        Require(gate.counters().rejected == rejected);
        Require(gate.rejected_this_cycle());
      }
      // Screening never applies anything.
      Require(gate.held_torque_nm() == held);
      Require(gate.counters().applied == applied);
    }
    if (control & 0x01) {
      now_ns += kPeriodNs * (1 + ((control >> 2) & 0x0f));
      gate.CloseWindow(have_new ? &newest : nullptr, k, now_ns, (control & 0x02) != 0);
      if (have_new) last_applied_torque = newest.torque_nm;
      have_new = false;
      const double torque = gate.TorqueToApply();
      Require(std::isfinite(torque) && std::abs(torque) <= 2.0 * joint.torque_limit_nm);
      if (gate.safe()) Require(torque == 0.0);
      plant.Step(torque, kServoPeriodS);
      gate.NextCycle();
      ++k;
      const stiction::core::PlantState& s = plant.state();
      Require(std::abs(s.applied_torque_nm) <= joint.torque_limit_nm);
      Require(std::isfinite(s.position_rad) && std::isfinite(s.velocity_rad_s) &&
              std::isfinite(s.bristle_state_rad) && std::isfinite(s.friction_nm));
    }
  }
  Require(gate.counters().rejected == rejected);
  return 0;
}
