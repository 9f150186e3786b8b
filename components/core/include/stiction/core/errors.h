#pragma once

#include <stdexcept>
#include <string>

namespace stiction::core {

/// Bad configuration or data, found before anything starts. The message is one
/// line that names the file (when known), the key, the value and the violated
/// constraint, e.g.
///   "config/joints/nominal.yaml:12: friction.static_nm = 0.5 must be >= friction.coulomb_nm =
///   0.85".
/// Control characters that reached the message from the input (a YAML value
/// or a parser message quoting the file) are written as \xNN, so the message
/// stays one printable line.
class ConfigError : public std::runtime_error {
 public:
  explicit ConfigError(const std::string& message) : std::runtime_error(OneLine(message)) {}

 private:
  static std::string OneLine(const std::string& text) {
    static const char kHex[] = "0123456789abcdef";
    std::string line;
    line.reserve(text.size());
    for (const char c : text) {
      const auto byte = static_cast<unsigned char>(c);
      if (byte < 0x20 || byte == 0x7f) {
        line += "\\x";
        line += kHex[byte >> 4];
        line += kHex[byte & 0xf];
      } else {
        line += c;
      }
    }
    return line;
  }
};

/// A value violates a constraint. `key` is the dotted path of the field that a
/// loader can map back to a file and line.
class ValidationError : public ConfigError {
 public:
  ValidationError(std::string key, const std::string& message)
      : ConfigError(message), key_(std::move(key)) {}
  const std::string& key() const { return key_; }

 private:
  std::string key_;
};

}  // namespace stiction::core
