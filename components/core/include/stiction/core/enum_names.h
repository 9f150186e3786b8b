#pragma once

#include <cstddef>
#include <optional>
#include <string>

namespace stiction::core {

/// One row of an enum's name table: the one place an enum's names are
/// written, read both ways (NameOf for reports and messages, ParseName and
/// StrictMap::Choice for config files and the command line).
template <typename Enum>
struct EnumName {
  Enum value;
  const char* name;
};

/// The name of `value` in `table`, "unknown" if it has none.
template <typename Enum, std::size_t N>
constexpr const char* NameOf(const EnumName<Enum> (&table)[N], Enum value) {
  for (const EnumName<Enum>& row : table) {
    if (row.value == value) return row.name;
  }
  return "unknown";
}

/// The value named `name` in `table`, or nothing.
template <typename Enum, std::size_t N>
std::optional<Enum> ParseName(const EnumName<Enum> (&table)[N], const std::string& name) {
  for (const EnumName<Enum>& row : table) {
    if (name == row.name) return row.value;
  }
  return std::nullopt;
}

/// "a, b, c": every name of `table`, in its order.
template <typename Enum, std::size_t N>
std::string NameList(const EnumName<Enum> (&table)[N]) {
  std::string list;
  for (const EnumName<Enum>& row : table)
    list += (list.empty() ? "" : ", ") + std::string(row.name);
  return list;
}

}  // namespace stiction::core
