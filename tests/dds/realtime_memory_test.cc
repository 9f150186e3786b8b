#include "stiction/dds/realtime_memory.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <thread>

namespace stiction::dds {
namespace {

TEST(RealtimeMemory, ParsesEveryLockNameAndRejectsOthersByName) {
  EXPECT_EQ(ParseMemoryLock("off"), MemoryLock::kOff);
  EXPECT_EQ(ParseMemoryLock("start"), MemoryLock::kAtStart);
  EXPECT_EQ(ParseMemoryLock("loop"), MemoryLock::kAtLoop);
  for (MemoryLock lock : {MemoryLock::kOff, MemoryLock::kAtStart, MemoryLock::kAtLoop}) {
    EXPECT_EQ(ParseMemoryLock(MemoryLockName(lock)), lock);
  }
  try {
    ParseMemoryLock("always");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "--mlock 'always': must be off, start or loop");
  }
}

TEST(RealtimeMemory, ReadsThisProcesssMemoryAndFaults) {
  const MemoryUse m = ReadMemoryUse();
  EXPECT_GT(m.rss_mib, 0.0);
  EXPECT_GE(m.peak_rss_mib, m.rss_mib);
  EXPECT_GT(m.minor_faults, 0U);  // the process has at least loaded itself
}

TEST(RealtimeMemory, PrefaultingTheStackFaultsItsPagesInOnce) {
  // A fresh 1 MiB of stack is touched on a thread of its own: the first
  // pass faults pages in, a second pass over the same depth finds them there.
  MemoryUse first;
  MemoryUse second;
  std::thread t([&] {
    const MemoryUse before = ReadMemoryUse();
    PrefaultStack(1024 * 1024);
    first = MemoryUseSince(before);
    const MemoryUse again = ReadMemoryUse();
    PrefaultStack(1024 * 1024);
    second = MemoryUseSince(again);
  });
  t.join();
  EXPECT_GT(first.minor_faults, 0U);  // up to 256 pages of 4 KiB (fewer with huge pages)
  EXPECT_LT(4 * second.minor_faults, first.minor_faults);
}

TEST(RealtimeMemory, DescribesTheLoopsFigures) {
  MemoryUse m;
  m.minor_faults = 3;
  m.major_faults = 1;
  m.rss_mib = 10.0;
  m.peak_rss_mib = 12.5;
  m.locked_mib = 10.0;
  EXPECT_EQ(Describe(m),
            "page faults in the loop: minor 3, major 1; RSS 10.0 MiB (peak 12.5, locked 10.0)");
}

}  // namespace
}  // namespace stiction::dds
