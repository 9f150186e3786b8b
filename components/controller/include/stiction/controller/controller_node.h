#pragma once

#include <spdlog/logger.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "stiction/controller/lane_controller.h"
#include "stiction/core/compensator_params.h"
#include "stiction/core/scenario.h"
#include "stiction/dds/fault_injection.h"
#include "stiction/dds/lane_topics.h"
#include "stiction/dds/realtime_memory.h"
#include "stiction/dds/shutdown_signal.h"

namespace stiction::controller {

/// One lane a controller process answers: its name and what runs on it.
struct ControllerLaneOptions {
  std::string lane;
  core::CompensatorParams compensator;
};

struct ControllerNodeOptions {
  core::ScenarioParams scenario;  // trajectory, servo period, duration
  /// One compensator per lane, in one process: one participant, each lane
  /// answered on its own topics the moment its state arrives.
  std::vector<ControllerLaneOptions> lanes;
  std::string topic_suffix;
  std::uint32_t domain_id{0};
  dds::NodeQos qos;
  std::uint8_t drop_data_percent{0};  // fault injection, see dds::ParticipantOptions
  bool realtime{false};               // the joint ticks on the wall clock (states may be missed)
  double startup_timeout_s{30.0};     // discovery bound
  double joint_silence_s{1.0};        // after this long without a state: joint lost, idle
  double idle_exit_s{0.0};            // > 0: exit after this long without a state (before the
                                      // first state: after max(idle_exit_s, startup_timeout_s))
  /// Before answering anything, wait (bounded by startup_timeout_s) until the
  /// command and diagnostics writers have this many matched readers: with a
  /// recorder that must see every sample, 2 (joint + recorder) and 1.
  int command_readers{1};
  int diagnostics_readers{0};
  /// Non-empty: keep every command and diagnostics sample (preallocated) and
  /// write DIR/<lane>.torque_command.csv and .diagnostics.csv of every lane
  /// at the end.
  std::string record_dir;
  /// Non-empty: stamp every answered state of every lane (listener receipt,
  /// compensator start and end, command write returned; dds::SteadyClockNs(),
  /// preallocated, no I/O in the loop) and write
  /// DIR/<lane>.control_timing.csv at the end (`bench latency`'s breakdown).
  std::string timing_dir;
  RecoveryParams recovery;           // re-entry after the joint's safe state
  dds::StallInjection inject_stall;  // the answering thread stalls once
  /// mlockall (PrepareLoopMemory() once the joints matched; the lanes are
  /// answered on Fast DDS's delivery threads, so the stack reserve is the
  /// main thread's only).
  dds::RealtimeMemoryOptions memory;
};

/// One lane's part of a run.
struct ControllerLaneSummary {
  std::string lane;
  std::string compensator;  // its type name
  std::uint64_t answered_states{0};
  std::uint64_t skipped_states{0};        // real-time: states superseded before we saw them
  std::uint64_t ignored_states{0};        // other lane, duplicate or out of order
  std::uint64_t repeated_answers{0};      // lockstep: the joint resent a state
  std::uint64_t rejected_inputs{0};       // non-finite measurements (compensator)
  std::uint64_t joint_losses{0};          // times the joint was lost (liveliness or silence)
  std::uint64_t joint_restarts{0};        // new joint runs (a new state writer): compensator reset
  std::uint64_t clamped_commands{0};      // commands limited to the joint's torque limit
  std::uint64_t not_applied_states{0};    // states saying the previous command was not applied
  std::uint64_t held_states{0};           // ... that the joint held an older one (missing, late)
  std::uint64_t degraded_answers{0};      // answered with kv lowered (delay-degraded mode)
  std::uint64_t safe_state_reentries{0};  // times the joint's states went into the safe state
  bool completed{false};                  // saw the joint's final state
};

struct ControllerRunSummary {
  std::vector<ControllerLaneSummary> lanes;
  std::uint64_t transport_data_messages{0};     // --drop-data-percent: outgoing DATA
  std::uint64_t transport_dropped_messages{0};  // ... and how many were dropped
  dds::MemoryUse memory_in_loop;                // page faults while answering, memory at the end
  bool completed{false};                        // saw every lane's final state
  std::string stop_reason;
};

/// Runs one compensator per lane of options.lanes as one DDS participant:
/// for each joint state k of a lane it computes τ(k) from θd(k·Ts) and the
/// measured position, and publishes the command (answering k) and its
/// diagnostics on the lane's topics. When the joint is lost (its
/// writer's liveliness, or no state for joint_silence_s) it logs "joint lost"
/// once and idles in bounded waits (no busy loop), ready for the joint to come
/// back: a joint that restarts from an earlier cycle is answered from a reset
/// compensator. Each lane is lost, back and restarted on its own. With
/// idle_exit_s > 0 it exits once every unfinished lane has been without a
/// state for that long. It ends when every lane has seen its final state.
/// Throws before the loop starts; never inside it.
ControllerRunSummary RunControllerNode(const ControllerNodeOptions& options,
                                       dds::ShutdownSignal& shutdown,
                                       std::shared_ptr<spdlog::logger> log);

}  // namespace stiction::controller
