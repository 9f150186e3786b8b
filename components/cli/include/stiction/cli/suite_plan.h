#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "stiction/cli/transport.h"
#include "stiction/core/scenario.h"

namespace stiction::cli {

// The suite's plan: suite.yaml read and its sweeps expanded into runs, every
// scenario loaded and validated before anything runs (suite.h runs it,
// suite_report.h renders its results).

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
  std::string name;   // also the output subdirectory
  std::string group;  // the suite entry's scenario name (shared by a sweep's runs)
  std::string file;   // the scenario file
  Transport transport{Transport::kInProcess};
  std::string note;
  int drop_data_percent{0};  // DDS: injected DATA loss on UDP
  bool recorder{true};       // DDS: start the recorder (a check of the wire)
  core::ScenarioParams scenario;
  std::vector<SkippedLane> skipped;
  /// In process: lanes tuned by `stiction tune`'s search
  /// (identification::TuneLane) before the run, each run again next to its
  /// shipped lane as "tuned-<lane>" (a lane left out is not tuned).
  std::vector<std::string> tune;
};

/// Reads `scenarios_dir`/suite.yaml (strict: unknown keys, wrong types and
/// missing keys are errors naming file, line and key) and loads and validates
/// every scenario it names before anything runs. A lane whose compensator is
/// `type: model` with a fitted friction file (`fit:` in options.fit_dir, or
/// `friction_file:`) that does not exist is left out of its scenario
/// (SkippedLane); every other error throws core::ConfigError naming the file
/// and the key.
std::vector<SuiteScenario> PlanSuite(const SuiteOptions& options);
/// `scenarios_dir`/suite.yaml.
std::string SuiteFile(const SuiteOptions& options);

}  // namespace stiction::cli
