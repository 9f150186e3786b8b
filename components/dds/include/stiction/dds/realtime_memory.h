#pragma once

// Standard real-time memory practice for the loop processes (joint,
// controller): lock every page of the process in RAM (mlockall) and touch a
// stack reserve on the loop thread, so no cycle waits for a page fault. The
// nodes call PrepareLoopMemory() once, after their endpoints matched and
// before the first cycle; the CLI may lock earlier (MemoryLock::kAtStart,
// before any DDS entity exists).

#include <cstddef>
#include <cstdint>
#include <string>

namespace spdlog {
class logger;
}

namespace stiction::dds {

/// When mlockall(MCL_CURRENT | MCL_FUTURE) is called, if at all.
enum class MemoryLock {
  kOff,
  kAtStart,  // before any DDS entity: every later mapping (Fast DDS's pools,
             // its threads' whole stacks) is locked as it is made
  kAtLoop,   // after the endpoints matched, just before the first cycle
};

/// "off" | "start" | "loop" (what --mlock takes). Throws std::invalid_argument
/// naming the value on anything else.
MemoryLock ParseMemoryLock(const std::string& name);
const char* MemoryLockName(MemoryLock lock) noexcept;

struct RealtimeMemoryOptions {
  MemoryLock lock{MemoryLock::kOff};
  std::size_t stack_prefault_bytes{0};  // touched on the loop thread before the loop [B]
};

/// This process's page faults (every thread, getrusage) and memory
/// (/proc/self/status) at one moment.
struct MemoryUse {
  std::uint64_t minor_faults{0};
  std::uint64_t major_faults{0};
  double rss_mib{0.0};       // VmRSS
  double peak_rss_mib{0.0};  // VmHWM
  double locked_mib{0.0};    // VmLck
};
MemoryUse ReadMemoryUse() noexcept;

/// mlockall(MCL_CURRENT | MCL_FUTURE). On failure (no CAP_IPC_LOCK and
/// RLIMIT_MEMLOCK too small, typically) logs one warning naming the cause and
/// the flag that turns it off, and returns false: the process runs unlocked.
bool LockProcessMemory(spdlog::logger& log);

/// Touches `bytes` of stack below the caller's frame, so the loop thread's
/// stack pages exist before the loop (and, locked, stay). Never throws.
void PrefaultStack(std::size_t bytes) noexcept;

/// What a node calls on its loop thread just before the first cycle: locks
/// memory if options.lock is kAtLoop, touches the stack reserve, and returns
/// the memory use at that moment (ReadMemoryUse() at the end minus it: the
/// loop's own page faults).
MemoryUse PrepareLoopMemory(const RealtimeMemoryOptions& options, spdlog::logger& log);

/// The loop's figures: faults since `at_loop`, memory now.
MemoryUse MemoryUseSince(const MemoryUse& at_loop) noexcept;

/// "page faults in the loop: minor N, major M; RSS X MiB (peak Y, locked Z)".
std::string Describe(const MemoryUse& in_loop);

}  // namespace stiction::dds
