#pragma once

// The node and identification libraries name their options by field
// ("ros.rate_hz = 2000 must be <= ..."), as a config file's Validate() does;
// the command line names them by flag ("--ros-rate-hz = 2000 ..."). A
// command lists which flag sets which field once, and reports a library's
// core::ValidationError in its flags.

#include <string>
#include <string_view>
#include <vector>

#include "stiction/core/errors.h"

namespace stiction::cli {

/// One option of a library (a dotted field path of its options struct, as
/// core::ValidationError::key() names it) and the flag of a command that sets
/// it.
struct FieldFlag {
  std::string_view field;  // "ros.rate_hz"
  std::string_view flag;   // "--ros-rate-hz"
};

using FieldFlags = std::vector<FieldFlag>;

/// `message` with every field of `flags` that stands in it as a whole word
/// (not part of a longer dotted name or identifier) replaced by its flag.
std::string InFlagNames(const std::string& message, const FieldFlags& flags);

/// Runs `f()`. A core::ValidationError whose key() is a field of `flags`
/// leaves as a core::ConfigError with its message InFlagNames(); any other
/// exception leaves as it came.
template <typename F>
decltype(auto) WithFlagNames(const FieldFlags& flags, F&& f) {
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
