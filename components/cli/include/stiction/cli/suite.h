#pragma once

#include <spdlog/logger.h>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "stiction/cli/report.h"
#include "stiction/core/scenario.h"

namespace stiction::cli {

/// `stiction compare --suite`.
struct SuiteOptions {
  std::string scenarios_dir;  // holds suite.yaml and the scenario files it names
  std::string out_dir{"out/suite"};
  double duration_scale{1.0};  // multiplies durations, steady-state start, drift and load times
  bool figures{true};          // run gnuplot (the scripts are written either way)
  std::optional<std::uint32_t> domain_id;  // DDS entries; default: derived from the pid
  double timeout_s{0.0};                   // DDS entries; 0: derived from the duration
  std::string fit_dir;  // --fit-dir; empty: $STICTION_FIT_DIR, else out/identification
};

/// A lane left out of a scenario, and why (a model lane whose fitted friction
/// file has not been made yet: the reason says what to run).
struct SkippedLane {
  std::string lane;
  std::string reason;
};

/// One run of the suite: a scenario, loaded, validated and (for a sweep entry
/// or --duration-scale) modified, with the transport it runs on.
struct SuiteScenario {
  std::string name;       // also the output subdirectory
  std::string group;      // the suite entry's scenario name (shared by a sweep's runs)
  std::string file;       // the scenario file
  std::string transport;  // inproc | dds-lockstep | dds-realtime
  std::string note;
  int drop_data_percent{0};  // DDS: injected DATA loss on UDP
  bool recorder{true};       // DDS: start the recorder (a check of the wire)
  core::ScenarioParams scenario;
  std::vector<SkippedLane> skipped;
};

/// Reads `scenarios_dir`/suite.yaml (strict: unknown keys, wrong types and
/// missing keys are errors naming file, line and key) and loads and validates
/// every scenario it names before anything runs. A lane whose compensator is
/// `type: model` with a fitted friction file (`fit:` in options.fit_dir, or
/// `friction_file:`) that does not exist is left out of its scenario
/// (SkippedLane); every other error throws core::ConfigError naming the file
/// and the key.
std::vector<SuiteScenario> PlanSuite(const SuiteOptions& options);

struct SuiteScenarioResult {
  SuiteScenario plan;
  Report report;
  double wall_s{0.0};
  std::string figure;          // relative to the suite directory; empty: none made
  std::string figure_problem;  // why there is no figure
  /// DDS runs: each joint process's closing line (cycles, late, missing,
  /// rejected commands), so a report from an overloaded machine says so.
  std::vector<std::string> joint_summaries;
};

struct SuiteResult {
  std::string suite_file;
  double duration_scale{1.0};
  double wall_s{0.0};
  std::vector<SuiteScenarioResult> scenarios;
};

/// Plans (nothing is written if that throws), then runs every scenario into
/// `out_dir`/<name>/ (report.json, report.md, lane CSVs, figure4.gp and, with
/// gnuplot, figure4.png) and writes `out_dir`/suite.md, suite.json and
/// readme_results.md. Logs a progress line per lane: scenario i/N, lane, an
/// estimate of the time left. Throws core::ConfigError for bad configuration,
/// std::runtime_error for I/O or a failed run.
SuiteResult RunSuite(const SuiteOptions& options, spdlog::logger& log);

/// suite.md: the lane × scenario tables (peak and RMS error, improvement over
/// pd, peak and RMS torque, max weight norm) and one paragraph per scenario.
std::string SuiteMarkdown(const SuiteResult& result);
/// suite.json: the suite's runs, each with its report.json embedded.
std::string SuiteJson(const SuiteResult& result);
/// The README's Results section body (scripts/update-readme-results.sh).
std::string ReadmeResultsSection(const SuiteResult& result);

}  // namespace stiction::cli
