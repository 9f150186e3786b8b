#pragma once

#include <optional>
#include <string>
#include <vector>

namespace stiction::cli {

/// How a comparison's lanes reach their joint: in one process, or as Fast DDS
/// participants in separate processes (DESIGN.md "Transports").
enum class Transport {
  kInProcess,    // "inproc": one process, the lanes run one after another
  kDdsLockstep,  // "dds-lockstep": every state answered before the next (byte-identical)
  kDdsRealtime,  // "dds-realtime": a 1 kHz loop that applies what arrived in time
};

/// The name on the command line, in suite.yaml and in report.json.
const char* TransportName(Transport transport);
/// The transport of `name`, or nothing if `name` is none of them.
std::optional<Transport> ParseTransport(const std::string& name);
/// Every name, in declaration order ("inproc", "dds-lockstep", "dds-realtime").
std::vector<std::string> TransportNames();
/// "inproc, dds-lockstep, dds-realtime".
std::string TransportList();
inline bool IsDds(Transport transport) { return transport != Transport::kInProcess; }

}  // namespace stiction::cli
