#pragma once

#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "stiction/core/scenario.h"
#include "stiction/io/atomic_file.h"

namespace stiction::cli {

/// One lane of a comparison report.
/// How one lane crossed the wire in a DDS run (from its joint process's
/// --stats): DESIGN.md's report.json `lanes[].transport`.
struct LaneTransport {
  std::uint64_t cycles{0};
  std::uint64_t applied{0};
  std::uint64_t late{0};
  std::uint64_t missing{0};
  std::uint64_t rejected{0};
  std::uint64_t late_wakeups{0};  // of the lane's joint process (one loop ticks its lanes)
  std::uint64_t safe_state_entries{0};
  double max_wakeup_lateness_us{0.0};
};

struct LaneReport {
  std::string name;
  std::string compensator;  // "pd", "srwnn", ...
  /// Set for a compensator file written by `stiction tune` (its `tuned:` map):
  /// report.md shows "srwnn, tuned (peak)", report.json a `tuned` object.
  std::optional<core::TunedMark> tuned;
  core::LaneMetrics metrics;
  double improvement_over_pd{0.0};  // PD peak error / this lane's (the pd lane on the same
                                    // joint and trajectory, else the first); NaN without a pd lane
  std::string csv_file;             // relative to the report directory
  bool has_transport{false};        // a DDS run: how the lane crossed the wire
  LaneTransport transport;
};

/// The comparison report; report.json is DESIGN.md's stable format.
struct Report {
  std::string scenario;
  std::string description;
  std::string transport{"inproc"};
  double servo_period_s{0.0};
  double duration_s{0.0};
  double steady_state_from_s{0.0};
  std::uint64_t seed{0};
  int processes{0};  // a DDS run: processes started (recorder included); 0 in process
  std::vector<LaneReport> lanes;
};

/// Fills scenario fields and the improvement ratios from lane results.
Report BuildReport(const core::ScenarioParams& scenario, const std::string& transport,
                   const std::vector<core::LaneResult>& results);

/// The number formats of report.md (and suite.md, so the two agree): errors
/// as 4 significant digits in scientific notation, torques fixed; "—" for NaN.
std::string FormatScientific(double value);
std::string FormatFixed(double value, int digits);
/// Shortest general form, 6 significant digits ("%g"): 0.05, 2, 1e-06. For
/// values named in text (file names, descriptions, gnuplot scripts).
std::string FormatGeneral(double value);
/// One lane's trip over the wire in one line: "LANE: cycles N, applied A, late
/// L, missing M, rejected R, late wake-ups W (max U us), safe-state entries S".
std::string TransportSummary(const LaneReport& lane);

std::string ReportJson(const Report& report);
/// The compensator column of the tables: "srwnn", or "srwnn, tuned (peak)"
/// for a tuned lane (report.md and suite.md alike).
std::string CompensatorColumn(const LaneReport& lane);
/// The Markdown table printed by `stiction compare` (and the body of report.md).
std::string MarkdownTable(const Report& report);
std::string ReportMarkdown(const Report& report);

/// Writes `content` to `path` through a temporary file and a rename, so a
/// reader never sees a half-written file. Throws std::runtime_error naming
/// the path.
void WriteFileAtomically(const std::string& path, const std::string& content);

/// Makes directory `dir` (and its parents) and checks it is writable, before
/// the work whose output goes there starts: a node's --record DIR, fit's
/// --out FILE's directory. Throws core::ConfigError naming `flag` and `dir`.
/// An empty `dir` is the working directory: nothing to do.
void RequireWritableDirectory(const std::string& dir, const std::string& flag);
/// Creates `dir` (and its parents) for a command's output; std::runtime_error
/// "cannot create output directory 'DIR': why" if it cannot.
void CreateOutputDirectory(const std::string& dir);

/// Streams lane samples to CSV (time first, one column per signal, a header
/// row with units). Written to PATH.partial and renamed by Commit().
class LaneCsvWriter {
 public:
  explicit LaneCsvWriter(std::string path);
  void Write(const core::LaneSample& sample);
  /// Flushes, closes and renames into place; throws on an I/O error.
  void Commit();
  static const char* Header();

 private:
  io::AtomicFileWriter file_;
  std::string line_;
};

}  // namespace stiction::cli
