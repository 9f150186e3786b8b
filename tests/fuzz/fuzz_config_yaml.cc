// libFuzzer target: arbitrary bytes as a YAML config file, through every
// strict loader of components/core (joint, compensator, friction, scenario).
// Each must either load a valid config or throw core::ConfigError; anything
// else (another exception, a crash, a leak, UB) is a finding.

#include <cstdint>
#include <cstdlib>
#include <exception>
#include <string>

#include "fuzz_input_file.h"
#include "stiction/config/config_files.h"
#include "stiction/core/errors.h"

namespace {

template <typename Load>
void ExpectLoadsOrConfigError(Load load) {
  try {
    load();
  } catch (const stiction::core::ConfigError& e) {
    const std::string message = e.what();
    // One line, as the CLI prints it.
    if (message.empty() || message.find('\n') != std::string::npos) std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static stiction::fuzz::FuzzInputFile file("config.yaml");
  const std::string& path = file.Write(data, size);
  using namespace stiction::core;    // NOLINT: the errors
  using namespace stiction::config;  // NOLINT: the loaders
  ExpectLoadsOrConfigError([&] { (void)LoadJointFile(path); });
  ExpectLoadsOrConfigError([&] { (void)LoadCompensatorFile(path); });
  ExpectLoadsOrConfigError([&] { (void)LoadFrictionFile(path); });
  ExpectLoadsOrConfigError([&] { (void)LoadScenarioFile(path); });
  return 0;
}
