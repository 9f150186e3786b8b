#include "stiction/config/config_writers.h"

#include "stiction/core/number_text.h"

namespace stiction::config {

// The core names this file uses (config fills core's params structs).
using core::FeedbackParams;

std::string YamlNumber(double value) { return core::Significant(value, 10); }

std::string DoubleQuoted(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') out.push_back('\\');
    out.push_back(c);
  }
  return out + "\"";
}

std::string YamlNumberList(const std::vector<double>& values) {
  std::string out = "[";
  for (std::size_t i = 0; i < values.size(); ++i) {
    out += (i == 0 ? "" : ", ") + YamlNumber(values[i]);
  }
  return out + "]";
}

std::string WriteFeedback(const FeedbackParams& feedback) {
  return "feedback:\n"
         "  lambda_per_s: " +
         YamlNumber(feedback.lambda_per_s) + "\n" +
         "  kv_nm_s_rad: " + YamlNumber(feedback.kv_nm_s_rad) + "\n" +
         "  error_rate_filter_hz: " + YamlNumber(feedback.error_rate_filter_hz) + "\n";
}

}  // namespace stiction::config
