#include "stiction/cli/fit_dir.h"

#include <filesystem>

namespace stiction::cli {

void AddFitDirOption(CLI::App& cmd, std::string& fit_dir) {
  cmd.add_option("--fit-dir", fit_dir,
                 std::string("where compensators' `fit: NAME` files are (default: $") +
                     config::kFitDirEnvironmentVariable + ", else " + config::kDefaultFitDir +
                     " under the working directory)");
}

config::ConfigOptions ConfigOptionsFor(const std::string& fit_dir_option) {
  config::ConfigOptions options;
  options.fit_dir = config::FitDirectory(fit_dir_option);
  return options;
}

std::string AbsoluteFitDir(const config::ConfigOptions& options) {
  return std::filesystem::absolute(options.fit_dir).lexically_normal().string();
}

std::string MissingFitHint(const config::MissingFitError& error) {
  const std::filesystem::path file(error.fit_file());
  std::string dir = file.parent_path().string();
  if (dir.empty()) dir = ".";
  const std::string name = file.filename().string();
  // The mismatch joints' fits (config/compensators/model_<joint>.yaml) are
  // made on their own joint, never from the nominal joint's experiments.
  for (const char* joint : {"asymmetric", "ripple", "gms", "thermal"}) {
    if (name != std::string("fitted_") + joint + ".yaml") continue;
    return std::string("make it with `bash scripts/identify.sh build inproc ") + dir +
           " mismatch` (excites config/joints/" + joint + ".yaml and fits it); or give --fit-dir " +
           "DIR (or " + config::kFitDirEnvironmentVariable + ") where it is";
  }
  // A static (Stribeck) fit needs the sweep only; LuGre the presliding run too.
  const bool stribeck = name.find("stribeck") != std::string::npos;
  const std::string data = stribeck ? " --data " + dir + "/velocity_sweep.csv --model stribeck"
                                    : " --data " + dir + "/velocity_sweep.csv --data " + dir +
                                          "/presliding.csv --model lugre";
  return std::string("make it with scripts/identify.sh (writes ") + config::kDefaultFitDir +
         "/), or `stiction excite --experiment all --out " + dir + " && stiction fit" + data +
         " --out " + dir + "/" + name + "`; or give --fit-dir DIR (or " +
         config::kFitDirEnvironmentVariable + ") where it is";
}

}  // namespace stiction::cli
