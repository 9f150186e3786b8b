#include "stiction/cli/fit_plots.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "stiction/cli/figures.h"
#include "stiction/cli/report.h"
#include "stiction/core/number_text.h"
#include "stiction/identification/fit_views.h"

namespace stiction::cli {

namespace {

constexpr const char* kHeader =
    "set terminal pngcairo size 1200,%d font \"DejaVu Sans,11\" noenhanced\n"
    "set output \"%s\"\n"
    "set datafile separator \",\"\n"
    "set grid lc rgb \"#dddddd\"\n"
    "set key top left box opaque\n";

std::string Header(const std::string& png, int height) {
  char buffer[512];
  std::snprintf(buffer, sizeof(buffer), kHeader, height, png.c_str());
  return buffer;
}

std::string Stem(const std::string& path) {
  std::string stem = std::filesystem::path(path).stem().string();
  for (char& c : stem) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-')) c = '_';
  }
  return stem;
}

std::string StaticMapScript(const identification::FitResult& result,
                            const identification::StaticMapView& map) {
  double low = HUGE_VAL;
  double high = 0.0;
  for (const identification::SweepPoint& p : map.points) {
    low = std::min(low, std::abs(p.velocity_rad_s));
    high = std::max(high, std::abs(p.velocity_rad_s));
  }
  std::string s =
      "# Static friction map of `stiction fit --plots`: re-plot with\n"
      "#   cd <this directory> && gnuplot static_map.gp\n"
      "# static_map.csv: velocity_rad_s, mean_torque_nm, torque_std_nm, samples,\n"
      "# steady (1: steady sliding; 0: stick-slip, left out by the fit);\n"
      "# static_curve.csv: the fitted curve.\n";
  s += Header("static_map.png", 700);
  s += "set multiplot layout 1,2 title \"static map: plateaus (mean ± std of the torque) and "
       "the fitted " +
       std::string(core::FrictionModelName(result.friction.model)) + " curve\" font \",13\"\n";
  s += "set logscale x\nset format x \"%g\"\nset xlabel \"speed |v| [rad/s]\"\n";
  s += "set xrange [" + core::Significant(low / 1.5, 10) + ":" + core::Significant(high * 1.5, 10) +
       "]\n";
  const char* sides[] = {"forward (v > 0)", "backward (v < 0)"};
  for (int side = 0; side < 2; ++side) {
    const std::string pick = side == 0 ? "$1>0" : "$1<0";
    const std::string x = side == 0 ? "$1" : "(-$1)";
    s += "set title \"" + std::string(sides[side]) + "\"\n";
    s += "set ylabel \"friction torque [N·m]\"\n";
    s += "plot \"static_map.csv\" skip 1 using ((" + pick + " && $5==1)?" + x +
         ":NaN):2:3 with yerrorbars pt 7 ps 0.8 lc rgb \"#1f77b4\" title \"steady plateaus\", \\\n"
         "     \"static_map.csv\" skip 1 using ((" +
         pick + " && $5==0)?" + x +
         ":NaN):2:3 with yerrorbars pt 6 ps 0.8 lc rgb \"#999999\" title \"stick-slip (left "
         "out)\", \\\n"
         "     \"static_curve.csv\" skip 1 using ((" +
         pick + ")?" + x + ":NaN):2 with lines lw 2 lc rgb \"#d62728\" title \"fitted\"\n";
  }
  s += "unset multiplot\n";
  return s;
}

std::string RunScript(const std::string& stem, const identification::RunView& run) {
  constexpr double kMaxPoints = 12000.0;
  const double rows = static_cast<double>(run.time_s.size());
  const long stride = rows > kMaxPoints ? static_cast<long>(std::ceil(rows / kMaxPoints)) : 1;
  const std::string every = stride > 1 ? " every " + std::to_string(stride) : "";
  const std::string csv = "\"" + stem + ".csv\" skip 1" + every;
  std::string s = "# " + run.source + " replayed through the fitted joint (`stiction fit " +
                  "--plots`):\n#   cd <this directory> && gnuplot " + stem + ".gp\n# " + stem +
                  ".csv: time_s, measured_position_rad, simulated_position_rad, residual_rad,\n"
                  "# applied_torque_nm, simulated_friction_nm.\n";
  if (stride > 1) s += "# Every " + std::to_string(stride) + "th row is plotted.\n";
  s += Header(stem + ".png", 1100);
  const std::string how =
      run.observer_hz > 0.0
          ? "prediction through the " + core::Significant(run.observer_hz, 4) + " Hz observer"
          : std::string("open-loop simulation");
  s += "set multiplot layout 3,1 title \"" + stem + ": " +
       identification::RecordingKindName(run.kind) + " run, " + how + "\" font \",13\"\n";
  s += "set title \"(a) position: measured θm and simulated θ̂\"\nset ylabel \"θ [rad]\"\n";
  s += "plot " + csv + " using 1:2 with lines lw 2.5 lc rgb \"#1f77b4\" title \"measured\", \\\n" +
       "     " + csv + " using 1:3 with lines lw 1.2 dt 2 lc rgb \"#d62728\" title \"simulated\"\n";
  s += "set title \"(b) residual θm − θ̂\"\nset ylabel \"[rad]\"\n";
  s += "plot " + csv + " using 1:4 with lines lw 1 lc rgb \"#2ca02c\" title \"residual\"\n";
  s += "set title \"(c) torque: applied τ (measured) and simulated friction F̂\"\n"
       "set xlabel \"time t [s]\"\nset ylabel \"[N·m]\"\n";
  s += "plot " + csv + " using 1:5 with lines lw 2 lc rgb \"#1f77b4\" title \"applied τ\", \\\n" +
       "     " + csv +
       " using 1:6 with lines lw 1.2 dt 2 lc rgb \"#d62728\" title \"simulated F̂\"\n";
  s += "unset multiplot\n";
  return s;
}

std::string ParametersScript(std::size_t count) {
  std::string s =
      "# Parameters of `stiction fit --plots` with their 95 % confidence intervals:\n"
      "#   cd <this directory> && gnuplot parameters.gp\n"
      "# parameters.csv: index, name, estimate, standard_error, ci95_percent\n"
      "# (1.96 standard errors in % of the estimate; NaN: not identifiable).\n";
  s += Header("parameters.png", 600);
  s += "set title \"95 % confidence half-width of each parameter, in % of its estimate "
       "(log scale)\"\n";
  s += "set logscale y\nset format y \"%g\"\nset ylabel \"1.96 · standard error / estimate [%]\"\n";
  s += "set xrange [0.3:" + std::to_string(count) + ".7]\nset yrange [*:*]\n";
  s += "set style fill solid 0.5\nset boxwidth 0.6\nset bmargin 6\nset xtics rotate by -20\n";
  s += "unset key\n";
  s += "plot \"parameters.csv\" skip 1 using 1:(($5>0)?$5:NaN):xtic(2) with boxes lc rgb "
       "\"#1f77b4\", \\\n"
       "     \"parameters.csv\" skip 1 using 1:(($5>0)?$5:1):6 with labels offset 0,1 "
       "font \",9\"\n";
  return s;
}

}  // namespace

