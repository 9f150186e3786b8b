#include "stiction/cli/figures.h"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

#include "stiction/cli/process_group.h"
#include "stiction/config/compensator_registry.h"
#include "stiction/config/config_writers.h"
#include "stiction/io/lane_csv.h"

namespace stiction::cli {

namespace {

// gnuplot column numbers (1-based) of the lane CSV.
int Column(io::LaneColumn column) { return static_cast<int>(column) + 1; }

// One colour per kind of compensator (its place in the registry), the same in
// every scenario's figure; a second lane of a kind (srwnn-tuned beside srwnn)
// takes the next spare colour.
std::vector<std::string> LaneColours(const Report& report) {
  static const char* const kKinds[] = {"#d62728", "#8c564b", "#1f77b4",
                                       "#2ca02c", "#7f7f7f", "#bcbd22"};
  static const char* const kSpare[] = {"#ff7f0e", "#9467bd", "#e377c2", "#17becf"};
  constexpr std::size_t kKindCount = sizeof(kKinds) / sizeof(kKinds[0]);
  constexpr std::size_t kSpareCount = sizeof(kSpare) / sizeof(kSpare[0]);
  const std::vector<config::CompensatorKind>& kinds = config::RegisteredCompensators();
  std::vector<std::string> colours;
  std::set<std::string> coloured_kinds;
  std::size_t spares = 0;
  for (const LaneReport& lane : report.lanes) {
    const auto kind =
        std::find_if(kinds.begin(), kinds.end(),
                     [&](const config::CompensatorKind& k) { return lane.compensator == k.name; });
    const auto index = static_cast<std::size_t>(kind - kinds.begin());
    if (index < kKindCount && coloured_kinds.insert(lane.compensator).second) {
      colours.emplace_back(kKinds[index]);
    } else {
      colours.emplace_back(kSpare[spares++ % kSpareCount]);
    }
  }
  return colours;
}

std::string PlotCommand(const Report& report, int y_column, bool weights_only,
                        const std::string& every, bool with_desired) {
  std::string plot = "plot ";
  bool first = true;
  const std::vector<std::string> colours = LaneColours(report);
  if (with_desired && !report.lanes.empty()) {
    plot += config::DoubleQuoted(report.lanes.front().csv_file) + " skip 1" + every + " using " +
            std::to_string(Column(io::LaneColumn::kTime)) + ":" +
            std::to_string(Column(io::LaneColumn::kDesiredPosition)) +
            " with lines lw 3 dt 2 lc rgb \"black\" title \"θd (desired)\"";
    first = false;
  }
  for (std::size_t i = 0; i < report.lanes.size(); ++i) {
    const LaneReport& lane = report.lanes[i];
    if (weights_only && std::isnan(lane.metrics.max_weight_norm)) continue;
    plot += std::string(first ? "" : ", \\\n     ") + config::DoubleQuoted(lane.csv_file) +
            " skip 1" + every + " using " + std::to_string(Column(io::LaneColumn::kTime)) + ":" +
            std::to_string(y_column) + " with lines lw 1.5 lc rgb " +
            config::DoubleQuoted(colours[i]) + " title " +
            config::DoubleQuoted((with_desired ? "θ " : "") + lane.name);
    first = false;
  }
  return plot + "\n";
}

}  // namespace

std::string Figure4Script(const Report& report, const std::string& png_file) {
  // A 1200-pixel-wide panel shows no more than ~12 000 points per curve, and
  // gnuplot's time grows with the points: plot every n-th row beyond that (the
  // CSVs keep every cycle, and the report's numbers come from all of them).
  constexpr double kMaxPlotPoints = 12000.0;
  const double rows = report.duration_s / report.servo_period_s;
  const long stride =
      rows > kMaxPlotPoints ? static_cast<long>(std::ceil(rows / kMaxPlotPoints)) : 1;
  const std::string every = stride > 1 ? " every " + std::to_string(stride) : "";
  const std::string ss = FormatGeneral(report.steady_state_from_s);
  bool any_weights = false;
  for (const LaneReport& lane : report.lanes) {
    any_weights = any_weights || !std::isnan(lane.metrics.max_weight_norm);
  }

  std::string s;
  s += "# Figure 4 of the paper, for scenario '" + report.scenario + "' (" + report.transport +
       "), as written by\n# `stiction compare`. Re-plot from the lane CSVs beside this file:\n"
       "#   cd <this directory> && gnuplot figure4.gp      (writes " +
       png_file +
       ")\n"
       "# Lane CSV columns used: " +
       std::to_string(Column(io::LaneColumn::kTime)) + " time_s, " +
       std::to_string(Column(io::LaneColumn::kDesiredPosition)) + " desired_position_rad, " +
       std::to_string(Column(io::LaneColumn::kPosition)) + " position_rad, " +
       std::to_string(Column(io::LaneColumn::kTrackingError)) + " tracking_error_rad, " +
       std::to_string(Column(io::LaneColumn::kCommandedTorque)) + " commanded_torque_nm, " +
       std::to_string(Column(io::LaneColumn::kWeightNorm)) +
       " weight_norm.\n"
       "# The dotted line marks the start of the steady-state window of the report's\n"
       "# error and torque figures (" +
       ss + " s).\n";
  if (stride > 1) {
    s += "# Every " + std::to_string(stride) +
         "th row is plotted (decimated for plotting only; edit `every` to change).\n";
  }
  s += "set terminal pngcairo size 1200,1500 font \"DejaVu Sans,11\" noenhanced\n";
  s += "set output " + config::DoubleQuoted(png_file) + "\n";
  s += "set datafile separator \",\"\n";
  s += "set grid lc rgb \"#dddddd\"\n";
  s += "set key outside right top vertical samplen 2 width 1\n";
  s += "set lmargin 12\nset rmargin 24\n";
  s += "set xrange [0:" + FormatGeneral(report.duration_s) + "]\n";
  s += "set arrow 1 from " + ss + ", graph 0 to " + ss +
       ", graph 1 nohead dt 3 lw 1.5 lc rgb \"#555555\"\n";
  s += "set format y \"%g\"\n";
  s += "set multiplot layout 4,1 title " +
       config::DoubleQuoted(report.scenario + " — " + report.description + " [" + report.transport +
                            "]") +
       " font \",13\"\n";
  s += "set title \"(a) desired position θd and joint position θ\"\n";
  s += "set xlabel \"\"\nset ylabel \"θ [rad]\"\n";
  s += PlotCommand(report, Column(io::LaneColumn::kPosition), false, every, true);
  s += "set title \"(b) tracking error e = θd − θ\"\n";
  s += "set ylabel \"e [rad]\"\n";
  s += PlotCommand(report, Column(io::LaneColumn::kTrackingError), false, every, false);
  // The start-up transient (θ̇d(0) ≠ 0 against a joint at rest) can be many
  // times the steady-state torque: the panel is scaled to the window's peak.
  double peak_torque_nm = 0.0;
  for (const LaneReport& lane : report.lanes) {
    peak_torque_nm = std::max(peak_torque_nm, lane.metrics.peak_torque_nm);
  }
  const std::string torque_range =
      FormatGeneral(peak_torque_nm > 0.0 ? 1.25 * peak_torque_nm : 1.0);
  s += "set title \"(c) controller torque τ (commanded; axis at 1.25× the steady-state peak)\"\n";
  s += "set ylabel \"τ [N·m]\"\n";
  s += "set yrange [-" + torque_range + ":" + torque_range + "]\n";
  s += PlotCommand(report, Column(io::LaneColumn::kCommandedTorque), false, every, false);
  s += "set yrange [*:*]\n";
  s += "set title \"(d) weight norm ‖Ŵ‖ (L2, adapted SRWNN weights)\"\n";
  s += "set xlabel \"time t [s]\"\nset ylabel \"‖Ŵ‖ [N·m]\"\n";
  if (any_weights) {
    s += PlotCommand(report, Column(io::LaneColumn::kWeightNorm), true, every, false);
  } else {
    s += "set yrange [0:1]\nset label 1 \"no lane of this scenario adapts weights\" at graph "
         "0.5, graph 0.5 center\nunset arrow 1\nplot NaN notitle\n";
  }
  s += "unset multiplot\n";
  return s;
}

std::string FindGnuplot() {
  if (::access("/usr/bin/gnuplot", X_OK) == 0) return "/usr/bin/gnuplot";
  return FindProgram("gnuplot");
}

GnuplotRunner::GnuplotRunner(std::string gnuplot, std::size_t max_parallel,
                             std::chrono::milliseconds timeout)
    : gnuplot_(std::move(gnuplot)),
      max_parallel_(max_parallel == 0 ? 1 : max_parallel),
      timeout_(timeout) {}

GnuplotRunner::~GnuplotRunner() { processes_.StopAll(std::chrono::milliseconds(0)); }

void GnuplotRunner::Start(const std::string& key, const std::string& dir, const std::string& script,
                          const std::string& output) {
  while (running_.size() >= max_parallel_) Reap(true);
  std::error_code ec;
  std::filesystem::remove(dir + "/" + output, ec);
  processes_.Start(key, {gnuplot_, script}, dir + "/gnuplot.log", dir);
  running_.push_back({key, dir, output, std::chrono::steady_clock::now()});
}

GnuplotRunner::Outcome GnuplotRunner::Finish(const Job& job, const ProcessGroup::Exit& exit) const {
  Outcome outcome;
  outcome.key = job.key;
  outcome.output = job.output;
  const std::string log_path = job.dir + "/gnuplot.log";
  const std::string png = job.dir + "/" + job.output;
  std::error_code ec;
  const bool made = std::filesystem::file_size(png, ec) > 0 && !ec;
  if (job.timed_out) {
    outcome.problem =
        "gnuplot did not finish within " + std::to_string(timeout_.count() / 1000) + " s (killed)";
  } else if (exit.status != 0) {
    outcome.problem = "gnuplot failed (" +
                      (exit.exited ? "exit " + std::to_string(exit.status)
                                   : "signal " + std::to_string(exit.status - 128)) +
                      "): " + LastLogLine(log_path) + " (see " + log_path + ")";
  } else if (!made) {
    outcome.problem = "gnuplot wrote no " + png + ": " + LastLogLine(log_path);
  } else {
    outcome.ok = true;
    // gnuplot's warnings (if any) stay in the log; an empty log is removed.
    if (std::filesystem::file_size(log_path, ec) == 0 && !ec) std::filesystem::remove(log_path, ec);
  }
  return outcome;
}

void GnuplotRunner::Reap(bool block) {
  while (true) {
    for (Job& job : running_) {
      if (!job.timed_out && std::chrono::steady_clock::now() - job.started > timeout_) {
        job.timed_out = processes_.Signal(job.key, SIGKILL);
      }
    }
    const std::vector<ProcessGroup::Exit> exits = processes_.Poll();
    for (const ProcessGroup::Exit& exit : exits) {
      const auto job = std::find_if(running_.begin(), running_.end(),
                                    [&](const Job& j) { return j.key == exit.name; });
      if (job == running_.end()) continue;
      done_.push_back(Finish(*job, exit));
      running_.erase(job);
    }
    if (!block || !exits.empty() || running_.empty()) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

std::vector<GnuplotRunner::Outcome> GnuplotRunner::WaitAll() {
  while (!running_.empty()) Reap(true);
  return done_;
}

}  // namespace stiction::cli
