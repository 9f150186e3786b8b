#pragma once

#include <spdlog/logger.h>

#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>

#include "stiction/dds/lane_topics.h"

namespace stiction::cli {

/// The options every DDS node takes: `--config FILE` (a scenario), `--fit-dir
/// DIR`, `--qos FILE --profile NAME`, `--domain N`, `--lane NAME`,
/// `--topic-suffix S`.
struct NodeCliOptions {
  std::string config_file;
  std::string fit_dir;  // empty: $STICTION_FIT_DIR, else out/identification
  std::string qos_file;
  std::string profile;
  std::uint32_t domain_id{0};
  std::string lane;
  std::string lanes;  // --lanes a,b,c | all (a multi-lane process)
  std::string topic_suffix;
  int drop_data_percent{0};    // fault injection (udp test transport)
  double duration_scale{1.0};  // core::ScaleTimes on the loaded scenario (suite --short)
};

/// Registers the options on `cmd` with the given defaults for the QoS file and
/// profile (`--lane NAME` and `--lanes a,b,c|all` among them).
void AddNodeOptions(CLI::App& cmd, NodeCliOptions& options, const std::string& default_qos,
                    const std::string& default_profile);

/// --rt-priority: SCHED_FIFO `priority` for the calling thread (0: none),
/// before any DDS entity exists so that Fast DDS's threads inherit it.
/// Throws std::runtime_error naming the flag when the kernel refuses.
void ApplyRealtimePriority(int priority, spdlog::logger& log);
/// --cpu: the calling thread (and the threads it creates) on CPU `cpu`
/// (-1: anywhere). Throws core::ConfigError naming the flag.
void ApplyCpu(int cpu, spdlog::logger& log);

/// Where config/ lives for defaults (the source tree's config/ at build time).
std::string DefaultConfigDir();

}  // namespace stiction::cli
