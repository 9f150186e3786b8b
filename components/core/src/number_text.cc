#include "stiction/core/number_text.h"

#include <cstdio>

namespace stiction::core {

namespace {

// `format` (one conversion taking a precision and a double) applied to
// `value`, however long the text.
std::string Print(const char* format, int digits, double value) {
  char buffer[64];
  const int length = std::snprintf(buffer, sizeof(buffer), format, digits, value);
  if (length < 0) return {};
  if (static_cast<std::size_t>(length) < sizeof(buffer)) return buffer;
  std::string text(static_cast<std::size_t>(length) + 1, '\0');
  std::snprintf(text.data(), text.size(), format, digits, value);
  text.pop_back();
  return text;
}

}  // namespace

std::string Significant(double value, int digits) { return Print("%.*g", digits, value); }

std::string Scientific(double value, int digits) { return Print("%.*e", digits, value); }

std::string Fixed(double value, int digits) { return Print("%.*f", digits, value); }

}  // namespace stiction::core