std::vector<std::string> WriteFitPlots(const std::string& dir,
                                       const std::vector<identification::Recording>& recordings,
                                       const identification::FitResult& result,
                                       const identification::FitOptions& options) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create plots directory '" + dir + "': " + ec.message());
  // (key, script, png) of each figure.
  std::vector<std::array<std::string, 3>> figures;

  const identification::StaticMapView map = identification::StaticMap(recordings, result, options);
  if (!map.points.empty()) {
    std::string csv = "velocity_rad_s,mean_torque_nm,torque_std_nm,samples,steady\n";
    for (const identification::SweepPoint& p : map.points) {
      csv += core::Significant(p.velocity_rad_s, 10) + "," +
             core::Significant(p.mean_torque_nm, 10) + "," +
             core::Significant(p.torque_std_nm, 10) + "," + std::to_string(p.samples) + "," +
             (p.steady ? "1" : "0") + "\n";
    }
    WriteFileAtomically(dir + "/static_map.csv", csv);
    std::string curve = "velocity_rad_s,friction_nm\n";
    for (const auto& [v, f] : map.curve)
      curve += core::Significant(v, 10) + "," + core::Significant(f, 10) + "\n";
    WriteFileAtomically(dir + "/static_curve.csv", curve);
    WriteFileAtomically(dir + "/static_map.gp", StaticMapScript(result, map));
    figures.push_back({"static map", "static_map.gp", "static_map.png"});
  }

  if (result.friction.model == core::FrictionModelType::kLuGre) {
    int index = 0;
    for (const identification::Recording& r : recordings) {
      if (identification::ClassifyRecording(r, options.min_plateau_samples) ==
          identification::RecordingKind::kVelocitySweep) {
        continue;
      }
      const identification::RunView run = identification::ReplayRun(r, result, options);
      const std::string stem = "run_" + std::to_string(++index) + "_" + Stem(r.source);
      std::string csv =
          "time_s,measured_position_rad,simulated_position_rad,residual_rad,applied_torque_nm,"
          "simulated_friction_nm\n";
      for (std::size_t k = 0; k < run.time_s.size(); ++k) {
        csv += core::Significant(run.time_s[k], 10) + "," +
               core::Significant(run.measured_position_rad[k], 10) + "," +
               core::Significant(run.simulated_position_rad[k], 10) + "," +
               core::Significant(run.measured_position_rad[k] - run.simulated_position_rad[k], 10) +
               "," + core::Significant(run.applied_torque_nm[k], 10) + "," +
               core::Significant(run.simulated_friction_nm[k], 10) + "\n";
      }
      WriteFileAtomically(dir + "/" + stem + ".csv", csv);
      WriteFileAtomically(dir + "/" + stem + ".gp", RunScript(stem, run));
      figures.push_back({stem, stem + ".gp", stem + ".png"});
    }
  }

  std::string csv = "index,name,estimate,standard_error,ci95_percent,label\n";
  for (std::size_t i = 0; i < result.parameters.size(); ++i) {
    const identification::ParameterEstimate& p = result.parameters[i];
    const double ci = p.identifiable && !p.held() ? 196.0 * p.standard_error / std::abs(p.estimate)
                                                  : std::nan("");
    const std::string label =
        p.held() ? core::Significant(p.estimate, 4) + " (" + p.stage + ")"
        : !p.identifiable
            ? core::Significant(p.estimate, 4) + " (not identifiable)"
            : core::Significant(p.estimate, 4) + " ± " + core::Significant(ci, 4) + " %";
    csv += std::to_string(i + 1) + "," + p.name + "," + core::Significant(p.estimate, 10) + "," +
           (p.identifiable ? core::Significant(p.standard_error, 10) : std::string("NaN")) + "," +
           core::Significant(ci, 10) + ",\"" + label + "\"\n";
  }
  WriteFileAtomically(dir + "/parameters.csv", csv);
  WriteFileAtomically(dir + "/parameters.gp", ParametersScript(result.parameters.size()));
  figures.push_back({"parameters", "parameters.gp", "parameters.png"});

  const std::string gnuplot = FindGnuplot();
  if (gnuplot.empty()) {
    throw std::runtime_error(
        "gnuplot not found (install the Debian package gnuplot-nox): the "
        "plot scripts and data are in " +
        dir + ", but no PNG");
  }
  // One at a time: the jobs share DIR/gnuplot.log.
  GnuplotRunner runner(gnuplot, 1, std::chrono::seconds(120));
  for (const auto& [key, script, png] : figures) runner.Start(key, dir, script, png);
  std::vector<std::string> written;
  std::string problems;
  for (const GnuplotRunner::Outcome& o : runner.WaitAll()) {
    if (o.ok) {
      written.push_back(dir + "/" + o.output);
    } else {
      problems += (problems.empty() ? "" : "; ") + o.key + ": " + o.problem;
    }
  }
  if (!problems.empty()) throw std::runtime_error("plots: " + problems);
  return written;
}

}  // namespace stiction::cli
