#include "stiction/cli/suite_report.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

namespace stiction::cli {

namespace {

constexpr const char* kFigureScript = "figure4.gp";
// Where scripts/update-readme-results.sh copies the headline figure.
constexpr const char* kReadmeFigure = "scripts/figures/paper_figure4.png";

// ---- formatting (as report.md) -----------------------------------------------------

std::string Ratio(double value) { return std::isnan(value) ? "—" : FormatFixed(value, 1) + "×"; }

// Scenarios in suite order, grouped into tables: a scenario whose lanes share
// no name with the current table's columns (the arm's j1-pd…, cell16's
// left-j1…) starts a table of its own, so that no table is mostly "—".
struct PivotTable {
  std::vector<const SuiteScenarioResult*> scenarios;
  std::vector<std::string> lanes;  // in order of first appearance
};

bool SharesALane(const PivotTable& table, const LaneReport& lane) {
  return std::find(table.lanes.begin(), table.lanes.end(), lane.name) != table.lanes.end();
}

std::vector<PivotTable> PivotTables(const SuiteResult& result) {
  std::vector<PivotTable> tables;
  for (const SuiteScenarioResult& s : result.scenarios) {
    const bool joins = !tables.empty() && std::any_of(s.report.lanes.begin(), s.report.lanes.end(),
                                                      [&](const LaneReport& l) {
                                                        return SharesALane(tables.back(), l);
                                                      });
    if (!joins) tables.emplace_back();
    PivotTable& table = tables.back();
    table.scenarios.push_back(&s);
    for (const LaneReport& lane : s.report.lanes) {
      if (!SharesALane(table, lane)) table.lanes.push_back(lane.name);
    }
  }
  return tables;
}

std::string PivotTableText(const PivotTable& table) {
  std::string out = "| scenario | transport |";
  std::string rule = "|---|---|";
  for (const std::string& lane : table.lanes) {
    out += " " + lane + " |";
    rule += "---:|";
  }
  out += "\n" + rule + "\n";
  for (const SuiteScenarioResult* s : table.scenarios) {
    out += "| " + s->plan.name + " | " + TransportName(s->plan.transport) + " |";
    for (const std::string& name : table.lanes) {
      const auto it = std::find_if(s->report.lanes.begin(), s->report.lanes.end(),
                                   [&](const LaneReport& l) { return l.name == name; });
      if (it == s->report.lanes.end()) {
        out += " — |";
      } else if (it->compensator == "pd" && !it->tuned) {
        out += " " + FormatScientific(it->metrics.peak_error_rad) + " |";
      } else {
        out += " " + FormatScientific(it->metrics.peak_error_rad) + " (" +
               Ratio(it->improvement_over_pd) + ") |";
      }
    }
    out += "\n";
  }
  return out;
}

}  // namespace

std::string PeakErrorPivot(const SuiteResult& result) {
  std::string out;
  for (const PivotTable& table : PivotTables(result)) {
    out += (out.empty() ? "" : "\n") + PivotTableText(table);
  }
  return out;
}

namespace {

std::string LongTable(const SuiteResult& result) {
  std::string out =
      "| scenario | lane | compensator | peak error [rad] | RMS error [rad] | improvement over "
      "pd | peak torque [N·m] | RMS torque [N·m] | max ‖Ŵ‖ |\n"
      "|---|---|---|---:|---:|---:|---:|---:|---:|\n";
  for (const SuiteScenarioResult& s : result.scenarios) {
    for (const LaneReport& lane : s.report.lanes) {
      const core::LaneMetrics& m = lane.metrics;
      out += "| " + s.plan.name + " | " + lane.name + " | " + CompensatorColumn(lane) + " | " +
             FormatScientific(m.peak_error_rad) + " | " + FormatScientific(m.rms_error_rad) +
             " | " + Ratio(lane.improvement_over_pd) + " | " + FormatFixed(m.peak_torque_nm, 3) +
             " | " + FormatFixed(m.rms_torque_nm, 3) + " | " + FormatFixed(m.max_weight_norm, 3) +
             " |\n";
    }
  }
  return out;
}

std::string SkippedNotes(const SuiteResult& result) {
  std::string out;
  for (const SuiteScenarioResult& s : result.scenarios) {
    for (const SkippedLane& skip : s.plan.skipped) {
      out += "- " + s.plan.name + ": lane `" + skip.lane + "` left out: " + skip.reason + ".\n";
    }
  }
  return out;
}

}  // namespace

std::string SuiteMarkdown(const SuiteResult& result) {
  std::string out = "# stiction comparison suite\n\n";
  out += "Made by `stiction compare --suite` from `" + result.suite_file + "`";
  if (result.duration_scale != 1.0) {
    out += ", every duration scaled by " + FormatGeneral(result.duration_scale) +
           " (--duration-scale: a quick look, not the reference numbers)";
  }
  out += "; " + std::to_string(result.scenarios.size()) + " runs in " +
         FormatFixed(result.wall_s, 1) + " s wall.\n\n";
  out +=
      "Errors are θd − θ on the true joint position over each run's steady-state window (from "
      "one trajectory period on), torques are the commanded torque over the same window, "
      "‖Ŵ‖ is the L2 norm of the adapted SRWNN weights, maximum over the whole run. "
      "Improvement over pd = the pd lane's peak error / the lane's.\n\n";
  out += "## Peak tracking error [rad] (improvement over pd)\n\n" + PeakErrorPivot(result);
  out += "\n## Every lane of every run\n\n" + LongTable(result);
  out += "\n## Runs\n\n";
  for (const SuiteScenarioResult& s : result.scenarios) {
    out += "- **" + s.plan.name + "** (`" + s.plan.file + "`, " + TransportName(s.plan.transport) +
           ", " + FormatGeneral(s.report.duration_s) + " s, window from " +
           FormatGeneral(s.report.steady_state_from_s) + " s, " + FormatFixed(s.wall_s, 2) +
           " s wall): " + s.report.description;
    if (!s.plan.note.empty()) out += " *" + s.plan.note + ".*";
    out += " [report](" + s.plan.name + "/report.md)";
    if (!s.figure.empty()) {
      out += " · [figure](" + s.figure + ")";
    } else {
      out += " · no figure (" + s.figure_problem + ")";
    }
    out += "\n";
    for (const std::string& line : s.joint_summaries) out += "  - `" + line + "`\n";
  }
  const std::string skipped = SkippedNotes(result);
  if (!skipped.empty()) out += "\n## Lanes left out\n\n" + skipped;
  return out;
}

std::string SuiteJson(const SuiteResult& result) {
  nlohmann::json runs = nlohmann::json::array();
  for (const SuiteScenarioResult& s : result.scenarios) {
    nlohmann::json skipped = nlohmann::json::array();
    for (const SkippedLane& skip : s.plan.skipped) {
      skipped.push_back({{"lane", skip.lane}, {"reason", skip.reason}});
    }
    runs.push_back(
        {{"name", s.plan.name},
         {"group", s.plan.group},
         {"file", s.plan.file},
         {"transport", TransportName(s.plan.transport)},
         {"note", s.plan.note},
         {"dir", s.plan.name},
         {"wall_time_s", s.wall_s},
         {"figure", s.figure.empty() ? nlohmann::json(nullptr) : nlohmann::json(s.figure)},
         {"figure_script", s.plan.name + "/" + kFigureScript},
         {"skipped_lanes", skipped},
         {"joint_summaries", s.joint_summaries},
         {"report", nlohmann::json::parse(ReportJson(s.report))}});
  }
  const nlohmann::json root = {{"suite", result.suite_file},
                               {"duration_scale", result.duration_scale},
                               {"wall_time_s", result.wall_s},
                               {"runs", runs}};
  return root.dump(2) + "\n";
}

std::string ReadmeResultsSection(const SuiteResult& result) {
  std::string out = "## Results\n\n";
  out +=
      "Generated from the comparison suite by `bash scripts/update-readme-results.sh`, which "
      "runs\n`build/bin/stiction compare --suite --out out/suite` and copies this section and "
      "the\nheadline figure here (do not edit between the markers by hand). " +
      std::to_string(result.scenarios.size()) + " runs";
  if (result.duration_scale != 1.0) {
    out += " (durations scaled by " + FormatGeneral(result.duration_scale) + ")";
  }
  out += ", " + FormatFixed(result.wall_s, 1) + " s wall on the machine that made them.\n\n";
  if (!result.scenarios.empty() && !result.scenarios.front().figure.empty()) {
    const SuiteScenarioResult& headline = result.scenarios.front();
    out += "![Figure 4 on the " + headline.plan.name +
           " scenario: (a) θd and θ, (b) tracking error, (c) torque, (d) weight norm, per "
           "lane](" +
           std::string(kReadmeFigure) + ")\n\n";
  }
  out +=
      "Peak tracking error [rad] over the steady-state window, with the improvement over the "
      "pd lane\n(full tables: `out/suite/suite.md`; per run `report.md`, `report.json`, the "
      "lane CSVs,\n`figure4.png` and its gnuplot script `figure4.gp` in "
      "`out/suite/<run>/`):\n\n";
  out += PeakErrorPivot(result);
  std::string notes;
  for (const SuiteScenarioResult& s : result.scenarios) {
    if (s.plan.note.empty() && s.joint_summaries.empty()) continue;
    notes += "- " + s.plan.name + ": " + (s.plan.note.empty() ? s.plan.file : s.plan.note) + ".\n";
    for (const std::string& line : s.joint_summaries) notes += "  - `" + line + "`\n";
  }
  notes += SkippedNotes(result);
  if (!notes.empty()) out += "\n" + notes;
  return out;
}

}  // namespace stiction::cli
