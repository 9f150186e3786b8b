#include "stiction/dds/wire_csv.h"

#include <charconv>
#include <cmath>
#include <cstdio>

#include "stiction/io/atomic_file.h"

namespace stiction::dds {

namespace {

using wire::CompensatorDiagnostics;
using wire::JointState;
using wire::TorqueCommand;

// Shortest round-trip text of a double: the compare over DDS rebuilds the
// report from these files and must see exactly the numbers sent.
void Append(std::string& line, double value) {
  char buffer[32];
  const auto r = std::to_chars(buffer, buffer + sizeof(buffer), value);
  line.append(buffer, r.ptr);
  line.push_back(',');
}
void Append(std::string& line, std::uint64_t value) {
  line += std::to_string(value);
  line.push_back(',');
}
void Append(std::string& line, std::int64_t value) {
  line += std::to_string(value);
  line.push_back(',');
}
void EndLine(std::string& line) { line.back() = '\n'; }

}  // namespace

std::string JointStateCsv(const std::string& dir, const std::string& lane) {
  return dir + "/" + lane + ".joint_state.csv";
}
std::string TorqueCommandCsv(const std::string& dir, const std::string& lane) {
  return dir + "/" + lane + ".torque_command.csv";
}
std::string DiagnosticsCsv(const std::string& dir, const std::string& lane) {
  return dir + "/" + lane + ".diagnostics.csv";
}

void WriteJointStateCsv(const std::string& path, const std::vector<JointState>& states) {
  io::AtomicFileWriter csv(path);
  csv.Write(
      "time_s,sequence,measured_position_rad,true_position_rad,true_velocity_rad_s,"
      "applied_torque_nm,commanded_torque_nm,friction_torque_nm,bristle_state_rad,load_torque_nm,"
      "fault_flags,late_commands,missing_commands,rejected_commands,applied_commands,"
      "source_stamp_ns\n");
  std::string line;
  for (const JointState& s : states) {
    line.clear();
    Append(line, s.sim_time_s());
    Append(line, static_cast<std::uint64_t>(s.sequence()));
    Append(line, s.measured_position_rad());
    Append(line, s.true_position_rad());
    Append(line, s.true_velocity_rad_s());
    Append(line, s.applied_torque_nm());
    Append(line, s.commanded_torque_nm());
    Append(line, s.friction_torque_nm());
    Append(line, s.bristle_state_rad());
    Append(line, s.load_torque_nm());
    Append(line, static_cast<std::uint64_t>(s.fault_flags()));
    Append(line, static_cast<std::uint64_t>(s.late_commands()));
    Append(line, static_cast<std::uint64_t>(s.missing_commands()));
    Append(line, static_cast<std::uint64_t>(s.rejected_commands()));
    Append(line, static_cast<std::uint64_t>(s.applied_commands()));
    Append(line, static_cast<std::int64_t>(s.source_stamp_ns()));
    EndLine(line);
    csv.Write(line);
  }
  csv.Commit();
}

void WriteTorqueCommandCsv(const std::string& path, const std::vector<TorqueCommand>& commands,
                           double servo_period_s) {
  const double ts = servo_period_s;
  io::AtomicFileWriter csv(path);
  csv.Write("time_s,answers_sequence,torque_nm,source_stamp_ns\n");
  std::string line;
  for (const TorqueCommand& c : commands) {
    line.clear();
    Append(line, static_cast<double>(c.answers_sequence()) * ts);
    Append(line, static_cast<std::uint64_t>(c.answers_sequence()));
    Append(line, c.torque_nm());
    Append(line, static_cast<std::int64_t>(c.source_stamp_ns()));
    EndLine(line);
    csv.Write(line);
  }
  csv.Commit();
}

void WriteDiagnosticsCsv(const std::string& path,
                         const std::vector<CompensatorDiagnostics>& diagnostics,
                         double servo_period_s) {
  const double ts = servo_period_s;
  io::AtomicFileWriter csv(path);
  csv.Write(
      "time_s,answers_sequence,friction_estimate_nm,filtered_error_rad_s,weight_norm,"
      "desired_position_rad,desired_velocity_rad_s,compute_time_ns,rejected_inputs\n");
  std::string line;
  for (const CompensatorDiagnostics& d : diagnostics) {
    line.clear();
    Append(line, static_cast<double>(d.answers_sequence()) * ts);
    Append(line, static_cast<std::uint64_t>(d.answers_sequence()));
    Append(line, d.friction_estimate_nm());
    Append(line, d.filtered_error_rad_s());
    if (std::isnan(d.weight_norm())) {
      line.push_back(',');  // empty cell: this compensator has no weights
    } else {
      Append(line, d.weight_norm());
    }
    Append(line, d.desired_position_rad());
    Append(line, d.desired_velocity_rad_s());
    Append(line, d.compute_time_ns());
    Append(line, static_cast<std::uint64_t>(d.rejected_inputs()));
    EndLine(line);
    csv.Write(line);
  }
  csv.Commit();
}

}  // namespace stiction::dds
