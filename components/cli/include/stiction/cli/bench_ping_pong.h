#pragma once

#include <CLI/CLI.hpp>

#include "stiction/cli/subcommand.h"

namespace stiction::cli {

/// Registers the hidden `stiction bench ping-pong-peer` on the `bench`
/// subcommand (one side of the bare Fast DDS ping/pong that `bench latency
/// --reference fastdds` runs) and appends it to `list`.
void AddBenchPingPongPeer(CLI::App* bench, SubcommandList& list);

}  // namespace stiction::cli
