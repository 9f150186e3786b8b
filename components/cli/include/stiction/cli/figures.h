#pragma once

#include <chrono>
#include <cstddef>
#include <string>
#include <vector>

#include "stiction/cli/process_group.h"
#include "stiction/cli/report.h"

namespace stiction::cli {

/// The gnuplot script of a Figure-4-style plot of one report, as the paper's
/// Figure 4: (a) θd and θ of each lane, (b) tracking error θd − θ, (c)
/// commanded torque, (d) L2 norm of the adapted weights (lanes that have
/// them), stacked in one PNG `png_file`. It reads the lane CSVs named in the
/// report, relative to the directory it is run in (the report's directory).
std::string Figure4Script(const Report& report, const std::string& png_file);

/// The gnuplot executable: /usr/bin/gnuplot, else `gnuplot` on PATH; "" if
/// there is none.
std::string FindGnuplot();

/// Runs gnuplot scripts as child processes (a ProcessGroup), at most
/// `max_parallel` at once, each killed after `timeout`. Children still running
/// when the runner is destroyed are stopped.
class GnuplotRunner {
 public:
  GnuplotRunner(std::string gnuplot, std::size_t max_parallel, std::chrono::milliseconds timeout);
  ~GnuplotRunner();
  GnuplotRunner(const GnuplotRunner&) = delete;
  GnuplotRunner& operator=(const GnuplotRunner&) = delete;

  struct Outcome {
    std::string key;     // as given to Start
    std::string output;  // the PNG it was to make
    bool ok{false};
    std::string problem;  // why not ok: exit status, timeout, last line of gnuplot's output
  };

  /// Starts `gnuplot script` in `dir` (waits first while max_parallel run).
  /// Its output goes to dir/gnuplot.log, removed when it succeeds and made
  /// `output` (relative to dir) non-empty.
  void Start(const std::string& key, const std::string& dir, const std::string& script,
             const std::string& output);
  /// Waits for every started job; returns the outcomes of all jobs so far.
  std::vector<Outcome> WaitAll();

 private:
  struct Job {
    std::string key;
    std::string dir;
    std::string output;
    std::chrono::steady_clock::time_point started;
    bool timed_out{false};
  };
  /// Reaps finished jobs (kills timed-out ones); blocks until one finished if
  /// `block`.
  void Reap(bool block);
  Outcome Finish(const Job& job, const ProcessGroup::Exit& exit) const;

  std::string gnuplot_;
  std::size_t max_parallel_;
  std::chrono::milliseconds timeout_;
  ProcessGroup processes_;  // one child per running job, named by its key
  std::vector<Job> running_;
  std::vector<Outcome> done_;
};

}  // namespace stiction::cli
