#include "stiction/identification/drive_log.h"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

#include "stiction/core/errors.h"
#include "stiction/core/metrics.h"
#include "stiction/core/number_text.h"
#include "stiction/core/validate.h"
#include "stiction/io/input_file.h"

namespace stiction::identification {

namespace {

constexpr double kPi = 3.14159265358979323846;

std::string Trim(const std::string& s) {
  std::size_t begin = 0;
  std::size_t end = s.size();
  while (begin < end && (s[begin] == ' ' || s[begin] == '\t' || s[begin] == '"')) ++begin;
  while (end > begin && (s[end - 1] == ' ' || s[end - 1] == '\t' || s[end - 1] == '"')) --end;
  return s.substr(begin, end - begin);
}

std::vector<std::string> Split(const std::string& s, char separator) {
  std::vector<std::string> out;
  std::size_t begin = 0;
  while (true) {
    const std::size_t at = s.find(separator, begin);
    out.push_back(Trim(s.substr(begin, at == std::string::npos ? std::string::npos : at - begin)));
    if (at == std::string::npos) return out;
    begin = at + 1;
  }
}

// A positive number after a unit's ':' ("counts:4096", "rated:2.5").
double UnitArgument(const std::string& key, const std::string& unit, const std::string& text) {
  double value = 0.0;
  const auto r = std::from_chars(text.data(), text.data() + text.size(), value);
  if (r.ec != std::errc() || r.ptr != text.data() + text.size() || !(value > 0.0) ||
      !std::isfinite(value)) {
    throw core::ValidationError(
        "units", "units " + key + "=" + unit + ": '" + text + "' must be a positive number");
  }
  return value;
}

// Key=value pairs of a comma-separated value of DriveLogOptions::`field`.
std::vector<std::pair<std::string, std::string>> Pairs(const std::string& field,
                                                       const std::string& spec) {
  std::vector<std::pair<std::string, std::string>> pairs;
  for (const std::string& item : Split(spec, ',')) {
    const std::size_t eq = item.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == item.size()) {
      throw core::ValidationError(field, field + " " + spec + ": '" + item + "' is not KEY=VALUE");
    }
    const std::string key = item.substr(0, eq);
    for (const auto& [k, v] : pairs) {
      if (k == key) {
        throw core::ValidationError(field, field + " " + spec + ": '" + key + "' given twice");
      }
    }
    pairs.emplace_back(key, item.substr(eq + 1));
  }
  return pairs;
}

[[noreturn]] void Fail(const std::string& path, int line, const std::string& column,
                       const std::string& message) {
  throw core::ConfigError(path + ":" + std::to_string(line) + ": column '" + column +
                          "': " + message);
}

// The same for data that disagrees with DriveLogOptions::`field` (the
// message names it).
[[noreturn]] void FailWith(const std::string& field, const std::string& path, int line,
                           const std::string& column, const std::string& message) {
  throw core::ValidationError(
      field, path + ":" + std::to_string(line) + ": column '" + column + "': " + message);
}

using core::Median;

double Rms(const std::vector<double>& v) {
  double sum = 0.0;
  for (double x : v) sum += x * x;
  return v.empty() ? 0.0 : std::sqrt(sum / static_cast<double>(v.size()));
}

struct Raw {
  std::vector<double> time;
  std::vector<double> position;
  std::vector<double> torque;
  std::vector<double> velocity;
  std::vector<int> line;
};

Raw ReadColumns(const std::string& path, const DriveLogColumns& columns) {
  io::RequireRegularFileIfExists(path, "data");
  std::ifstream stream(path, std::ios::binary);
  if (!stream) {
    throw core::ConfigError("cannot open data file '" + path + "': " + std::strerror(errno));
  }
  std::string text;
  int line_number = 1;
  if (!std::getline(stream, text)) Fail(path, 1, columns.time, "the file is empty (no header)");
  if (!text.empty() && text.back() == '\r') text.pop_back();
  char separator = ',';
  if (text.find(',') == std::string::npos) {
    if (text.find(';') != std::string::npos) separator = ';';
    if (text.find('\t') != std::string::npos) separator = '\t';
  }
  const std::vector<std::string> header = Split(text, separator);
  std::string header_list;
  for (const std::string& h : header) header_list += (header_list.empty() ? "" : ", ") + h;
  const auto index_of = [&](const std::string& key, const std::string& name) -> int {
    if (name.empty()) return -1;
    int found = -1;
    for (std::size_t i = 0; i < header.size(); ++i) {
      if (header[i] != name) continue;
      if (found >= 0) Fail(path, 1, name, "the header has this column twice");
      found = static_cast<int>(i);
    }
    if (found < 0) {
      FailWith(
          "columns", path, 1, name,
          "missing column (columns " + key + "=" + name + "; the header has " + header_list + ")");
    }
    return found;
  };
  const int time_at = index_of("time", columns.time);
  const int position_at = index_of("position", columns.position);
  const int torque_at = index_of("torque", columns.torque);
  const int velocity_at = index_of("velocity", columns.velocity);
  const int needed = std::max({time_at, position_at, torque_at, velocity_at}) + 1;

  Raw raw;
  std::vector<std::string> cells;
  const auto parse = [&](int at, const std::string& name) {
    const std::string& cell = cells[static_cast<std::size_t>(at)];
    if (cell.empty()) Fail(path, line_number, name, "empty cell");
    double value = 0.0;
    const auto r = std::from_chars(cell.data(), cell.data() + cell.size(), value);
    if (r.ec != std::errc() || r.ptr != cell.data() + cell.size()) {
      Fail(path, line_number, name,
           "'" + (cell.size() > 40 ? cell.substr(0, 40) + "..." : cell) + "' is not a number");
    }
    if (!std::isfinite(value)) Fail(path, line_number, name, "'" + cell + "' is not finite");
    return value;
  };
  while (std::getline(stream, text)) {
    ++line_number;
    if (!text.empty() && text.back() == '\r') text.pop_back();
    if (Trim(text).empty()) continue;
    cells = Split(text, separator);
    if (static_cast<int>(cells.size()) < needed) {
      Fail(path, line_number, header[cells.size()],
           "missing cell (the row has " + std::to_string(cells.size()) + " cells, the header " +
               std::to_string(header.size()) + ")");
    }
    const double t = parse(time_at, columns.time);
    if (!raw.time.empty() && !(t > raw.time.back())) {
      std::ostringstream message;
      message.precision(12);
      message << t << " does not come after the previous row's " << raw.time.back()
              << " (time must increase strictly)";
      Fail(path, line_number, columns.time, message.str());
    }
    raw.time.push_back(t);
    raw.position.push_back(parse(position_at, columns.position));
    raw.torque.push_back(parse(torque_at, columns.torque));
    if (velocity_at >= 0) raw.velocity.push_back(parse(velocity_at, columns.velocity));
    raw.line.push_back(line_number);
  }
  if (stream.bad()) {
    throw core::ConfigError("cannot read data file '" + path + "': " + std::strerror(errno));
  }
  return raw;
}

// Index of the first element of sorted `t` greater than x, minus one (the
// sample whose hold period contains x), clamped to [0, n − 1].
std::size_t SampleAt(const std::vector<double>& t, double x) {
  const auto it = std::upper_bound(t.begin(), t.end(), x);
  if (it == t.begin()) return 0;
  return static_cast<std::size_t>(it - t.begin()) - 1;
}

double Interpolate(const std::vector<double>& t, const std::vector<double>& x, double at) {
  const std::size_t k = SampleAt(t, at);
  if (k + 1 >= t.size()) return x.back();
  const double a = (at - t[k]) / (t[k + 1] - t[k]);
  return x[k] + a * (x[k + 1] - x[k]);
}

// ∫ of the zero-order-hold signal x (x[k] over [t_k, t_k+1), the last held
// on) from `from` to `to`, divided by (to − from).
double HoldAverage(const std::vector<double>& t, const std::vector<double>& x, double from,
                   double to) {
  std::size_t k = SampleAt(t, from);
  double area = 0.0;
  double a = from;
  while (a < to) {
    const double b = k + 1 < t.size() ? std::min(t[k + 1], to) : to;
    area += x[k] * (b - a);
    a = b;
    ++k;
  }
  return area / (to - from);
}

struct Plateau {
  std::size_t begin{0};
  std::size_t end{0};  // one past
  double speed_rad_s{0.0};
};

// Constant-velocity stretches of v (see DriveLogOptions), greedy from the
// left. The speed is the slope of θ over the plateau's last half.
std::vector<Plateau> FindPlateaus(const std::vector<double>& t, const std::vector<double>& theta,
                                  const std::vector<double>& v, const DriveLogOptions& options) {
  const std::size_t n = v.size();
  // The noise of v from its nonzero sample-to-sample changes: for a
  // quantised encoder most changes are exactly 0 and the others one velocity
  // quantum, which is then the noise level.
  std::vector<double> steps;
  steps.reserve(n);
  for (std::size_t k = 1; k < n; ++k) {
    const double step = std::abs(v[k] - v[k - 1]);
    if (step > 0.0) steps.push_back(step);
  }
  const double noise = steps.empty() ? 0.0 : 1.4826 * Median(steps);
  const double floor = 3.0 * noise + 1e-7;
  std::vector<Plateau> plateaus;
  std::size_t k = 0;
  while (k < n) {
    if (std::abs(v[k]) <= floor) {
      ++k;
      continue;
    }
    double sum = v[k];
    std::size_t j = k + 1;
    while (j < n) {
      const double mean = sum / static_cast<double>(j - k);
      if (std::abs(v[j] - mean) > options.plateau_relative_tolerance * std::abs(mean) + floor) {
        break;
      }
      sum += v[j];
      ++j;
    }
    const double mean = sum / static_cast<double>(j - k);
    if (j - k >= options.min_plateau_samples && t[j - 1] - t[k] >= options.min_plateau_s &&
        std::abs(mean) > floor) {
      const std::size_t first = j - (j - k) / 2;
      double tm = 0.0;
      double xm = 0.0;
      for (std::size_t i = first; i < j; ++i) {
        tm += t[i];
        xm += theta[i];
      }
      const double count = static_cast<double>(j - first);
      tm /= count;
      xm /= count;
      double stt = 0.0;
      double stx = 0.0;
      for (std::size_t i = first; i < j; ++i) {
        stt += (t[i] - tm) * (t[i] - tm);
        stx += (t[i] - tm) * (theta[i] - xm);
      }
      plateaus.push_back({k, j, stx / stt});
      k = j;
    } else {
      ++k;
    }
  }
  return plateaus;
}

// A power of two or a multiple of 1000 within 0.05 % of x, else round(x).
long SnapCounts(double x) {
  const double power = std::exp2(std::round(std::log2(x)));
  if (std::abs(power - x) <= 5e-4 * x) return static_cast<long>(power);
  const double thousands = 1000.0 * std::round(x / 1000.0);
  if (thousands > 0.0 && std::abs(thousands - x) <= 5e-4 * x) return static_cast<long>(thousands);
  return std::lround(x);
}

}  // namespace

