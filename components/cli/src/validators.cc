#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <string>

#include "stiction/cli/subcommand.h"

namespace stiction::cli {

namespace {

// A validator of a finite number that `accept` takes ("" or what is wrong).
CLI::Validator NumberValidator(std::string (*accept)(const std::string& text, double value),
                               const char* name) {
  return CLI::Validator(
      [accept](std::string& text) -> std::string {
        const char* begin = text.c_str();
        char* end = nullptr;
        errno = 0;
        const double value = std::strtod(begin, &end);
        if (text.empty() || end != begin + text.size() || errno == ERANGE ||
            !std::isfinite(value)) {
          return "'" + text + "' is not a number";
        }
        return accept(text, value);
      },
      name);
}

}  // namespace

const CLI::Validator& PositiveNumber() {
  static const CLI::Validator validator = NumberValidator(
      [](const std::string& text, double value) -> std::string {
        return value > 0.0 ? "" : text + " must be > 0";
      },
      "POSITIVE");
  return validator;
}

const CLI::Validator& NonNegativeFiniteNumber() {
  static const CLI::Validator validator = NumberValidator(
      [](const std::string& text, double value) -> std::string {
        return value >= 0.0 ? "" : text + " must be >= 0";
      },
      "NONNEGATIVE");
  return validator;
}

const CLI::Validator& FiniteNumber() {
  static const CLI::Validator validator =
      NumberValidator([](const std::string&, double) -> std::string { return ""; }, "NUMBER");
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
