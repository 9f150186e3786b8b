#pragma once

// Numbers as text, the one place printf's number formats are spelled: tables,
// reports, error messages and files all print through these, so the same
// value reads the same everywhere. Pure string formatting (the C locale's
// printf conversions), no I/O.

#include <string>

namespace stiction::core {

/// printf "%.*g": `digits` significant digits, fixed or exponent form,
/// whichever is shorter, trailing zeros dropped ("0.85", "1.2e-05").
std::string Significant(double value, int digits);

/// printf "%.*e": one digit, the point, `digits` digits, the exponent
/// ("4.800e-03").
std::string Scientific(double value, int digits);

/// printf "%.*f": `digits` digits after the point ("0.0048").
std::string Fixed(double value, int digits);

}  // namespace stiction::core
