#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <string>

#include "stiction/cli/subcommand.h"

namespace stiction::cli {

const CLI::Validator& PositiveNumber() {
  static const CLI::Validator validator(
      [](std::string& text) -> std::string {
        const char* begin = text.c_str();
        char* end = nullptr;
        errno = 0;
        const double value = std::strtod(begin, &end);
        if (text.empty() || end != begin + text.size() || errno == ERANGE ||
            !std::isfinite(value)) {
          return "'" + text + "' is not a number";
        }
        if (!(value > 0.0)) return text + " must be > 0";
        return "";
      },
      "POSITIVE");
  return validator;
}

}  // namespace stiction::cli