long EstimateCountsPerRev(const std::vector<double>& position_rad) {
  std::vector<double> steps;
  for (std::size_t k = 1; k < position_rad.size(); ++k) {
    const double d = std::abs(position_rad[k] - position_rad[k - 1]);
    if (d > 1e-12) steps.push_back(d);
  }
  if (steps.size() < 100) return 0;
  // Every step a whole number of quanta (printing rounds each a little).
  // The quantum: first the smallest step, refined on the steps of up to 10
  // quanta (mean step per quantum), then every step is checked against it.
  double quantum = *std::min_element(steps.begin(), steps.end());
  double quanta = 0.0;
  double travel = 0.0;
  for (double d : steps) {
    const double n = std::round(d / quantum);
    if (n > 10.0) continue;
    if (std::abs(d / quantum - n) > 0.05) return 0;
    quanta += n;
    travel += d;
  }
  quantum = travel / quanta;
  for (double d : steps) {
    if (std::abs(d / quantum - std::round(d / quantum)) > 0.05) return 0;
  }
  const double counts = 2.0 * kPi / quantum;
  return counts >= 1.0 ? SnapCounts(counts) : 0;
}

DriveLogColumns ParseDriveLogColumns(const std::string& spec) {
  DriveLogColumns c;
  for (const auto& [key, value] : Pairs("columns", spec)) {
    if (key == "time") {
      c.time = value;
    } else if (key == "position") {
      c.position = value;
    } else if (key == "torque") {
      c.torque = value;
    } else if (key == "velocity") {
      c.velocity = value;
    } else {
      throw core::ValidationError("columns", "columns " + spec + ": unknown key '" + key +
                                                 "' (keys: time, position, torque, velocity)");
    }
  }
  for (const auto& [key, value] : {std::pair<const char*, const std::string*>{"time", &c.time},
                                   {"position", &c.position},
                                   {"torque", &c.torque}}) {
    if (value->empty()) {
      throw core::ValidationError("columns", "columns " + spec + ": missing " + key + "=COLUMN");
    }
  }
  return c;
}

