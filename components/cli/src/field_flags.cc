#include "stiction/cli/field_flags.h"

#include <cctype>

namespace stiction::cli {

namespace {

// A character of a field path: a word character or the dot between names.
bool InFieldName(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_' || c == '.' || c == '-';
}

// The entry of `flags` whose field is the whole word at `message[at...]`.
const FieldFlag* FieldAt(const std::string& message, std::size_t at, const FieldFlags& flags) {
  if (at > 0 && InFieldName(message[at - 1])) return nullptr;
  for (const FieldFlag& entry : flags) {
    if (message.compare(at, entry.field.size(), entry.field) != 0) continue;
    const std::size_t end = at + entry.field.size();
    // A sentence's full stop after the field is not part of it.
    const bool word_ends =
        end == message.size() || !InFieldName(message[end]) ||
        (message[end] == '.' && (end + 1 == message.size() || !InFieldName(message[end + 1])));
    if (word_ends) return &entry;
  }
  return nullptr;
}

}  // namespace

std::string InFlagNames(const std::string& message, const FieldFlags& flags) {
  std::string out;
  out.reserve(message.size());
  for (std::size_t at = 0; at < message.size();) {
    if (const FieldFlag* entry = FieldAt(message, at, flags)) {
      out += entry->flag;
      at += entry->field.size();
    } else {
      out += message[at++];
    }
  }
  return out;
}

}  // namespace stiction::cli
