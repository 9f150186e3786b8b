#include "stiction/cli/field_flags.h"

namespace stiction::cli {

namespace {

// What may stand before a field's name: the start, a space or an opening
// bracket or quote. So "--mode", "ros.mode" and "/tmp/mode/x.csv" hold no
// field "mode".
bool OpensWord(const std::string& text, std::size_t at) {
  if (at == 0) return true;
  const char c = text[at - 1];
  return c == ' ' || c == '(' || c == '[' || c == '"' || c == '\'';
}

// What may stand after it: the end, a space, a separator, a closing bracket
// or quote, or a full stop that ends a sentence.
bool ClosesWord(const std::string& text, std::size_t end) {
  if (end == text.size()) return true;
  const char c = text[end];
  if (c == '.') return end + 1 == text.size() || text[end + 1] == ' ';
  return c == ' ' || c == ':' || c == '=' || c == ',' || c == ';' || c == ')' || c == ']' ||
         c == '"' || c == '\'';
}

// The entry of `flags` whose field is the whole word at `message[at...]`.
const FieldFlag* FieldAt(const std::string& message, std::size_t at, FieldFlags flags) {
  if (!OpensWord(message, at)) return nullptr;
  for (const FieldFlag& entry : flags) {
    if (message.compare(at, entry.field.size(), entry.field) == 0 &&
        ClosesWord(message, at + entry.field.size())) {
      return &entry;
    }
  }
  return nullptr;
}

}  // namespace

std::string InFlagNames(const std::string& message, FieldFlags flags) {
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
