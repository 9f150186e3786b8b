#include "stiction/dds/realtime_memory.h"

#include <spdlog/fmt/fmt.h>
#include <spdlog/logger.h>
#include <sys/mman.h>
#include <sys/resource.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace stiction::dds {

MemoryLock ParseMemoryLock(const std::string& name) {
  if (name == "off") return MemoryLock::kOff;
  if (name == "start") return MemoryLock::kAtStart;
  if (name == "loop") return MemoryLock::kAtLoop;
  throw std::invalid_argument("--mlock '" + name + "': must be off, start or loop");
}

const char* MemoryLockName(MemoryLock lock) noexcept {
  switch (lock) {
    case MemoryLock::kAtStart:
      return "start";
    case MemoryLock::kAtLoop:
      return "loop";
    case MemoryLock::kOff:
      break;
  }
  return "off";
}

MemoryUse ReadMemoryUse() noexcept {
  MemoryUse m;
  rusage usage{};
  if (getrusage(RUSAGE_SELF, &usage) == 0) {
    m.minor_faults = static_cast<std::uint64_t>(usage.ru_minflt);
    m.major_faults = static_cast<std::uint64_t>(usage.ru_majflt);
  }
  std::FILE* f = std::fopen("/proc/self/status", "r");
  if (f == nullptr) return m;
  char line[256];
  while (std::fgets(line, sizeof(line), f) != nullptr) {
    unsigned long kib = 0;
    if (std::sscanf(line, "VmRSS: %lu kB", &kib) == 1)
      m.rss_mib = static_cast<double>(kib) / 1024.0;
    if (std::sscanf(line, "VmHWM: %lu kB", &kib) == 1)
      m.peak_rss_mib = static_cast<double>(kib) / 1024.0;
    if (std::sscanf(line, "VmLck: %lu kB", &kib) == 1)
      m.locked_mib = static_cast<double>(kib) / 1024.0;
  }
  std::fclose(f);
  return m;
}

bool LockProcessMemory(spdlog::logger& log) {
  if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
    log.info("memory locked (mlockall): {:.1f} MiB", ReadMemoryUse().locked_mib);
    return true;
  }
  const int error = errno;
  rlimit limit{};
  getrlimit(RLIMIT_MEMLOCK, &limit);
  const std::string soft = limit.rlim_cur == RLIM_INFINITY
                               ? "unlimited"
                               : std::to_string(limit.rlim_cur / 1024) + " KiB";
  log.warn(
      "cannot lock memory (mlockall: {}; RLIMIT_MEMLOCK {}, needs CAP_IPC_LOCK or `ulimit -l "
      "unlimited`): running unlocked, page faults may delay cycles (--mlock off silences this)",
      std::strerror(error), soft);
  return false;
}

void PrefaultStack(std::size_t bytes) noexcept {
  if (bytes == 0) return;
  // A VLA would do it in one frame; a fixed-size chunk per call keeps the
  // frame size known to the compiler. volatile: the writes must happen.
  constexpr std::size_t kChunk = 16 * 1024;
  volatile unsigned char chunk[kChunk];
  for (std::size_t i = 0; i < kChunk; i += 4096) chunk[i] = 0;
  if (bytes > kChunk) PrefaultStack(bytes - kChunk);
  chunk[0] = chunk[kChunk - 1];  // keeps the frame alive across the call
}

MemoryUse PrepareLoopMemory(const RealtimeMemoryOptions& options, spdlog::logger& log) {
  if (options.lock == MemoryLock::kAtLoop) LockProcessMemory(log);
  PrefaultStack(options.stack_prefault_bytes);
  return ReadMemoryUse();
}

MemoryUse MemoryUseSince(const MemoryUse& at_loop) noexcept {
  MemoryUse now = ReadMemoryUse();
  now.minor_faults -= std::min(now.minor_faults, at_loop.minor_faults);
  now.major_faults -= std::min(now.major_faults, at_loop.major_faults);
  return now;
}

std::string Describe(const MemoryUse& in_loop) {
  return fmt::format(
      "page faults in the loop: minor {}, major {}; RSS {:.1f} MiB (peak {:.1f}, locked {:.1f})",
      in_loop.minor_faults, in_loop.major_faults, in_loop.rss_mib, in_loop.peak_rss_mib,
      in_loop.locked_mib);
}

}  // namespace stiction::dds
