#include "stiction/cli/dds_compare.h"

#include <sched.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <thread>

#include "stiction/cli/node_options.h"
#include "stiction/cli/process_group.h"
#include "stiction/cli/report.h"
#include "stiction/core/errors.h"
#include "stiction/core/number_text.h"
#include "stiction/dds/shutdown_signal.h"
#include "stiction/dds/wire_csv.h"
#include "stiction/io/csv_table.h"
#include "stiction/wire/stiction.h"

namespace stiction::cli {

namespace {

// Rows of one recorded topic, indexed by sequence number (null: none).
std::vector<const std::vector<double>*> IndexBySequence(const io::CsvTable& table,
                                                        const char* sequence_column,
                                                        std::uint64_t expected, bool require_all,
                                                        const std::string& lane,
                                                        const char* topic) {
  std::vector<const std::vector<double>*> rows(expected, nullptr);
  const std::size_t seq = table.Column(sequence_column);
  for (const std::vector<double>& row : table.rows) {
    const double k = row[seq];
    if (!(k >= 0.0) || k >= static_cast<double>(expected)) continue;
    rows[static_cast<std::size_t>(k)] = &row;
  }
  for (std::uint64_t k = 0; require_all && k < expected; ++k) {
    if (rows[k] == nullptr) {
      // A run-time failure (exit 1), not bad input: the run lost samples.
      throw std::runtime_error("recording of lane " + lane + " is incomplete: " + topic +
                               " has no sample for sequence " + std::to_string(k) + " (" +
                               table.path + ")");
    }
  }
  return rows;
}

void AppendStall(std::vector<std::string>& args, const dds::StallInjection& stall) {
  if (!stall.active()) return;
  args.insert(args.end(), {"--inject-stall-ms", std::to_string(stall.duration_s * 1e3),
                           "--inject-stall-at-s", std::to_string(stall.at_s)});
}

bool LogContains(const std::string& path, const std::string& text) {
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    if (line.find(text) != std::string::npos) return true;
  }
  return false;
}

// SCHED_FIFO `priority` for this thread while it lives (0: none, or not
// permitted: the supervisor then runs at normal priority, as before).
class SupervisorPriority {
 public:
  explicit SupervisorPriority(int priority) {
    if (priority <= 0) return;
    previous_policy_ = sched_getscheduler(0);
    sched_getparam(0, &previous_);
    sched_param param{};
    param.sched_priority = priority;
    raised_ = sched_setscheduler(0, SCHED_FIFO, &param) == 0;
  }
  ~SupervisorPriority() {
    if (raised_) sched_setscheduler(0, previous_policy_, &previous_);
  }
  SupervisorPriority(const SupervisorPriority&) = delete;
  SupervisorPriority& operator=(const SupervisorPriority&) = delete;

 private:
  bool raised_{false};
  int previous_policy_{SCHED_OTHER};
  sched_param previous_{};
};

// Every lane's transport counters, from the --stats files of the joint
// processes (each lists its lanes). A lane missing from them is an error: the
// report would claim a run it cannot show.
std::vector<LaneTransport> ReadLaneTransport(const core::ScenarioParams& scenario,
                                             const std::vector<std::string>& stats_files) {
  std::map<std::string, LaneTransport> by_lane;
  for (const std::string& path : stats_files) {
    std::ifstream in(path);
    if (!in) throw std::runtime_error("joint stats " + path + " were not written");
    nlohmann::json stats;
    try {
      stats = nlohmann::json::parse(in);
      for (const nlohmann::json& lane : stats.at("lanes")) {
        LaneTransport t;
        t.cycles = lane.at("cycles").get<std::uint64_t>();
        t.applied = lane.at("applied_commands").get<std::uint64_t>();
        t.late = lane.at("late_commands").get<std::uint64_t>();
        t.missing = lane.at("missing_commands").get<std::uint64_t>();
        t.rejected = lane.at("rejected_commands").get<std::uint64_t>();
        t.safe_state_entries = lane.at("safe_state_entries").get<std::uint64_t>();
        t.late_wakeups = stats.at("late_cycles").get<std::uint64_t>();
        t.max_wakeup_lateness_us = stats.at("max_wakeup_lateness_us").get<double>();
        by_lane[lane.at("lane").get<std::string>()] = t;
      }
    } catch (const nlohmann::json::exception& e) {
      throw std::runtime_error("joint stats " + path + ": " + e.what());
    }
  }
  std::vector<LaneTransport> out;
  for (const core::LaneSpec& lane : scenario.lanes) {
    const auto it = by_lane.find(lane.name);
    if (it == by_lane.end()) {
      throw std::runtime_error("no joint stats for lane " + lane.name);
    }
    out.push_back(it->second);
  }
  return out;
}

}  // namespace