DriveLogUnits ParseDriveLogUnits(const std::string& spec) {
  DriveLogUnits u;
  if (spec.empty()) return u;
  for (const auto& [key, unit] : Pairs("units", spec)) {
    const std::size_t colon = unit.find(':');
    const std::string name = unit.substr(0, colon);
    const std::string argument = colon == std::string::npos ? "" : unit.substr(colon + 1);
    const bool has_argument = colon != std::string::npos;
    if (key == "position") {
      if (unit == "rad") {
        u.position_rad = 1.0;
      } else if (unit == "deg") {
        u.position_rad = kPi / 180.0;
      } else if (name == "counts" && has_argument) {
        u.position_rad = 2.0 * kPi / UnitArgument(key, unit, argument);
      } else {
        throw core::ValidationError(
            "units",
            "units position=" + unit + ": must be rad, deg or counts:N (N counts per revolution)");
      }
      u.position_text = unit;
    } else if (key == "torque") {
      if (unit == "Nm" || unit == "N.m") {
        u.torque_nm = 1.0;
      } else if (unit == "mNm" || unit == "mN.m") {
        u.torque_nm = 1e-3;
      } else if (name == "rated" && has_argument) {
        u.torque_nm = UnitArgument(key, unit, argument) / 1000.0;
      } else {
        throw core::ValidationError(
            "units", "units torque=" + unit +
                         ": must be Nm, mNm or rated:X (per-mille of a rated torque X N·m)");
      }
      u.torque_text = unit;
    } else if (key == "time") {
      if (unit == "s") {
        u.time_s = 1.0;
      } else if (unit == "ms") {
        u.time_s = 1e-3;
      } else {
        throw core::ValidationError("units", "units time=" + unit + ": must be s or ms");
      }
      u.time_text = unit;
    } else if (key == "velocity") {
      const std::size_t slash = unit.rfind("/s");
      if (unit == "rad/s") {
        u.velocity_rad_s = 1.0;
      } else if (unit == "deg/s") {
        u.velocity_rad_s = kPi / 180.0;
      } else if (unit == "rpm") {
        u.velocity_rad_s = 2.0 * kPi / 60.0;
      } else if (name == "counts" && has_argument && slash != std::string::npos &&
                 slash + 2 == unit.size() && slash > colon) {
        u.velocity_rad_s =
            2.0 * kPi / UnitArgument(key, unit, unit.substr(colon + 1, slash - colon - 1));
      } else {
        throw core::ValidationError(
            "units", "units velocity=" + unit + ": must be rad/s, deg/s, rpm or counts:N/s");
      }
      u.velocity_text = unit;
    } else {
      throw core::ValidationError("units", "units " + spec + ": unknown key '" + key +
                                               "' (keys: position, torque, time, velocity)");
    }
  }
  return u;
}

