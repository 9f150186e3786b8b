#pragma once

// Per-cycle timestamps of the loop, for `stiction bench latency`'s breakdown
// of one lockstep round trip. Each node stamps its own side of a cycle
// (SteadyClockNs(): CLOCK_MONOTONIC, one clock for every process of a host,
// so the joint's and the controller's stamps compare); the bench joins the
// two files by sequence number.

#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <string>
#include <vector>

namespace stiction::dds {

/// One node's timestamps, one row per cycle: the sequence number of the
/// state the row is about and a fixed set of stamps [ns]. Rows are kept in
/// memory, reserved for the whole run (Add() never allocates; rows past the
/// capacity are dropped), and written as CSV when the run ends.
class LoopTimingLog {
 public:
  /// An empty log (enabled() false; Add() does nothing).
  LoopTimingLog() = default;
  /// Room for `rows` rows of one stamp per name in `columns`.
  LoopTimingLog(std::vector<std::string> columns, std::size_t rows);

  bool enabled() const noexcept { return !columns_.empty(); }

  /// Appends a row: `sequence`, then one stamp per column, in order (a
  /// shorter list leaves the rest 0). Never allocates, never throws.
  void Add(std::uint64_t sequence, std::initializer_list<std::int64_t> stamps_ns) noexcept;

  std::size_t rows() const noexcept { return sequences_.size(); }

  /// Writes `path` (through PATH.partial and a rename): the header
  /// `sequence,<columns...>` and one line per row. Throws std::runtime_error
  /// naming the path on an I/O error.
  void Write(const std::string& path) const;

 private:
  std::vector<std::string> columns_;
  std::vector<std::uint64_t> sequences_;
  std::vector<std::int64_t> stamps_ns_;  // rows() × columns_.size(), row-major
};

/// The files of a node's --timing DIR: DIR/<lane>.joint_timing.csv and
/// DIR/<lane>.control_timing.csv.
std::string JointTimingCsv(const std::string& dir, const std::string& lane);
std::string ControlTimingCsv(const std::string& dir, const std::string& lane);

}  // namespace stiction::dds