core::LaneResult LaneFromRecording(const core::ScenarioParams& scenario, const core::LaneSpec& lane,
                                   const std::string& wire_dir, const std::string& csv_path,
                                   bool realtime) {
  const std::uint64_t cycles = scenario.Cycles();
  const io::CsvTable states = io::ReadCsvTable(dds::JointStateCsv(wire_dir, lane.name));
  const io::CsvTable commands = io::ReadCsvTable(dds::TorqueCommandCsv(wire_dir, lane.name));
  const io::CsvTable diagnostics = io::ReadCsvTable(dds::DiagnosticsCsv(wire_dir, lane.name));
  // Every state is needed. Lockstep also answers every state; in real time a
  // cycle may have no answer (missing, or superseded) and the diagnostics of
  // the last answered cycle hold.
  const auto s = IndexBySequence(states, "sequence", cycles + 1, true, lane.name, "joint_state");
  const auto d =
      IndexBySequence(diagnostics, "answers_sequence", cycles, !realtime, lane.name, "diagnostics");
  if (!realtime) {
    IndexBySequence(commands, "answers_sequence", cycles, true, lane.name, "torque_command");
  }
  const std::size_t s_measured = states.Column("measured_position_rad");
  const std::size_t s_position = states.Column("true_position_rad");
  const std::size_t s_velocity = states.Column("true_velocity_rad_s");
  const std::size_t s_applied = states.Column("applied_torque_nm");
  const std::size_t s_friction = states.Column("friction_torque_nm");
  const std::size_t s_bristle = states.Column("bristle_state_rad");
  const std::size_t s_load = states.Column("load_torque_nm");
  const std::size_t s_flags = states.Column("fault_flags");
  const std::size_t s_commanded = states.Column("commanded_torque_nm");
  const std::size_t d_estimate = diagnostics.Column("friction_estimate_nm");
  const std::size_t d_filtered = diagnostics.Column("filtered_error_rad_s");
  const std::size_t d_weight = diagnostics.Column("weight_norm");
  const std::size_t d_compute = diagnostics.Column("compute_time_ns");
  const std::size_t d_rejected = diagnostics.Column("rejected_inputs");

  const core::Trajectory trajectory(lane.trajectory);
  const double ts = scenario.servo_period_s;
  core::MetricsAccumulator metrics(scenario.SteadyStateFrom(), ts);
  LaneCsvWriter csv(csv_path);
  core::LaneSample sample;
  const std::vector<double> no_diagnostics(diagnostics.columns.size(),
                                           std::numeric_limits<double>::quiet_NaN());
  const std::vector<double>* held = &no_diagnostics;
  for (std::uint64_t k = 0; k < cycles; ++k) {
    const std::vector<double>& state = *s[k];
    const std::vector<double>& next = *s[k + 1];
    if (d[k] != nullptr) held = d[k];
    const std::vector<double>& diag = *held;
    sample.cycle = k;
    sample.time_s = static_cast<double>(k) * ts;
    sample.desired = trajectory.At(sample.time_s);
    sample.position_rad = state[s_position];
    sample.measured_position_rad = state[s_measured];
    sample.velocity_rad_s = state[s_velocity];
    sample.tracking_error_rad = sample.desired.position_rad - sample.position_rad;
    sample.filtered_error_rad_s = diag[d_filtered];
    // The command the joint used over [t_k, t_k + Ts]: in lockstep exactly the
    // answer to state k; in real time the newest valid one (0 in safe state).
    sample.commanded_torque_nm = next[s_commanded];
    sample.applied_torque_nm = next[s_applied];  // applied over [t_k, t_k + Ts]
    sample.friction_nm = state[s_friction];
    sample.friction_estimate_nm = diag[d_estimate];
    sample.load_torque_nm = state[s_load];
    sample.bristle_state_rad = state[s_bristle];
    sample.weight_norm = diag[d_weight];
    const bool saturated =
        (static_cast<std::uint32_t>(next[s_flags]) & wire::kFaultTorqueSaturated) != 0;
    metrics.Add(sample.time_s, sample.tracking_error_rad, sample.commanded_torque_nm,
                sample.weight_norm, diag[d_compute], saturated);
    csv.Write(sample);
  }
  const double rejected = (*held)[d_rejected];
  metrics.set_rejected_inputs(std::isnan(rejected) ? 0 : static_cast<std::uint64_t>(rejected));
  csv.Commit();
  core::LaneResult result;
  result.name = lane.name;
  result.compensator = lane.compensator.type;
  result.metrics = metrics.Result();
  return result;
}

