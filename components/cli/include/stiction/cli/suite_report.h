#pragma once

#include <string>
#include <vector>

#include "stiction/cli/report.h"
#include "stiction/cli/suite_plan.h"

namespace stiction::cli {

// The suite's results and how they are written: suite.md, suite.json and the
// README's Results section.

struct SuiteScenarioResult {
  SuiteScenario plan;
  Report report;
  double wall_s{0.0};
  std::string figure;          // relative to the suite directory; empty: none made
  std::string figure_problem;  // why there is no figure
  /// DDS runs: each lane's trip over the wire in one line (TransportSummary:
  /// cycles, applied, late, missing, rejected, late wake-ups, safe-state
  /// entries), so a report from an overloaded machine says so.
  std::vector<std::string> joint_summaries;
};

struct SuiteResult {
  std::string suite_file;
  double duration_scale{1.0};
  double wall_s{0.0};
  std::vector<SuiteScenarioResult> scenarios;
};

/// suite.md: the lane × scenario tables (peak and RMS error, improvement over
/// pd, peak and RMS torque, max weight norm) and one paragraph per scenario.
std::string SuiteMarkdown(const SuiteResult& result);
/// suite.json: the suite's runs, each with its report.json embedded.
std::string SuiteJson(const SuiteResult& result);
/// The README's Results section body (scripts/update-readme-results.sh).
std::string ReadmeResultsSection(const SuiteResult& result);

/// The scenario × lane table of peak errors with the improvement over pd
/// (what `compare --suite` prints, and the head of suite.md).
std::string PeakErrorPivot(const SuiteResult& result);

}  // namespace stiction::cli
