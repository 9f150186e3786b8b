#pragma once

#include <string>
#include <vector>

#include "stiction/core/compensator.h"

namespace stiction::config {

/// The section writers of the compensator files, the counterparts of
/// config_readers.h: each writes the keys its reader takes, as YAML text in
/// the shape of config/compensators/*.yaml, so that the file reads back to the
/// same values.

/// A number as the files write it: 10 significant digits ("%.10g"), the
/// precision FormatValue uses in error messages.
std::string YamlNumber(double value);
/// A double-quoted string with `"` and `\` backslash-escaped: a YAML
/// double-quoted scalar, and a gnuplot string the same way.
std::string DoubleQuoted(const std::string& text);
/// "[a, b, c]".
std::string YamlNumberList(const std::vector<double>& values);
/// `feedback:` with lambda_per_s, kv_nm_s_rad, error_rate_filter_hz (two-space
/// indented keys).
std::string WriteFeedback(const core::FeedbackParams& feedback);

}  // namespace stiction::config