DdsRunResult RunLanesOverDds(const core::ScenarioParams& scenario, const DdsRunOptions& options,
                             const std::string& out_dir, spdlog::logger& log) {
  if (options.realtime && !options.allow_overcommit) {
    const long cores = sysconf(_SC_NPROCESSORS_ONLN);
    const long lanes = static_cast<long>(scenario.lanes.size());
    const bool pair_per_lane = options.lanes_per_process == 1;
    const long at_most =
        (pair_per_lane ? kRealtimeLanesPerCore : kRealtimeSharedLanesPerCore) * cores;
    if (cores > 0 && lanes > at_most) {
      throw core::ConfigError(
          "dds-realtime: " + std::to_string(lanes) + " lanes cannot keep a " +
          std::to_string(scenario.servo_period_s * 1e3).substr(0, 5) + " ms period on " +
          std::to_string(cores) + " cores (at most " + std::to_string(at_most) +
          (pair_per_lane ? " with a pair of processes per lane" : "") +
          " here; see README \"Real-time capacity\"); run fewer lanes, --transport "
          "dds-lockstep, or --allow-overcommit");
    }
  }
  const std::string wire_dir = out_dir + "/wire";    // what the recorder saw
  const std::string nodes_dir = out_dir + "/nodes";  // the nodes' own complete records
  const std::string logs_dir = out_dir + "/logs";
  std::filesystem::create_directories(wire_dir);
  std::filesystem::create_directories(nodes_dir);
  std::filesystem::create_directories(logs_dir);
  const std::string self = SelfExecutable();
  const std::string mode = options.realtime ? "realtime" : "lockstep";
  const std::string domain = std::to_string(options.domain_id);
  const std::string suffix =
      options.topic_suffix.empty() ? "_" + std::to_string(getpid()) : options.topic_suffix;
  const std::string lanes_count = std::to_string(scenario.lanes.size());
  const double timeout_s = options.timeout_s > 0.0
                               ? options.timeout_s
                               : 60.0 + scenario.duration_s * (options.realtime ? 1.0 : 2.0);

  dds::ShutdownSignal shutdown;  // Ctrl-C: stop everything we started
  ProcessGroup group;
  std::vector<std::string> common = {"--config", scenario.source_file, "--domain",
                                     domain,     "--topic-suffix",     suffix};
  if (!options.fit_dir.empty()) common.insert(common.end(), {"--fit-dir", options.fit_dir});
  if (options.duration_scale != 1.0) {
    common.insert(common.end(),
                  {"--duration-scale", core::Significant(options.duration_scale, 17)});
  }
  const auto argv = [&](std::vector<std::string> head) {
    std::vector<std::string> all = {self, "--log-level", "info"};
    all.insert(all.end(), head.begin(), head.end());
    all.insert(all.end(), common.begin(), common.end());
    return all;
  };
  // Real time on a shared machine needs the scheduler's help: as root the
  // nodes run SCHED_FIFO unless told otherwise (measured on 2 cores, 3 lanes:
  // 99.2 % of commands applied with it, under 2 % without).
  const int rt_priority = options.rt_priority >= 0               ? options.rt_priority
                          : (options.realtime && geteuid() == 0) ? 50
                                                                 : 0;
  // The recorder one step below the loop: at normal priority, SCHED_FIFO
  // lanes on a loaded 2-core machine delayed its start by 19 s, and the
  // joints, which wait for it, gave up.
  std::vector<std::string> recorder = {"record", "--out", wire_dir, "--timeout",
                                       std::to_string(timeout_s)};
  if (rt_priority > 1) {
    recorder.insert(recorder.end(), {"--rt-priority", std::to_string(rt_priority - 1)});
  }
  const bool with_recorder = options.record_wire || options.lanes_from_recorder;
  if (with_recorder) group.Start("recorder", argv(recorder), logs_dir + "/recorder.log");
  const std::string state_readers = with_recorder ? "2" : "1";
  std::vector<std::string> priority;
  if (rt_priority > 0) priority = {"--rt-priority", std::to_string(rt_priority)};
  if (!options.qos_file.empty()) {
    if (options.drop_data_percent > 0) {
      throw core::ConfigError("loss injection runs on udp_only.xml; it cannot be combined with " +
                              options.qos_file);
    }
    priority.insert(priority.end(), {"--qos", options.qos_file, "--profile", options.profile});
  }
  if (options.drop_data_percent > 0) {
    // Loss is injected in the UDP transport: shared memory and data-sharing
    // would bypass it, so the loop runs on the UDP-only profile.
    priority.insert(priority.end(),
                    {"--qos", DefaultConfigDir() + "/qos/udp_only.xml", "--profile", "udp_only",
                     "--drop-data-percent", std::to_string(options.drop_data_percent)});
  }
  const auto with_priority = [&](std::vector<std::string> args) {
    args.insert(args.end(), priority.begin(), priority.end());
    return args;
  };
  // The lanes, lanes_per_process at a time (0: all) in one joint and one
  // controller process: one loop ticks them all, one participant each side.
  std::vector<std::vector<std::string>> groups;
  const std::size_t per_process = options.lanes_per_process > 0
                                      ? static_cast<std::size_t>(options.lanes_per_process)
                                      : scenario.lanes.size();
  for (std::size_t i = 0; i < scenario.lanes.size(); ++i) {
    if (i % per_process == 0) groups.emplace_back();
    groups.back().push_back(scenario.lanes[i].name);
  }
  std::vector<std::string> stats_files;
  for (std::size_t g = 0; g < groups.size(); ++g) {
    std::string lanes;
    for (const std::string& name : groups[g]) lanes += (lanes.empty() ? "" : ",") + name;
    // One group: logs/joint.log; several: logs/joint_1.log, ... (the log's
    // first lines name the lanes).
    const std::string tag = groups.size() == 1 ? "" : "_" + std::to_string(g + 1);
    stats_files.push_back(nodes_dir + "/joint" + tag + ".stats.json");
    std::vector<std::string> joint = {
        "joint",    "--lanes", lanes,     "--mode",          mode, "--state-readers", state_readers,
        "--record", nodes_dir, "--stats", stats_files.back()};
    if (options.lanes_from_recorder) {  // the recorder must get every state before the joint goes
      joint.insert(joint.end(), {"--drain-timeout", "60"});
    }
    AppendStall(joint, options.joint_stall);
    group.Start("joint" + tag, with_priority(argv(joint)), logs_dir + "/joint" + tag + ".log");
    std::vector<std::string> control = {"control",     "--lanes", lanes,      "--mode", mode,
                                        "--idle-exit", "10",      "--record", nodes_dir};
    if (options.lanes_from_recorder) {  // nothing may be answered before the recorder listens
      control.insert(control.end(), {"--command-readers", "2", "--diagnostics-readers", "1"});
    }
    AppendStall(control, options.control_stall);
    group.Start("control" + tag, with_priority(argv(control)),
                logs_dir + "/control" + tag + ".log");
  }
  const int processes = static_cast<int>(2 * groups.size()) + (with_recorder ? 1 : 0);
  log.info(
      "dds-{}: started {}{} joint/controller process pair(s) for {} lanes on domain {}{}{} "
      "(logs in {})",
      mode, with_recorder ? "a recorder and " : "", groups.size(), scenario.lanes.size(),
      options.domain_id,
      rt_priority > 0 ? ", SCHED_FIFO " + std::to_string(rt_priority) : std::string(),
      options.drop_data_percent > 0
          ? ", UDP dropping " + std::to_string(options.drop_data_percent) + " % of DATA"
          : std::string(),
      logs_dir);

  // The supervisor above its nodes: SCHED_FIFO lanes that overload the
  // machine would otherwise starve this loop, its timeout and its StopAll
  // (seen: 33 SCHED_FIFO processes on 2 cores outlived compare's timeout by
  // 19 minutes). It sleeps 20 ms per turn, so it costs the lanes nothing.
  const SupervisorPriority supervisor(rt_priority > 0 ? std::min(rt_priority + 10, 99) : 0);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  auto next_progress = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  std::size_t loop_processes = 2 * groups.size();
  auto recorder_grace = std::chrono::steady_clock::time_point::max();
  while (group.running() > 0) {
    for (const ProcessGroup::Exit& e : group.Poll()) {
      if (e.name != "recorder" && e.status == 0 && --loop_processes == 0) {
        // The loops are done: the recorder gets a moment for the last
        // samples, then is told to write what it has.
        // (Data that must come from the recorder: it stops by itself once
        // every final state is in; the grace only bounds a stuck one.)
        recorder_grace = std::chrono::steady_clock::now() +
                         std::chrono::seconds(options.lanes_from_recorder ? 60 : 3);
      }
      if (e.name == "recorder" && e.status != 0 && !options.lanes_from_recorder) {
        // The recorder checks the wire; the report comes from the nodes.
        log.warn("recorder: {} [log: {}]", LastLogLine(e.log_path), e.log_path);
        continue;
      }
      if (e.status != 0) {
        group.StopAll();
        if (LogContains(e.log_path, "OVERLOAD")) {
          throw std::runtime_error(
              "dds-realtime overloaded this machine: " + e.name + " could not keep its period (" +
              std::to_string(scenario.lanes.size()) + " lanes on " +
              std::to_string(sysconf(_SC_NPROCESSORS_ONLN)) +
              " cores; see README \"Real-time capacity\"); stopped every process started [log: " +
              e.log_path + "]");
        }
        throw std::runtime_error(e.name + " failed (exit " + std::to_string(e.status) +
                                 "): " + LastLogLine(e.log_path) + " [log: " + e.log_path + "]");
      }
      log.info("{} finished", e.name);
    }
    if (shutdown.requested()) {
      group.StopAll();
      throw std::runtime_error("interrupted; stopped every process started");
    }
    const auto now = std::chrono::steady_clock::now();
    if (now > recorder_grace) {
      group.Signal("recorder", SIGTERM);
      recorder_grace = std::chrono::steady_clock::time_point::max();
    }
    if (now > deadline) {
      group.StopAll();
      throw std::runtime_error("the DDS run did not finish within " + std::to_string(timeout_s) +
                               " s; stopped every process started (logs in " + logs_dir + ")");
    }
    if (now > next_progress) {
      log.info("dds-{}: {} process(es) still running", mode, group.running());
      next_progress = now + std::chrono::seconds(5);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }

  DdsRunResult run;
  run.processes = processes;
  run.transport = ReadLaneTransport(scenario, stats_files);
  if (options.lanes_from_recorder) {
    for (const core::LaneSpec& lane : scenario.lanes) {
      run.lanes.push_back(LaneFromRecording(scenario, lane, wire_dir,
                                            out_dir + "/" + lane.name + ".csv", options.realtime));
      log.info("lane {}: {} cycles rebuilt from the recorder's copy of the wire", lane.name,
               scenario.Cycles());
    }
    return run;
  }
  for (const core::LaneSpec& lane : scenario.lanes) {
    run.lanes.push_back(LaneFromRecording(scenario, lane, nodes_dir,
                                          out_dir + "/" + lane.name + ".csv", options.realtime));
    if (!with_recorder) continue;
    // The recorder's copy is a check of the wire, not the report's source: a
    // recorder that falls behind a keep-last-1 writer loses samples (see
    // config/qos/control_loop.xml), and it must say how many.
    const io::CsvTable seen = io::ReadCsvTable(dds::JointStateCsv(wire_dir, lane.name));
    log.info("lane {}: the recorder saw {} of {} joint states", lane.name, seen.rows.size(),
             scenario.Cycles() + 1);
  }
  return run;
}

}  // namespace stiction::cli
