#pragma once

// The node and identification libraries name their options by field
// ("ros.rate_hz = 2000 must be <= ..."), as a config file's Validate() does;
// the command line names them by flag ("--ros-rate-hz = 2000 ..."). A
// command lists which flag sets which field once, and reports a library's
// core::ValidationError in its flags.

#include <cstddef>
#include <string>
#include <string_view>

#include "stiction/core/errors.h"

namespace stiction::cli {

/// One option of a library (a dotted field path of its options struct, as
/// core::ValidationError::key() names it) and the flag of a command that sets
/// it.
struct FieldFlag {
  std::string_view field;  // "ros.rate_hz"
  std::string_view flag;   // "--ros-rate-hz"
};

/// A command's table of FieldFlag: a view of a constexpr array, e.g.
///   constexpr FieldFlag kJointFlags[] = {{"ros.rate_hz", "--ros-rate-hz"}, ...};
///   WithFlagNames(kJointFlags, [&] { return RunJointNode(...); });
class FieldFlags {
 public:
  template <std::size_t N>
  // NOLINTNEXTLINE(google-explicit-constructor): a table is its own view
  constexpr FieldFlags(const FieldFlag (&table)[N]) : begin_(table), end_(table + N) {}
  constexpr const FieldFlag* begin() const { return begin_; }
  constexpr const FieldFlag* end() const { return end_; }

 private:
  const FieldFlag* begin_{nullptr};
  const FieldFlag* end_{nullptr};
};

/// `message` with every field of `flags` that stands in it as a word of its
/// own (after a space or an opening bracket or quote, before a space,
/// punctuation or a closing bracket or quote; never inside a longer name, a
/// flag or a path) replaced by its flag.
std::string InFlagNames(const std::string& message, FieldFlags flags);

/// Runs `f()`. A core::ValidationError whose key() is a field of `flags`
/// leaves as a core::ConfigError with its message InFlagNames(); any other
/// exception leaves as it came.
template <typename F>
decltype(auto) WithFlagNames(FieldFlags flags, F&& f) {
  try {
    return f();
  } catch (const core::ValidationError& e) {
    for (const FieldFlag& entry : flags) {
      if (entry.field == e.key()) throw core::ConfigError(InFlagNames(e.what(), flags));
    }
    throw;
  }
}

}  // namespace stiction::cli
