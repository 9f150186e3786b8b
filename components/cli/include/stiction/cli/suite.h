#pragma once

#include <spdlog/logger.h>

#include "stiction/cli/suite_plan.h"
#include "stiction/cli/suite_report.h"

namespace stiction::cli {

/// Plans (nothing is written if that throws), then runs every scenario into
/// `out_dir`/<name>/ (report.json, report.md, lane CSVs, figure4.gp and, with
/// gnuplot, figure4.png) and writes `out_dir`/suite.md, suite.json and
/// readme_results.md. Logs a progress line per lane: scenario i/N, lane, an
/// estimate of the time left. Throws core::ConfigError for bad configuration,
/// std::runtime_error for I/O or a failed run.
SuiteResult RunSuite(const SuiteOptions& options, spdlog::logger& log);

}  // namespace stiction::cli
