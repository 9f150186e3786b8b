#pragma once

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "stiction/core/enum_names.h"
#include "stiction/core/errors.h"
#include "stiction/core/validate.h"

namespace stiction::config {

/// One YAML file being read: its name, where each key was found (so that a
/// ValidationError raised later by a Validate() becomes "FILE:LINE: ..."),
/// and the fit directory that `fit:` names are looked up in.
struct YamlFileContext {
  std::string file;
  std::map<std::string, int> line_of_key;
  std::string fit_dir;

  /// Throws ConfigError "FILE:LINE: message".
  [[noreturn]] void Fail(int line, const std::string& message) const;
  /// Throws `error` as a ConfigError at the line of its key's longest known prefix.
  [[noreturn]] void Rethrow(const core::ValidationError& error) const;
};

/// The 1-based line of a node.
int LineOf(const YAML::Node& node);
/// A node as an error message shows it: 'scalar', a list, a map or null.
std::string Quote(const YAML::Node& node);

/// The whole file as YAML. ConfigError if it is missing, not a regular file,
/// unreadable, empty or not YAML (with line and column).
YAML::Node LoadYaml(const std::string& path);

/// A YAML map read strictly, the one reader of every config file: each key is
/// taken at most once, duplicates are refused at construction, values must
/// have the asked-for type (a quoted "1.5" is not a number), a missing
/// required key is an error, and Finish() rejects any key nobody took. Every
/// error is a ConfigError "FILE:LINE: KEY = VALUE must be ...".
class StrictMap {
 public:
  /// `path`: the key path of this map in the file ("" at the root), `line`
  /// where it starts.
  StrictMap(const YAML::Node& node, YamlFileContext& context, std::string path, int line);

  /// `key` with this map's path: "lanes[0].compensator.feedback".
  std::string Key(const std::string& key) const { return core::JoinKey(path_, key); }
  bool Has(const std::string& key) const;

  /// The value of `key` (an empty node if absent), marked as taken.
  YAML::Node Take(const std::string& key);
  /// The same; an absent or null value is an error.
  YAML::Node Required(const std::string& key);

  /// A nested map that must be present / that is present (check Has first).
  StrictMap Section(const std::string& key);
  StrictMap PresentSection(const std::string& key);

  double Number(const std::string& key);
  double Number(const std::string& key, double fallback);
  std::int64_t Integer(const std::string& key, std::int64_t fallback);
  bool Bool(const std::string& key, bool fallback);
  std::string String(const std::string& key);
  std::string String(const std::string& key, const std::string& fallback);
  std::vector<double> Numbers(const std::string& key);
  /// A list of numbers, or a list of lists flattened row-major (for per-node
  /// arrays written as one row per input).
  std::vector<double> Matrix(const std::string& key);

  /// One of `options` by name; `fallback` (if given) when the key is absent.
  template <typename Enum>
  Enum Choice(const std::string& key, const std::vector<std::pair<const char*, Enum>>& options,
              const Enum* fallback = nullptr) {
    YAML::Node child = fallback ? Take(key) : Required(key);
    if (!child) return *fallback;
    const std::string value = ToString(key, child);
    std::string names;
    for (const auto& option : options) {
      if (value == option.first) return option.second;
      names += names.empty() ? option.first : std::string(", ") + option.first;
    }
    context_.Fail(LineOf(child), Key(key) + " = '" + value + "' must be one of: " + names);
  }

  /// The same from an enum's name table (enum_names.h).
  template <typename Enum, std::size_t N>
  Enum Choice(const std::string& key, const core::EnumName<Enum> (&table)[N],
              const Enum* fallback = nullptr) {
    std::vector<std::pair<const char*, Enum>> options;
    for (const core::EnumName<Enum>& row : table) options.emplace_back(row.name, row.value);
    return Choice(key, options, fallback);
  }

  /// Every key was taken: else "unknown key".
  void Finish() const;

  YamlFileContext& context() { return context_; }
  const std::string& path() const { return path_; }

 private:
  double ToNumber(const std::string& key, const YAML::Node& child) const;
  std::string ToString(const std::string& key, const YAML::Node& child) const;

  YAML::Node node_;
  YamlFileContext& context_;
  std::string path_;
  std::set<std::string> taken_;
};

/// Reads a whole file with `reader` (StrictMap of the root -> T) and, if
/// `validate`, validates it (T::Validate(prefix)); a validation error is
/// reported at the line of its key.
template <typename T, typename Reader>
T ReadYamlFile(const std::string& path, const std::string& fit_dir, Reader reader,
               const std::string& prefix_for_validate = "", bool validate = true) {
  YamlFileContext context{path, {}, fit_dir};
  const YAML::Node root = LoadYaml(path);
  T params = reader(StrictMap(root, context, "", 1));
  if (validate) {
    try {
      params.Validate(prefix_for_validate);
    } catch (const core::ValidationError& e) {
      context.Rethrow(e);
    }
  }
  return params;
}

}  // namespace stiction::config
