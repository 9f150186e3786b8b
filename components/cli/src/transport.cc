#include "stiction/cli/transport.h"

#include <utility>

namespace stiction::cli {

namespace {

// The one table of names, both ways.
constexpr std::pair<Transport, const char*> kNames[] = {
    {Transport::kInProcess, "inproc"},
    {Transport::kDdsLockstep, "dds-lockstep"},
    {Transport::kDdsRealtime, "dds-realtime"},
};

}  // namespace

const char* TransportName(Transport transport) {
  for (const auto& [value, name] : kNames) {
    if (value == transport) return name;
  }
  return "unknown";
}

std::optional<Transport> ParseTransport(const std::string& name) {
  for (const auto& [value, text] : kNames) {
    if (name == text) return value;
  }
  return std::nullopt;
}

std::vector<std::string> TransportNames() {
  std::vector<std::string> names;
  for (const auto& entry : kNames) names.emplace_back(entry.second);
  return names;
}

std::string TransportList() {
  std::string list;
  for (const auto& entry : kNames) list += (list.empty() ? "" : ", ") + std::string(entry.second);
  return list;
}

}  // namespace stiction::cli