ExperimentHint ParseExperimentHint(const std::string& name) {
  if (name == "auto") return ExperimentHint::kAuto;
  if (name == "sweep" || name == "velocity-sweep") return ExperimentHint::kSweep;
  if (name == "presliding") return ExperimentHint::kPresliding;
  if (name == "trajectory") return ExperimentHint::kTrajectory;
  throw core::ValidationError(
      "experiment", "experiment " + name + " must be one of: sweep, presliding, trajectory, auto");
}

std::vector<double> ZeroPhaseDerivative(const std::vector<double>& t, const std::vector<double>& x,
                                        std::size_t half_width) {
  const std::size_t n = x.size();
  std::vector<double> d(n, 0.0);
  if (n < 2) return d;
  const std::size_t w = std::max<std::size_t>(1, std::min(half_width, (n - 1) / 2));
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t a = k >= w ? k - w : 0;
    const std::size_t b = std::min(n - 1, k + w);
    d[k] = (x[b] - x[a]) / (t[b] - t[a]);
  }
  return d;
}

DriveLogImport ImportDriveLog(const std::string& path, const DriveLogOptions& options) {
  const DriveLogColumns& columns = options.columns;
  const DriveLogUnits& units = options.units;
  Raw raw = ReadColumns(path, columns);
  DriveLogImport out;
  out.rows = raw.time.size();
  const int end_line = raw.line.empty() ? 2 : raw.line.back() + 1;
  if (raw.time.size() < std::max<std::size_t>(options.min_samples, 3)) {
    Fail(path, end_line, columns.time,
         "too few samples: " + std::to_string(raw.time.size()) + " data rows, at least " +
             std::to_string(std::max<std::size_t>(options.min_samples, 3)) + " needed");
  }
  const std::size_t rows = raw.time.size();
  for (std::size_t k = 0; k < rows; ++k) {
    raw.time[k] *= units.time_s;
    raw.position[k] *= units.position_rad;
    raw.torque[k] *= units.torque_nm;
  }
  const auto [tmin, tmax] = std::minmax_element(raw.torque.begin(), raw.torque.end());
  if (*tmin == *tmax) {
    Fail(path, raw.line.front(), columns.torque,
         "the torque is constant (" + core::Significant(*tmin / units.torque_nm, 6) + " in all " +
             std::to_string(rows) + " rows): a log with no excitation identifies nothing");
  }
  const double torque_peak = std::max(std::abs(*tmin), std::abs(*tmax));
  if (torque_peak > options.max_plausible_torque_nm) {
    const std::size_t at = static_cast<std::size_t>(
        (std::abs(*tmax) >= std::abs(*tmin) ? tmax : tmin) - raw.torque.begin());
    Fail(path, raw.line[at], columns.torque,
         "torque " + core::Significant(torque_peak, 4) + " N·m (torque=" + units.torque_text +
             ") is implausible for a joint (> " +
             core::Significant(options.max_plausible_torque_nm, 4) +
             " N·m): is the unit right (mNm? rated:X?)");
  }

  // Sample time: median, deviation, plausibility.
  std::vector<double> periods(rows - 1);
  for (std::size_t k = 0; k + 1 < rows; ++k) periods[k] = raw.time[k + 1] - raw.time[k];
  const double ts = Median(periods);
  double deviation = 0.0;
  for (double p : periods) deviation = std::max(deviation, std::abs(p - ts) / ts);
  out.sample_period_s = ts;
  for (std::size_t k = 0; k + 1 < rows; ++k) {
    if (periods[k] > options.max_gap_periods * ts) {
      Fail(path, raw.line[k + 1], columns.time,
           "a gap of " + core::Significant(periods[k] / units.time_s, 4) + " " + units.time_text +
               " after the previous row (" + core::Significant(periods[k] / ts, 3) +
               " × the median period " + core::Significant(ts / units.time_s, 4) + " " +
               units.time_text + "): a log with holes is not resampled; split it there");
    }
  }
  out.max_period_deviation = deviation;
  const double rate_hz = 1.0 / ts;
  if (rate_hz < options.min_plausible_rate_hz || rate_hz > options.max_plausible_rate_hz) {
    Fail(path, raw.line[1], columns.time,
         "median sample period " + core::Significant(ts, 4) + " s (" +
             core::Significant(rate_hz, 4) + " Hz, time=" + units.time_text +
             ") is implausible for a drive log (" +
             core::Significant(options.min_plausible_rate_hz, 4) + " Hz to " +
             core::Significant(options.max_plausible_rate_hz, 4) +
             " Hz): is the time unit right (s? ms?)");
  }
  out.notes.push_back("units: time '" + columns.time + "' " + units.time_text + ", position '" +
                      columns.position + "' " + units.position_text + " → rad, torque '" +
                      columns.torque + "' " + units.torque_text + " → N·m");

  const bool counts_unit = units.position_text.rfind("counts:", 0) == 0;
  out.counts_per_rev = counts_unit ? std::lround(2.0 * kPi / units.position_rad)
                                   : EstimateCountsPerRev(raw.position);
  if (out.counts_per_rev > 0) {
    out.notes.push_back("encoder: " + std::to_string(out.counts_per_rev) + " counts/rev (" +
                        (counts_unit ? std::string("position=") + units.position_text
                                     : std::string("estimated from the position steps")) +
                        ")");
  }
  Recording& r = out.recording;
  r.source = path;
  std::vector<double> velocity_column;
  if (deviation > options.jitter_tolerance) {
    out.resampled = true;
    const std::size_t n =
        static_cast<std::size_t>(std::floor((raw.time.back() - raw.time.front()) / ts + 1e-9)) + 1;
    for (std::size_t j = 0; j < n; ++j) {
      const double t = raw.time.front() + static_cast<double>(j) * ts;
      r.time_s.push_back(t);
      r.measured_position_rad.push_back(Interpolate(raw.time, raw.position, t));
      r.applied_torque_nm.push_back(HoldAverage(raw.time, raw.torque, t, t + ts));
      if (!raw.velocity.empty()) velocity_column.push_back(Interpolate(raw.time, raw.velocity, t));
      r.line.push_back(raw.line[SampleAt(raw.time, t)]);
    }
    out.notes.push_back("sample time: irregular (median " + core::Significant(ts * 1e3, 4) +
                        " ms = " + core::Significant(rate_hz, 4) + " Hz, periods up to " +
                        core::Significant(100.0 * deviation, 3) +
                        " % off): resampled to a uniform " + core::Significant(ts * 1e3, 4) +
                        " ms grid, " + std::to_string(rows) + " → " + std::to_string(n) +
                        " samples (position interpolated linearly, torque averaged over each "
                        "period)");
  } else {
    r.time_s = raw.time;
    r.measured_position_rad = raw.position;
    r.applied_torque_nm = raw.torque;
    velocity_column = raw.velocity;
    r.line = raw.line;
    out.notes.push_back("sample time: regular (" + core::Significant(ts * 1e3, 4) +
                        " ms = " + core::Significant(rate_hz, 4) + " Hz, periods within " +
                        core::Significant(100.0 * deviation, 3) + " % of the median)");
  }
  const std::size_t n = r.size();

  // Velocity: from position (always, for the plausibility checks), and the
  // column if given.
  const std::size_t half_width =
      static_cast<std::size_t>(std::max(1.0, std::round(options.differentiator_half_width_s / ts)));
  const std::vector<double> v_position =
      ZeroPhaseDerivative(r.time_s, r.measured_position_rad, half_width);
  std::size_t fastest = 0;
  for (std::size_t k = 0; k < n; ++k) {
    if (std::abs(v_position[k]) > std::abs(v_position[fastest])) fastest = k;
  }
  const double peak_speed = std::abs(v_position[fastest]);
  if (peak_speed > options.max_plausible_speed_rad_s) {
    Fail(path, r.line[fastest], columns.position,
         "speed " + core::Significant(peak_speed, 4) + " rad/s (position=" + units.position_text +
             ") is implausible for a joint (> " +
             core::Significant(options.max_plausible_speed_rad_s, 4) +
             " rad/s): is the unit right (deg declared as rad? counts?)");
  }
  std::vector<double> v = v_position;
  if (!velocity_column.empty()) {
    out.velocity_from_position = false;
    const double factor = units.velocity_rad_s.value_or(units.position_rad);
    for (double& x : velocity_column) x *= factor;
    const double rms_column = Rms(velocity_column);
    const double rms_position = Rms(v_position);
    // Only where the joint moves enough for the derivative to be more than
    // encoder noise.
    if (peak_speed > 1e-2) {
      const double ratio = rms_column / rms_position;
      if (!(ratio >= 1.0 / 1.5 && ratio <= 1.5)) {
        Fail(path, r.line.front(), columns.velocity,
             "RMS velocity " + core::Significant(rms_column, 4) + " rad/s (velocity=" +
                 (units.velocity_text.empty() ? units.position_text + "/s" : units.velocity_text) +
                 ") is " + core::Significant(ratio, 3) + "× that of the position's derivative (" +
                 core::Significant(rms_position, 4) +
                 " rad/s): the units of position and velocity disagree");
      }
    }
    v = velocity_column;
    out.notes.push_back(
        "velocity: column '" + columns.velocity + "' (" +
        (units.velocity_text.empty() ? units.position_text + "/s" : units.velocity_text) + ")");
  } else {
    out.notes.push_back("velocity: from position, zero-phase central difference over ±" +
                        std::to_string(half_width) + " samples (±" +
                        core::Significant(static_cast<double>(half_width) * ts * 1e3, 4) + " ms)");
  }

  // The experiment.
  const auto [pmin, pmax] =
      std::minmax_element(r.measured_position_rad.begin(), r.measured_position_rad.end());
  const double range = *pmax - *pmin;
  // Plateaus are looked for in a smoother velocity than v when v comes from
  // the position: a quantised encoder's v jumps by a quantum q/(2w·Ts).
  const std::size_t plateau_width =
      static_cast<std::size_t>(std::max(1.0, std::round(options.plateau_half_width_s / ts)));
  const std::vector<Plateau> plateaus =
      FindPlateaus(r.time_s, r.measured_position_rad,
                   out.velocity_from_position && plateau_width > half_width
                       ? ZeroPhaseDerivative(r.time_s, r.measured_position_rad, plateau_width)
                       : v,
                   options);
  std::size_t covered = 0;
  for (const Plateau& p : plateaus) covered += p.end - p.begin;
  const bool sweep_like = plateaus.size() >= 3 && 2 * covered >= n;
  const std::string plateau_text =
      std::to_string(plateaus.size()) + " constant-velocity plateaus covering " +
      core::Significant(100.0 * static_cast<double>(covered) / static_cast<double>(n), 3) +
      " % of it";
  out.plateaus = plateaus.size();
  std::string why;
  switch (options.experiment) {
    case ExperimentHint::kAuto:
      out.detected = true;
      if (range < options.presliding_range_rad) {
        out.kind = RecordingKind::kPresliding;
        why = "detected: the position stays within " + core::Significant(range, 3) + " rad (< " +
              core::Significant(options.presliding_range_rad, 4) + " rad)";
      } else if (sweep_like) {
        out.kind = RecordingKind::kVelocitySweep;
        why = "detected: " + plateau_text;
      } else {
        out.kind = RecordingKind::kTrajectory;
        why = "detected: moves " + core::Significant(range, 3) + " rad, " + plateau_text;
      }
      break;
    case ExperimentHint::kSweep:
      if (!sweep_like) {
        FailWith("experiment", path, r.line.front(),
                 columns.position.empty() ? columns.time : columns.position,
                 "experiment sweep, but the log has " + plateau_text +
                     " (a sweep needs at least 3 plateaus covering half of it)");
      }
      out.kind = RecordingKind::kVelocitySweep;
      why = "as given; " + plateau_text;
      break;
    case ExperimentHint::kPresliding:
      out.kind = RecordingKind::kPresliding;
      why = "as given";
      break;
    case ExperimentHint::kTrajectory:
      out.kind = RecordingKind::kTrajectory;
      why = "as given";
      break;
  }
  out.notes.push_back(std::string("experiment: ") + RecordingKindName(out.kind) + " (" + why + ")");

  r.desired_position_rad.assign(n, 0.0);
  r.desired_velocity_rad_s.assign(n, 0.0);
  r.desired_acceleration_rad_s2.assign(n, 0.0);
  if (out.kind == RecordingKind::kVelocitySweep) {
    r.desired_position_rad = r.measured_position_rad;
    for (const Plateau& p : plateaus) {
      std::fill(r.desired_velocity_rad_s.begin() + static_cast<std::ptrdiff_t>(p.begin),
                r.desired_velocity_rad_s.begin() + static_cast<std::ptrdiff_t>(p.end),
                p.speed_rad_s);
    }
  } else if (out.kind == RecordingKind::kTrajectory) {
    r.desired_position_rad = r.measured_position_rad;
    r.desired_velocity_rad_s = v;
    r.desired_acceleration_rad_s2 = ZeroPhaseDerivative(r.time_s, v, half_width);
  }
  const RecordingKind seen = ClassifyRecording(r, options.min_plateau_samples);
  if (seen != out.kind) {
    FailWith("experiment", path, r.line.front(), columns.position,
             std::string("taken as a ") + RecordingKindName(out.kind) +
                 " run, but its signals look like a " + RecordingKindName(seen) +
                 " run to the fit (give experiment)");
  }
  return out;
}

}  // namespace stiction::identification
