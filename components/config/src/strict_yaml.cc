#include "stiction/config/strict_yaml.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

#include "stiction/io/input_file.h"

namespace stiction::config {

// The core names this file uses (config fills core's params structs).
using core::ConfigError;
using core::ValidationError;

void YamlFileContext::Fail(int line, const std::string& message) const {
  throw ConfigError(file + ":" + std::to_string(line) + ": " + message);
}

void YamlFileContext::Rethrow(const ValidationError& error) const {
  // Longest known prefix of the failing key gives the best line.
  std::string key = error.key();
  while (!key.empty()) {
    const auto it = line_of_key.find(key);
    if (it != line_of_key.end()) Fail(it->second, error.what());
    const std::size_t cut = key.find_last_of(".[");
    if (cut == std::string::npos) break;
    key.resize(cut);
  }
  throw ConfigError(file + ": " + error.what());
}

int LineOf(const YAML::Node& node) { return node.Mark().line + 1; }

std::string Quote(const YAML::Node& node) {
  if (node.IsScalar()) return "'" + node.Scalar() + "'";
  if (node.IsSequence()) return "a list";
  if (node.IsMap()) return "a map";
  return "null";
}

YAML::Node LoadYaml(const std::string& path) {
  io::RequireRegularFileIfExists(path, "config");
  std::ifstream stream(path);
  if (!stream) {
    throw ConfigError("cannot open config file '" + path + "': " + std::strerror(errno));
  }
  std::stringstream buffer;
  buffer << stream.rdbuf();
  if (stream.bad()) {
    throw ConfigError("cannot read config file '" + path + "': " + std::strerror(errno));
  }
  try {
    YAML::Node root = YAML::Load(buffer.str());
    if (!root || root.IsNull()) throw ConfigError(path + ": the file is empty");
    return root;
  } catch (const YAML::ParserException& e) {
    throw ConfigError(path + ":" + std::to_string(e.mark.line + 1) + ":" +
                      std::to_string(e.mark.column + 1) + ": YAML syntax error: " + e.msg);
  }
}

StrictMap::StrictMap(const YAML::Node& node, YamlFileContext& context, std::string path, int line)
    : node_(node), context_(context), path_(std::move(path)) {
  if (!node_.IsMap()) {
    context_.Fail(line, (path_.empty() ? std::string("the file") : path_) +
                            " must be a map of keys, found " + Quote(node_));
  }
  std::set<std::string> seen;
  for (const auto& entry : node_) {
    const std::string key = entry.first.Scalar();
    if (!seen.insert(key).second) {
      context_.Fail(LineOf(entry.first), "duplicate key " + Key(key));
    }
  }
}

bool StrictMap::Has(const std::string& key) const {
  const YAML::Node& node = node_;
  return static_cast<bool>(node[key]);
}

YAML::Node StrictMap::Take(const std::string& key) {
  taken_.insert(key);
  const YAML::Node& node = node_;
  YAML::Node child = node[key];
  if (child) context_.line_of_key[Key(key)] = LineOf(child);
  return child;
}

namespace {

// Edit distance of two short keys (insertions, deletions, substitutions).
std::size_t EditDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

}  // namespace

YAML::Node StrictMap::Required(const std::string& key) {
  YAML::Node child = Take(key);
  if (child && !child.IsNull()) return child;
  if (!child) {
    // A misspelt key is the likelier mistake: name it rather than the missing one.
    for (const auto& entry : node_) {
      const std::string other = entry.first.Scalar();
      if (taken_.count(other) == 0 && EditDistance(other, key) <= 2) {
        context_.Fail(LineOf(entry.first),
                      "unknown key " + Key(other) + " (did you mean " + key + "?)");
      }
    }
  }
  context_.Fail(LineOf(node_), "missing required key " + Key(key));
}

StrictMap StrictMap::Section(const std::string& key) {
  YAML::Node child = Required(key);
  return StrictMap(child, context_, Key(key), LineOf(child));
}

StrictMap StrictMap::PresentSection(const std::string& key) {
  YAML::Node child = Take(key);
  return StrictMap(child, context_, Key(key), LineOf(child));
}

double StrictMap::Number(const std::string& key) { return ToNumber(key, Required(key)); }

double StrictMap::Number(const std::string& key, double fallback) {
  YAML::Node child = Take(key);
  return child ? ToNumber(key, child) : fallback;
}

std::int64_t StrictMap::Integer(const std::string& key, std::int64_t fallback) {
  YAML::Node child = Take(key);
  if (!child) return fallback;
  const double value = ToNumber(key, child);
  if (std::floor(value) != value || std::abs(value) > 9.0e15) {
    context_.Fail(LineOf(child), Key(key) + " = " + Quote(child) + " must be an integer");
  }
  return static_cast<std::int64_t>(value);
}

bool StrictMap::Bool(const std::string& key, bool fallback) {
  YAML::Node child = Take(key);
  if (!child) return fallback;
  bool value = false;
  if (!child.IsScalar() || !YAML::convert<bool>::decode(child, value)) {
    context_.Fail(LineOf(child), Key(key) + " = " + Quote(child) + " must be true or false");
  }
  return value;
}

std::string StrictMap::String(const std::string& key) { return ToString(key, Required(key)); }

std::string StrictMap::String(const std::string& key, const std::string& fallback) {
  YAML::Node child = Take(key);
  return child ? ToString(key, child) : fallback;
}

std::vector<double> StrictMap::Numbers(const std::string& key) {
  YAML::Node child = Required(key);
  if (!child.IsSequence()) {
    context_.Fail(LineOf(child), Key(key) + " = " + Quote(child) + " must be a list of numbers");
  }
  std::vector<double> values;
  for (std::size_t i = 0; i < child.size(); ++i) {
    values.push_back(ToNumber(key + "[" + std::to_string(i) + "]", child[i]));
  }
  return values;
}

std::vector<double> StrictMap::Matrix(const std::string& key) {
  YAML::Node child = Required(key);
  if (!child.IsSequence()) {
    context_.Fail(LineOf(child), Key(key) + " = " + Quote(child) + " must be a list of lists");
  }
  std::vector<double> values;
  for (std::size_t i = 0; i < child.size(); ++i) {
    const YAML::Node row = child[i];
    const std::string row_key = key + "[" + std::to_string(i) + "]";
    if (!row.IsSequence()) {
      context_.Fail(LineOf(row), Key(row_key) + " = " + Quote(row) +
                                     " must be a list (one value per product node)");
    }
    for (std::size_t j = 0; j < row.size(); ++j) {
      values.push_back(ToNumber(row_key + "[" + std::to_string(j) + "]", row[j]));
    }
  }
  return values;
}

void StrictMap::Finish() const {
  for (const auto& entry : node_) {
    const std::string key = entry.first.Scalar();
    if (taken_.count(key) == 0) {
      context_.Fail(LineOf(entry.first), "unknown key " + Key(key));
    }
  }
}

double StrictMap::ToNumber(const std::string& key, const YAML::Node& child) const {
  double value = 0.0;
  if (!child.IsScalar() || !YAML::convert<double>::decode(child, value)) {
    context_.Fail(LineOf(child), Key(key) + " = " + Quote(child) + " must be a number");
  }
  // A quoted "1.5" (tag "!") or an explicit !!str is a string in YAML:
  // refuse it rather than guess.
  const std::string& tag = child.Tag();
  if (tag != "?" && tag != "tag:yaml.org,2002:float" && tag != "tag:yaml.org,2002:int") {
    context_.Fail(LineOf(child),
                  Key(key) + " = " + Quote(child) + " must be a number, not a quoted string");
  }
  context_.line_of_key[Key(key)] = LineOf(child);
  return value;
}

std::string StrictMap::ToString(const std::string& key, const YAML::Node& child) const {
  if (!child.IsScalar()) {
    context_.Fail(LineOf(child), Key(key) + " = " + Quote(child) + " must be a string");
  }
  return child.Scalar();
}

}  // namespace stiction::config
