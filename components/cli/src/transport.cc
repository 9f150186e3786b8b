#include "stiction/cli/transport.h"

#include "stiction/core/enum_names.h"

namespace stiction::cli {

namespace {

// The one table of names, both ways.
constexpr core::EnumName<Transport> kNames[] = {
    {Transport::kInProcess, "inproc"},
    {Transport::kDdsLockstep, "dds-lockstep"},
    {Transport::kDdsRealtime, "dds-realtime"},
};

}  // namespace

const char* TransportName(Transport transport) { return core::NameOf(kNames, transport); }

std::optional<Transport> ParseTransport(const std::string& name) {
  return core::ParseName(kNames, name);
}

std::vector<std::string> TransportNames() {
  std::vector<std::string> names;
  for (const auto& row : kNames) names.emplace_back(row.name);
  return names;
}

std::string TransportList() { return core::NameList(kNames); }

}  // namespace stiction::cli
