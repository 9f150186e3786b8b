#pragma once

#include <spdlog/logger.h>

#include <CLI/CLI.hpp>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "stiction/cli/transport.h"

namespace stiction::cli {

/// Exit codes of `stiction` (documented in the README):
constexpr int kExitOk = 0;
constexpr int kExitRuntime = 1;  // run-time failure: I/O, a peer lost, a fit unusable
constexpr int kExitUsage = 2;    // bad command line, configuration or data

/// CLI11 check for options that take a positive number: "'ten' is not a
/// number" / "-20 must be > 0" (CLI11's own PositiveNumber reports a range up
/// to DBL_MAX, printed in full).
const CLI::Validator& PositiveNumber();
/// The same for a finite number >= 0 ("-1 must be >= 0"), and any finite one.
const CLI::Validator& NonNegativeFiniteNumber();
const CLI::Validator& FiniteNumber();

/// CLI11 transform of a --transport option into its enum: one of `allowed`
/// by name (the help lists them), anything else refused with the list.
CLI::Validator TransportOption(const std::vector<Transport>& allowed = {Transport::kInProcess,
                                                                        Transport::kDdsLockstep,
                                                                        Transport::kDdsRealtime});

/// One `stiction <name>` subcommand: its CLI11 app (options bound to state the
/// run function owns) and what runs when it is selected. `run` returns an exit
/// code or throws: core::ConfigError → kExitUsage, anything else → kExitRuntime.
struct Subcommand {
  CLI::App* app{nullptr};
  std::function<int(spdlog::logger&)> run;
};

using SubcommandList = std::vector<Subcommand>;

/// Each Add*Command registers one subcommand on `app` and appends it to `list`.
void AddCompareCommand(CLI::App& app, SubcommandList& list);
void AddJointCommand(CLI::App& app, SubcommandList& list);
void AddControlCommand(CLI::App& app, SubcommandList& list);
void AddRecordCommand(CLI::App& app, SubcommandList& list);
void AddBenchCommand(CLI::App& app, SubcommandList& list);
/// `stiction excite` and `stiction fit` (identify_commands.cc).
void AddExciteCommand(CLI::App& app, SubcommandList& list);
void AddFitCommand(CLI::App& app, SubcommandList& list);
/// `stiction tune` (tune_command.cc).
void AddTuneCommand(CLI::App& app, SubcommandList& list);

}  // namespace stiction::cli
