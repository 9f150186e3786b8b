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

CLI::Validator TransportOption(const std::vector<Transport>& allowed) {
  std::string list;
  for (Transport transport : allowed) {
    list += (list.empty() ? "{" : ",") + std::string(TransportName(transport));
  }
  list += "}";
  // The option holds the enum: the name becomes its number for CLI11.
  return CLI::Validator(
      [allowed, list](std::string& text) -> std::string {
        for (Transport transport : allowed) {
          if (text == TransportName(transport)) {
            text = std::to_string(static_cast<int>(transport));
            return "";
          }
        }
        return text + " not in " + list;
      },
      list);
}

}  // namespace stiction::cli
