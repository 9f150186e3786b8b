#include "stiction/cli/suite_plan.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>

#include "stiction/cli/fit_dir.h"
#include "stiction/cli/report.h"
#include "stiction/config/config_files.h"
#include "stiction/config/strict_yaml.h"
#include "stiction/core/errors.h"
#include "stiction/identification/tune.h"

namespace stiction::cli {

namespace {

constexpr const char* kSuiteFile = "suite.yaml";

// ---- suite.yaml, read with the one strict reader ---------------------------------

struct SweepPeriod {
  double period_s{0.0};
  double duration_s{0.0};
};

struct SuiteEntry {
  std::string scenario_file;  // resolved
  Transport transport{Transport::kInProcess};
  std::string note;
  int drop_data_percent{0};  // DDS entries: injected DATA loss (UDP test transport)
  bool recorder{true};       // DDS entries: start the recorder
  bool sweep{false};
  std::vector<double> amplitudes_rad;
  std::vector<SweepPeriod> periods;
  std::vector<std::string> tune;  // lanes to tune before the run (in process, no sweep)
  int tune_line{0};
};

int LineOfKey(config::StrictMap& map, const std::string& key) {
  return map.context().line_of_key[map.Key(key)];
}

double PositiveNumber(config::StrictMap& map, const std::string& key) {
  const double value = map.Number(key);
  if (!std::isfinite(value) || value <= 0.0) {
    map.context().Fail(LineOfKey(map, key),
                       map.Key(key) + " = " + FormatGeneral(value) + " must be finite and > 0");
  }
  return value;
}

// A list under `key` whose items `read` reads (each a StrictMap or a node).
template <typename Read>
void ForEachItem(config::StrictMap& map, const std::string& key, Read read) {
  const YAML::Node list = map.Required(key);
  if (!list.IsSequence() || list.size() == 0) {
    map.context().Fail(config::LineOf(list), map.Key(key) + " must be a non-empty list");
  }
  for (std::size_t i = 0; i < list.size(); ++i) {
    read(list[i], map.Key(key) + "[" + std::to_string(i) + "]");
  }
}

std::vector<SweepPeriod> ReadPeriods(config::StrictMap& sweep) {
  std::vector<SweepPeriod> periods;
  ForEachItem(sweep, "periods", [&](const YAML::Node& node, const std::string& key) {
    config::StrictMap item(node, sweep.context(), key, config::LineOf(node));
    SweepPeriod period;
    period.period_s = PositiveNumber(item, "period_s");
    period.duration_s = PositiveNumber(item, "duration_s");
    item.Finish();
    periods.push_back(period);
  });
  return periods;
}

SuiteEntry ReadEntry(config::StrictMap item, const std::string& file) {
  SuiteEntry entry;
  entry.scenario_file = config::ResolveRelativeTo(file, item.String("scenario"));
  if (item.Has("transport")) {
    const std::string name = item.String("transport");
    const std::optional<Transport> transport = ParseTransport(name);
    if (!transport) {
      item.context().Fail(LineOfKey(item, "transport"), item.Key("transport") + " = " + name +
                                                            " must be one of " + TransportList());
    }
    entry.transport = *transport;
  }
  entry.note = item.String("note", "");
  if (item.Has("drop_data_percent")) {
    const std::int64_t percent = item.Integer("drop_data_percent", 0);
    if (percent < 1 || percent > 100 || !IsDds(entry.transport)) {
      item.context().Fail(
          LineOfKey(item, "drop_data_percent"),
          item.Key("drop_data_percent") + " must be a whole percentage 1..100 on a dds transport");
    }
    entry.drop_data_percent = static_cast<int>(percent);
  }
  if (item.Has("recorder")) {
    entry.recorder = item.Bool("recorder", true);
    if (!IsDds(entry.transport)) {
      item.context().Fail(LineOfKey(item, "recorder"),
                          item.Key("recorder") + " applies to a dds transport only");
    }
  }
  if (item.Has("sweep")) {
    config::StrictMap sweep = item.PresentSection("sweep");
    // A DDS node loads the scenario file itself; it cannot see a sweep's
    // amplitude and period.
    if (IsDds(entry.transport)) {
      item.context().Fail(LineOfKey(item, "transport"), item.Key("sweep") +
                                                            " runs in process only (transport = " +
                                                            TransportName(entry.transport) + ")");
    }
    entry.sweep = true;
    const std::vector<double> amplitudes = sweep.Numbers("amplitudes_rad");
    if (amplitudes.empty()) {
      sweep.context().Fail(LineOfKey(sweep, "amplitudes_rad"),
                           sweep.Key("amplitudes_rad") + " must be a non-empty list");
    }
    for (std::size_t a = 0; a < amplitudes.size(); ++a) {
      const std::string key = "amplitudes_rad[" + std::to_string(a) + "]";
      if (!std::isfinite(amplitudes[a]) || amplitudes[a] <= 0.0) {
        sweep.context().Fail(
            LineOfKey(sweep, key),
            sweep.Key(key) + " = " + FormatGeneral(amplitudes[a]) + " must be finite and > 0");
      }
    }
    entry.amplitudes_rad = amplitudes;
    entry.periods = ReadPeriods(sweep);
    sweep.Finish();
  }
  if (item.Has("tune")) {
    const YAML::Node list = item.Required("tune");
    entry.tune_line = LineOfKey(item, "tune");
    if (!list.IsSequence() || list.size() == 0) {
      item.context().Fail(entry.tune_line, item.Key("tune") + " must be a non-empty list of lanes");
    }
    for (std::size_t i = 0; i < list.size(); ++i) {
      if (!list[i].IsScalar()) {
        item.context().Fail(config::LineOf(list[i]),
                            item.Key("tune") + "[" + std::to_string(i) + "] must be a lane name");
      }
      entry.tune.push_back(list[i].as<std::string>());
    }
    if (IsDds(entry.transport) || entry.sweep) {
      item.context().Fail(entry.tune_line,
                          item.Key("tune") + " applies to an in-process entry without sweep");
    }
  }
  item.Finish();
  return entry;
}

std::vector<SuiteEntry> ReadSuiteFile(const std::string& file) {
  if (!std::filesystem::is_regular_file(file)) {
    throw core::ConfigError("cannot open suite file '" + file + "' (give --scenarios DIR)");
  }
  config::YamlFileContext context{file, {}, {}};
  config::StrictMap root(config::LoadYaml(file), context, "", 1);
  std::vector<SuiteEntry> entries;
  ForEachItem(root, "suite", [&](const YAML::Node& node, const std::string& key) {
    entries.push_back(ReadEntry(config::StrictMap(node, context, key, config::LineOf(node)), file));
  });
  root.Finish();
  return entries;
}

// ---- scenarios whose model lane has no fitted file yet -----------------------------

struct LoadedScenario {
  core::ScenarioParams params;
  std::vector<SkippedLane> skipped;
};

// config::LoadScenarioFile, except that a lane whose fitted friction file does
// not exist yet is left out, with the reason and what to run to make it.
LoadedScenario LoadScenarioSkippingUnfitted(const std::string& path,
                                            const config::ConfigOptions& config) {
  std::vector<config::LeftOutLane> left_out;
  LoadedScenario loaded{config::LoadScenarioFile(path, config, &left_out), {}};
  for (const config::LeftOutLane& lane : left_out) {
    loaded.skipped.push_back(
        {lane.lane, std::string(lane.error.what()) + "; " + MissingFitHint(lane.error)});
  }
  return loaded;
}

void ValidateScaled(const core::ScenarioParams& s, const std::string& file,
                    const std::string& what) {
  try {
    s.Validate();
  } catch (const core::ValidationError& e) {
    throw core::ConfigError(file + ": " + what + ": " + e.what());
  }
  if (s.Cycles() < 10) {
    throw core::ConfigError(file + ": " + what + ": duration_s = " + FormatGeneral(s.duration_s) +
                            " must be at least 10 servo periods (" +
                            FormatGeneral(10.0 * s.servo_period_s) + " s)");
  }
}

// The runs of one sweep entry: every period × amplitude, on every lane.
void ExpandSweep(const SuiteEntry& entry, const LoadedScenario& loaded, const SuiteScenario& base,
                 const std::string& suite_file, const SuiteOptions& options,
                 std::vector<SuiteScenario>& plan) {
  const std::string scale_note = "with --duration-scale " + FormatGeneral(options.duration_scale);
  if (loaded.params.trajectory.type != core::TrajectoryType::kSine) {
    throw core::ConfigError(entry.scenario_file + ": trajectory.type must be sine for the " +
                            "suite's sweep (" + suite_file + ")");
  }
  for (std::size_t i = 0; i < loaded.params.lanes.size(); ++i) {
    if (loaded.params.lanes[i].trajectory.type != core::TrajectoryType::kSine) {
      throw core::ConfigError(entry.scenario_file + ": lanes[" + std::to_string(i) +
                              "].trajectory.type must be sine for the suite's sweep (" +
                              suite_file + ")");
    }
  }
  for (const SweepPeriod& period : entry.periods) {
    for (double amplitude : entry.amplitudes_rad) {
      SuiteScenario run = base;
      run.name = loaded.params.name + "-T" + FormatGeneral(period.period_s) + "s-A" +
                 FormatGeneral(amplitude);
      run.scenario = loaded.params;
      run.scenario.name = run.name;
      run.scenario.description = "θd = " + FormatGeneral(amplitude) + " sin(2πt/" +
                                 FormatGeneral(period.period_s) + ") rad, " +
                                 FormatGeneral(period.duration_s) + " s (speed sweep)";
      run.scenario.trajectory.amplitude_rad = amplitude;
      run.scenario.trajectory.period_s = period.period_s;
      // The sweep's amplitude and period are every lane's; a lane keeps its
      // own phase and offset.
      for (core::LaneSpec& lane : run.scenario.lanes) {
        lane.trajectory.amplitude_rad = amplitude;
        lane.trajectory.period_s = period.period_s;
      }
      run.scenario.duration_s = period.duration_s;
      run.scenario.steady_state_from_s = std::nan("");  // one period
      core::ScaleTimes(run.scenario, options.duration_scale);
      ValidateScaled(run.scenario, suite_file,
                     run.name + " (sweep of " + entry.scenario_file + "), " + scale_note);
      plan.push_back(run);
    }
  }
}

}  // namespace

std::string SuiteFile(const SuiteOptions& options) {
  return options.scenarios_dir + "/" + kSuiteFile;
}

std::vector<SuiteScenario> PlanSuite(const SuiteOptions& options) {
  const std::string suite_file = SuiteFile(options);
  const std::vector<SuiteEntry> entries = ReadSuiteFile(suite_file);
  const config::ConfigOptions config = ConfigOptionsFor(options.fit_dir);
  std::vector<SuiteScenario> plan;
  for (const SuiteEntry& entry : entries) {
    LoadedScenario loaded = LoadScenarioSkippingUnfitted(entry.scenario_file, config);
    SuiteScenario base;
    base.group = loaded.params.name;
    base.file = entry.scenario_file;
    base.transport = entry.transport;
    base.drop_data_percent = entry.drop_data_percent;
    base.recorder = entry.recorder;
    base.note = entry.note;
    base.skipped = loaded.skipped;
    if (entry.sweep) {
      ExpandSweep(entry, loaded, base, suite_file, options, plan);
      continue;
    }
    base.name = loaded.params.name;
    base.scenario = loaded.params;
    core::ScaleTimes(base.scenario, options.duration_scale);
    ValidateScaled(base.scenario, entry.scenario_file,
                   "with --duration-scale " + FormatGeneral(options.duration_scale));
    for (const std::string& lane : entry.tune) {
      const bool left_out = std::any_of(base.skipped.begin(), base.skipped.end(),
                                        [&](const SkippedLane& skip) { return skip.lane == lane; });
      if (left_out) {
        base.skipped.push_back({"tuned-" + lane, "lane '" + lane + "' is left out, so not tuned"});
        continue;
      }
      try {
        identification::CheckTuneRequest(base.scenario, lane, identification::TuneOptions{});
      } catch (const core::ConfigError& e) {
        throw core::ConfigError(suite_file + ":" + std::to_string(entry.tune_line) +
                                ": tune: " + e.what());
      }
      base.tune.push_back(lane);
    }
    plan.push_back(base);
  }
  std::set<std::string> names;
  for (const SuiteScenario& s : plan) {
    if (!names.insert(s.name).second) {
      throw core::ConfigError(suite_file + ": scenario name '" + s.name +
                              "' appears twice (each run needs its own output directory)");
    }
  }
  return plan;
}

}  // namespace stiction::cli
