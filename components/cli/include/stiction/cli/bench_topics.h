#pragma once

#include <CLI/CLI.hpp>

#include "stiction/cli/subcommand.h"

namespace stiction::cli {

/// Registers `stiction bench topics` (per-lane topics against one keyed topic
/// per kind, issue 15) and its hidden peer `bench topics-peer` on the `bench`
/// subcommand, and appends both to `list`.
void AddBenchTopicsCommands(CLI::App* bench, SubcommandList& list);

}  // namespace stiction::cli
