#include "stiction/cli/report.h"

#include <unistd.h>

#include <charconv>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "stiction/config/config_files.h"
#include "stiction/core/number_text.h"
#include "stiction/io/atomic_file.h"
#include "stiction/io/lane_csv.h"

namespace stiction::cli {

namespace {

nlohmann::json NumberOrNull(double value) {
  if (std::isnan(value)) return nullptr;
  return value;
}

void AppendNumber(std::string& line, double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  line.append(buffer, result.ptr);
}

}  // namespace

std::string FormatScientific(double value) {
  return std::isnan(value) ? "—" : core::Scientific(value, 3);
}

std::string FormatFixed(double value, int digits) {
  return std::isnan(value) ? "—" : core::Fixed(value, digits);
}

std::string FormatGeneral(double value) { return core::Significant(value, 6); }

std::string TransportSummary(const LaneReport& lane) {
  const LaneTransport& t = lane.transport;
  return lane.name + ": cycles " + std::to_string(t.cycles) + ", applied " +
         std::to_string(t.applied) + ", late " + std::to_string(t.late) + ", missing " +
         std::to_string(t.missing) + ", rejected " + std::to_string(t.rejected) +
         ", late wake-ups " + std::to_string(t.late_wakeups) + " (max " +
         FormatFixed(t.max_wakeup_lateness_us, 0) + " us), safe-state entries " +
         std::to_string(t.safe_state_entries);
}

namespace {

bool SameJointAndTrajectory(const core::LaneSpec& a, const core::LaneSpec& b) {
  const core::JointParams& p = a.joint;
  const core::JointParams& q = b.joint;
  const core::FrictionParams& f = p.friction;
  const core::FrictionParams& g = q.friction;
  const core::TrajectoryParams& s = a.trajectory;
  const core::TrajectoryParams& t = b.trajectory;
  return p.inertia_kg_m2 == q.inertia_kg_m2 && p.viscous_nm_s_rad == q.viscous_nm_s_rad &&
         p.stiffness_nm_rad == q.stiffness_nm_rad && p.gravity_nm == q.gravity_nm &&
         p.torque_limit_nm == q.torque_limit_nm && f.model == g.model &&
         f.sigma0_nm_rad == g.sigma0_nm_rad && f.sigma1_nm_s_rad == g.sigma1_nm_s_rad &&
         f.sigma2_nm_s_rad == g.sigma2_nm_s_rad && f.coulomb_nm == g.coulomb_nm &&
         f.static_nm == g.static_nm && f.stribeck_velocity_rad_s == g.stribeck_velocity_rad_s &&
         s.type == t.type && s.offset_rad == t.offset_rad && s.amplitude_rad == t.amplitude_rad &&
         s.period_s == t.period_s && s.phase_rad == t.phase_rad;
}

}  // namespace

Report BuildReport(const core::ScenarioParams& scenario, const std::string& transport,
                   const std::vector<core::LaneResult>& results) {
  Report report;
  report.scenario = scenario.name;
  report.description = scenario.description;
  report.transport = transport;
  report.servo_period_s = scenario.servo_period_s;
  report.duration_s = scenario.duration_s;
  report.steady_state_from_s = scenario.SteadyStateFrom();
  report.seed = scenario.seed;
  // The baseline of a lane is the first pd lane on the same joint and
  // trajectory (a multi-joint scenario has one per joint), else the first pd
  // lane.
  const auto spec_of = [&scenario](const std::string& name) -> const core::LaneSpec* {
    for (const core::LaneSpec& lane : scenario.lanes) {
      if (lane.name == name) return &lane;
    }
    return nullptr;
  };
  // The baseline is a pd lane as configured: a tuned pd lane is compared with
  // it, never taken for it.
  const auto is_baseline_pd = [&spec_of](const core::LaneResult& r) {
    const core::LaneSpec* spec = spec_of(r.name);
    return r.compensator == "pd" && (spec == nullptr || !spec->compensator.tuned);
  };
  double first_pd_peak = std::nan("");
  for (const core::LaneResult& r : results) {
    if (is_baseline_pd(r) && std::isnan(first_pd_peak)) first_pd_peak = r.metrics.peak_error_rad;
  }
  for (const core::LaneResult& r : results) {
    LaneReport lane;
    lane.name = r.name;
    lane.compensator = r.compensator;
    lane.metrics = r.metrics;
    if (spec_of(r.name) != nullptr) lane.tuned = spec_of(r.name)->compensator.tuned;
    double pd_peak = first_pd_peak;
    const core::LaneSpec* spec = spec_of(r.name);
    for (const core::LaneResult& pd : results) {
      const core::LaneSpec* pd_spec = spec_of(pd.name);
      if (is_baseline_pd(pd) && spec != nullptr && pd_spec != nullptr &&
          SameJointAndTrajectory(*spec, *pd_spec)) {
        pd_peak = pd.metrics.peak_error_rad;
        break;
      }
    }
    lane.improvement_over_pd = (std::isnan(pd_peak) || r.metrics.peak_error_rad <= 0.0)
                                   ? std::nan("")
                                   : pd_peak / r.metrics.peak_error_rad;
    lane.csv_file = r.name + ".csv";
    report.lanes.push_back(lane);
  }
  return report;
}

std::string ReportJson(const Report& report) {
  nlohmann::json lanes = nlohmann::json::array();
  for (const LaneReport& lane : report.lanes) {
    const core::LaneMetrics& m = lane.metrics;
    nlohmann::json entry = {{"name", lane.name},
                            {"compensator", lane.compensator},
                            {"peak_error_rad", m.peak_error_rad},
                            {"rms_error_rad", m.rms_error_rad},
                            {"peak_torque_nm", m.peak_torque_nm},
                            {"rms_torque_nm", m.rms_torque_nm},
                            {"max_weight_norm", NumberOrNull(m.max_weight_norm)},
                            {"final_weight_norm", NumberOrNull(m.final_weight_norm)},
                            {"torque_energy_nm2_s", m.torque_energy_nm2_s},
                            {"improvement_over_pd", NumberOrNull(lane.improvement_over_pd)},
                            {"mean_step_time_ns", NumberOrNull(m.mean_step_time_ns)},
                            {"cycles", m.cycles},
                            {"rejected_inputs", m.rejected_inputs},
                            {"saturated_cycles", m.saturated_cycles},
                            {"csv", lane.csv_file}};
    entry["tuned"] = nullptr;
    if (lane.tuned) {
      entry["tuned"] = {{"by", lane.tuned->by},
                        {"objective", lane.tuned->objective},
                        {"objective_value_rad", lane.tuned->objective_value_rad}};
    }
    if (lane.has_transport) {
      const LaneTransport& t = lane.transport;
      entry["transport"] = {{"cycles", t.cycles},
                            {"applied", t.applied},
                            {"late", t.late},
                            {"missing", t.missing},
                            {"rejected", t.rejected},
                            {"late_wakeups", t.late_wakeups},
                            {"safe_state_entries", t.safe_state_entries},
                            {"max_wakeup_lateness_us", t.max_wakeup_lateness_us}};
    }
    lanes.push_back(entry);
  }
  nlohmann::json root = {{"scenario", report.scenario},
                         {"transport", report.transport},
                         {"servo_period_s", report.servo_period_s},
                         {"duration_s", report.duration_s},
                         {"steady_state_from_s", report.steady_state_from_s},
                         {"seed", report.seed},
                         {"lanes", lanes}};
  if (report.processes > 0) root["processes"] = report.processes;
  return root.dump(2) + "\n";
}

std::string CompensatorColumn(const LaneReport& lane) {
  return lane.tuned ? lane.compensator + ", tuned (" + lane.tuned->objective + ")"
                    : lane.compensator;
}

std::string MarkdownTable(const Report& report) {
  std::string out =
      "| lane | compensator | peak error [rad] | RMS error [rad] | improvement over pd | "
      "peak torque [N·m] | RMS torque [N·m] | max ‖Ŵ‖ |\n"
      "|---|---|---:|---:|---:|---:|---:|---:|\n";
  for (const LaneReport& lane : report.lanes) {
    const core::LaneMetrics& m = lane.metrics;
    out += "| " + lane.name + " | " + CompensatorColumn(lane) + " | " +
           FormatScientific(m.peak_error_rad) + " | " + FormatScientific(m.rms_error_rad) + " | " +
           (std::isnan(lane.improvement_over_pd) ? std::string("—")
                                                 : FormatFixed(lane.improvement_over_pd, 1) + "×") +
           " | " + FormatFixed(m.peak_torque_nm, 3) + " | " + FormatFixed(m.rms_torque_nm, 3) +
           " | " + FormatFixed(m.max_weight_norm, 3) + " |\n";
  }
  return out;
}

std::string ReportMarkdown(const Report& report) {
  std::string out = "# stiction comparison: " + report.scenario + "\n\n";
  if (!report.description.empty()) out += report.description + "\n\n";
  out += "Transport `" + report.transport + "`, servo period " +
         FormatFixed(report.servo_period_s * 1e3, 3) + " ms, duration " +
         FormatFixed(report.duration_s, 1) + " s, seed " + std::to_string(report.seed) +
         ". Error and torque figures over the " + "steady-state window from " +
         FormatFixed(report.steady_state_from_s, 3) + " s.\n\n";
  out += MarkdownTable(report);
  if (report.processes > 0) {
    out += "\nOver the wire: " + std::to_string(report.processes) +
           " processes. Per lane, from its joint process (late wake-ups and their largest "
           "lateness are the process's: one loop ticks its lanes):\n\n"
           "| lane | cycles | applied | late | missing | rejected | late wake-ups | "
           "max lateness [µs] | safe-state entries |\n"
           "|---|---:|---:|---:|---:|---:|---:|---:|---:|\n";
    for (const LaneReport& lane : report.lanes) {
      if (!lane.has_transport) continue;
      const LaneTransport& t = lane.transport;
      out += "| " + lane.name + " | " + std::to_string(t.cycles) + " | " +
             std::to_string(t.applied) + " | " + std::to_string(t.late) + " | " +
             std::to_string(t.missing) + " | " + std::to_string(t.rejected) + " | " +
             std::to_string(t.late_wakeups) + " | " + FormatFixed(t.max_wakeup_lateness_us, 0) +
             " | " + std::to_string(t.safe_state_entries) + " |\n";
    }
  }
  out += "\nOne CSV per lane beside this file (time first): ";
  for (std::size_t i = 0; i < report.lanes.size(); ++i) {
    out += (i ? ", `" : "`") + report.lanes[i].csv_file + "`";
  }
  out += ".\n";
  return out;
}

void CreateOutputDirectory(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create output directory '" + dir + "': " + ec.message());
}

void RequireWritableDirectory(const std::string& dir, const std::string& flag) {
  if (dir.empty()) return;
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || access(dir.c_str(), W_OK) != 0) {
    throw core::ConfigError(flag + " " + dir + ": cannot create or write the directory" +
                            (ec ? " (" + ec.message() + ")" : std::string()));
  }
}

void WriteFileAtomically(const std::string& path, const std::string& content) {
  io::AtomicFileWriter file(path);
  file.Write(content);
  file.Commit();
}

LaneCsvWriter::LaneCsvWriter(std::string path) : file_(std::move(path)) {
  file_.Write(Header());
  line_.reserve(512);
}

const char* LaneCsvWriter::Header() {
  // Built once from the single definition of the format (core/lane_csv.h).
  static const std::string header = [] {
    std::string h;
    for (const char* name : io::kLaneColumnNames) {
      if (!h.empty()) h.push_back(',');
      h += name;
    }
    h.push_back('\n');
    return h;
  }();
  return header.c_str();
}

void LaneCsvWriter::Write(const core::LaneSample& s) {
  line_.clear();
  bool first = true;
  for (double v : io::LaneCsvValues(s)) {
    if (!first) line_.push_back(',');
    first = false;
    if (std::isnan(v)) continue;  // empty cell: no value (e.g. no weights)
    AppendNumber(line_, v);
  }
  line_.push_back('\n');
  file_.Write(line_);
}

void LaneCsvWriter::Commit() { file_.Commit(); }

}  // namespace stiction::cli
