#include "stiction/core/validate.h"

#include <cmath>

#include "stiction/core/number_text.h"

namespace stiction::core {

std::string FormatValue(double value) { return Significant(value, 10); }

std::string JoinKey(const std::string& prefix, const std::string& field) {
  return prefix.empty() ? field : prefix + "." + field;
}

void RequireFinite(const std::string& key, double value) {
  if (!std::isfinite(value)) {
    throw ValidationError(key, key + " = " + FormatValue(value) + " must be finite");
  }
}

void RequirePositive(const std::string& key, double value) {
  RequireFinite(key, value);
  if (!(value > 0.0)) {
    throw ValidationError(key, key + " = " + FormatValue(value) + " must be > 0");
  }
}

void RequireNonNegative(const std::string& key, double value) {
  RequireFinite(key, value);
  if (!(value >= 0.0)) {
    throw ValidationError(key, key + " = " + FormatValue(value) + " must be >= 0");
  }
}

void RequireAtLeast(const std::string& key, double value, double bound) {
  RequireFinite(key, value);
  if (!(value >= bound)) {
    throw ValidationError(key,
                          key + " = " + FormatValue(value) + " must be >= " + FormatValue(bound));
  }
}

void RequireAtMost(const std::string& key, double value, double bound) {
  RequireFinite(key, value);
  if (!(value <= bound)) {
    throw ValidationError(key,
                          key + " = " + FormatValue(value) + " must be <= " + FormatValue(bound));
  }
}

void RequireAtLeastField(const std::string& key, double value, const std::string& other_key,
                         double other) {
  RequireFinite(key, value);
  if (!(value >= other)) {
    throw ValidationError(key, key + " = " + FormatValue(value) + " must be >= " + other_key +
                                   " = " + FormatValue(other));
  }
}

}  // namespace stiction::core
