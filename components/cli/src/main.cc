// The `stiction` command: parses the command line and runs the selected
// subcommand. Errors become one line on stderr and a non-zero exit code (see
// subcommand.h and the README): 0 ok, 1 run-time failure, 2 bad input.

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <sys/prctl.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "stiction/cli/fit_dir.h"
#include "stiction/cli/process_group.h"
#include "stiction/cli/subcommand.h"
#include "stiction/config/config_files.h"
#include "stiction/core/errors.h"

namespace {

// A node started by ProcessGroup (compare, the tests) dies with the process
// that started it, even if that one is SIGKILLed: no orphaned real-time loop
// keeps a core busy (see ProcessGroup::Start).
void DieWithParent() {
  const char* parent = std::getenv(stiction::cli::kParentPidVariable);
  if (parent == nullptr) return;
  prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (std::to_string(getppid()) != parent) std::_Exit(1);  // the parent is already gone
}

}  // namespace

int main(int argc, char** argv) {
  using namespace stiction::cli;  // NOLINT: main only
  DieWithParent();
  CLI::App app{"stiction: friction compensators for low-speed servo joints, side by side"};
  app.require_subcommand(1);
  app.footer(
      "Examples:\n"
      "  stiction compare --scenario config/scenarios/paper.yaml --out out/paper\n"
      "  stiction excite --joint config/joints/nominal.yaml --out out/identification\n"
      "  stiction tune --scenario config/scenarios/paper.yaml --lane srwnn --out tuned.yaml\n"
      "  stiction joint --help\n"
      "Exit codes: 0 ok, 1 run-time failure, 2 bad command line, configuration or data.");
  app.fallthrough();  // global options (--log-level) also after the subcommand
  app.set_version_flag("--version", std::string("stiction ") + STICTION_VERSION);
  std::string log_level = "info";
  app.add_option("--log-level", log_level, "trace|debug|info|warn|error|off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}));

  SubcommandList commands;
  AddCompareCommand(app, commands);
  AddJointCommand(app, commands);
  AddControlCommand(app, commands);
  AddRecordCommand(app, commands);
  AddBenchCommand(app, commands);
  AddExciteCommand(app, commands);
  AddFitCommand(app, commands);
  AddTuneCommand(app, commands);

  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {  // --help, --version
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    if (argc > 1 && argv[1][0] != '-' && app.get_subcommands().empty()) {
      std::fprintf(stderr, "stiction: error: unknown subcommand '%s' (see stiction --help)\n",
                   argv[1]);
      return kExitUsage;
    }
    std::fprintf(stderr, "stiction: error: %s (see stiction --help)\n", e.what());
    return kExitUsage;
  }

  auto log = spdlog::stderr_color_mt("stiction");
  log->set_level(spdlog::level::from_str(log_level));
  log->set_pattern("[%H:%M:%S.%e] [%^%l%$] %v");

  try {
    for (const Subcommand& command : commands) {
      if (command.app->parsed()) return command.run(*log);
    }
  } catch (const stiction::config::MissingFitError& e) {
    std::fprintf(stderr, "stiction: error: %s; %s\n", e.what(), MissingFitHint(e).c_str());
    return kExitUsage;
  } catch (const stiction::core::ConfigError& e) {
    std::fprintf(stderr, "stiction: error: %s\n", e.what());
    return kExitUsage;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "stiction: error: %s\n", e.what());
    return kExitRuntime;
  }
  return kExitUsage;
}
