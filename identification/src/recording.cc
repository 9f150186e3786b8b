#include "stiction/identification/recording.h"

#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

#include "stiction/core/errors.h"
#include "stiction/io/input_file.h"
#include "stiction/io/lane_csv.h"

namespace stiction::identification {

namespace {

using io::LaneColumn;

constexpr std::array<LaneColumn, 6> kRequiredColumns = {LaneColumn::kTime,
                                                        LaneColumn::kDesiredPosition,
                                                        LaneColumn::kDesiredVelocity,
                                                        LaneColumn::kDesiredAcceleration,
                                                        LaneColumn::kMeasuredPosition,
                                                        LaneColumn::kAppliedTorque};

[[noreturn]] void Fail(const std::string& path, int line, const std::string& column,
                       const std::string& message) {
  throw core::ConfigError(path + ":" + std::to_string(line) + ": column '" + column +
                          "': " + message);
}

std::string Shown(const std::string& cell) {
  constexpr std::size_t kMaxShown = 40;
  return "'" + (cell.size() > kMaxShown ? cell.substr(0, kMaxShown) + "..." : cell) + "'";
}

// Splits one line into cells (no quoting: the lane format has only numbers).
void SplitCells(const std::string& text, std::size_t begin, std::size_t end,
                std::vector<std::string>& cells) {
  cells.clear();
  std::size_t start = begin;
  for (std::size_t i = begin; i <= end; ++i) {
    if (i == end || text[i] == ',') {
      cells.emplace_back(text, start, i - start);
      start = i + 1;
    }
  }
}

}  // namespace

std::string Recording::Where(std::size_t i) const {
  if (i < line.size()) return source + ":" + std::to_string(line[i]);
  return source + "[sample " + std::to_string(i) + "]";
}

Recording ReadLaneCsv(const std::string& path, const CsvReadOptions& options) {
  io::RequireRegularFileIfExists(path, "data");
  std::ifstream stream(path, std::ios::binary);
  if (!stream) {
    throw core::ConfigError("cannot open data file '" + path + "': " + std::strerror(errno));
  }
  std::stringstream buffer;
  buffer << stream.rdbuf();
  if (stream.bad()) {
    throw core::ConfigError("cannot read data file '" + path + "': " + std::strerror(errno));
  }
  const std::string text = buffer.str();

  std::size_t position = 0;
  int line_number = 0;
  // Next line as [begin, end) without the line ending; false at end of text.
  const auto next_line = [&](std::size_t& begin, std::size_t& end) {
    if (position >= text.size()) return false;
    begin = position;
    std::size_t newline = text.find('\n', position);
    if (newline == std::string::npos) newline = text.size();
    end = newline;
    if (end > begin && text[end - 1] == '\r') --end;
    position = newline + 1;
    ++line_number;
    return true;
  };

  std::size_t begin = 0;
  std::size_t end = 0;
  if (!next_line(begin, end)) {
    Fail(path, 1, io::LaneColumnName(LaneColumn::kTime), "the file is empty (no header row)");
  }
  std::vector<std::string> header;
  SplitCells(text, begin, end, header);
  // column_of[c] = index in the file of lane column c, or -1 if absent.
  std::array<int, io::kLaneColumnCount> column_of;
  column_of.fill(-1);
  std::vector<int> lane_column_at(header.size(), -1);
  for (std::size_t i = 0; i < header.size(); ++i) {
    int found = -1;
    for (std::size_t c = 0; c < io::kLaneColumnCount; ++c) {
      if (header[i] == io::kLaneColumnNames[c]) found = static_cast<int>(c);
    }
    if (found < 0) {
      Fail(path, 1, header[i],
           "unknown column (header column " + std::to_string(i + 1) +
               "; the lane CSV columns are time_s, desired_position_rad, ...)");
    }
    if (column_of[found] >= 0) Fail(path, 1, header[i], "duplicated column");
    column_of[found] = static_cast<int>(i);
    lane_column_at[i] = found;
  }
  for (LaneColumn c : kRequiredColumns) {
    if (column_of[static_cast<std::size_t>(c)] < 0) {
      Fail(path, 1, io::LaneColumnName(c), "missing column (the fits need it)");
    }
  }

  Recording r;
  r.source = path;
  std::vector<std::string> cells;
  std::array<double, io::kLaneColumnCount> values;
  const std::size_t weight_norm = static_cast<std::size_t>(LaneColumn::kWeightNorm);
  while (next_line(begin, end)) {
    SplitCells(text, begin, end, cells);
    if (cells.size() < header.size()) {
      Fail(path, line_number, header[cells.size()],
           "missing cell (the row has " + std::to_string(cells.size()) + " cells, the header " +
               std::to_string(header.size()) + ")");
    }
    if (cells.size() > header.size()) {
      Fail(path, line_number, "#" + std::to_string(header.size() + 1),
           "extra cell beyond the header's " + std::to_string(header.size()) + " columns");
    }
    for (std::size_t i = 0; i < cells.size(); ++i) {
      const std::size_t lane_column = static_cast<std::size_t>(lane_column_at[i]);
      const std::string& cell = cells[i];
      if (cell.empty()) {
        if (lane_column == weight_norm) {
          values[lane_column] = std::nan("");
          continue;
        }
        Fail(path, line_number, header[i], "empty cell (only weight_norm may be empty)");
      }
      double value = 0.0;
      const char* first = cell.data();
      const char* last = cell.data() + cell.size();
      const auto result = std::from_chars(first, last, value);
      if (result.ec != std::errc() || result.ptr != last) {
        Fail(path, line_number, header[i], Shown(cell) + " is not a number");
      }
      if (!std::isfinite(value)) {
        Fail(path, line_number, header[i], Shown(cell) + " is not finite");
      }
      values[lane_column] = value;
    }
    const double t = values[static_cast<std::size_t>(LaneColumn::kTime)];
    if (!r.time_s.empty() && !(t > r.time_s.back())) {
      std::ostringstream message;
      message.precision(17);
      message << t << " does not come after the previous row's " << r.time_s.back()
              << " (time must increase strictly)";
      Fail(path, line_number, io::LaneColumnName(LaneColumn::kTime), message.str());
    }
    r.time_s.push_back(t);
    r.desired_position_rad.push_back(
        values[static_cast<std::size_t>(LaneColumn::kDesiredPosition)]);
    r.desired_velocity_rad_s.push_back(
        values[static_cast<std::size_t>(LaneColumn::kDesiredVelocity)]);
    r.desired_acceleration_rad_s2.push_back(
        values[static_cast<std::size_t>(LaneColumn::kDesiredAcceleration)]);
    r.measured_position_rad.push_back(
        values[static_cast<std::size_t>(LaneColumn::kMeasuredPosition)]);
    r.applied_torque_nm.push_back(values[static_cast<std::size_t>(LaneColumn::kAppliedTorque)]);
    r.line.push_back(line_number);
  }
  if (r.size() < options.min_samples) {
    Fail(path, line_number + 1, io::LaneColumnName(LaneColumn::kTime),
         "too few samples: " + std::to_string(r.size()) + " data rows, at least " +
             std::to_string(options.min_samples) + " needed");
  }
  return r;
}

Recording RecordingFromSamples(const std::vector<core::LaneSample>& samples, std::string source) {
  Recording r;
  r.source = std::move(source);
  for (const core::LaneSample& s : samples) {
    r.time_s.push_back(s.time_s);
    r.desired_position_rad.push_back(s.desired.position_rad);
    r.desired_velocity_rad_s.push_back(s.desired.velocity_rad_s);
    r.desired_acceleration_rad_s2.push_back(s.desired.acceleration_rad_s2);
    r.measured_position_rad.push_back(s.measured_position_rad);
    r.applied_torque_nm.push_back(s.applied_torque_nm);
  }
  return r;
}

}  // namespace stiction::identification
