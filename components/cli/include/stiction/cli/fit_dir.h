#pragma once

#include <CLI/CLI.hpp>
#include <string>

#include "stiction/config/config_files.h"

namespace stiction::cli {

/// Registers `--fit-dir DIR` on a command that loads a scenario or a
/// compensator file: where the compensators' `fit: NAME` files are looked up
/// (else $STICTION_FIT_DIR, else out/identification under the working
/// directory; see config::FitDirectory).
void AddFitDirOption(CLI::App& cmd, std::string& fit_dir);

/// The loaders' options for the value of --fit-dir (empty: not given).
config::ConfigOptions ConfigOptionsFor(const std::string& fit_dir_option);

/// The fit directory as an absolute path, for the processes a command starts
/// (they may run elsewhere and must find the same fits).
std::string AbsoluteFitDir(const config::ConfigOptions& options);

/// What to run to make the fitted file `error` looked for, in one line:
/// "make it with scripts/identify.sh (...) or stiction excite ... && stiction
/// fit ...; or give --fit-dir DIR (or STICTION_FIT_DIR) where it is".
std::string MissingFitHint(const config::MissingFitError& error);

}  // namespace stiction::cli
