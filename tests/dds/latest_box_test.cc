#include "stiction/dds/latest_box.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <future>
#include <thread>

namespace stiction::dds {
namespace {

struct Pair {
  std::uint64_t a{0};
  std::uint64_t b{0};
};

TEST(LatestBox, EmptyBoxGivesNothing) {
  LatestBox<int> box;
  int out = 42;
  EXPECT_FALSE(box.Get(out));
  EXPECT_FALSE(box.Take(out));
  EXPECT_EQ(out, 42);
  EXPECT_EQ(box.version(), 0u);
}

TEST(LatestBox, GetReturnsNewestAndDoesNotConsume) {
  LatestBox<int> box;
  box.Set(1);
  box.Set(2);
  int out = 0;
  ASSERT_TRUE(box.Get(out));
  EXPECT_EQ(out, 2);
  ASSERT_TRUE(box.Get(out));
  EXPECT_EQ(out, 2);
  EXPECT_EQ(box.version(), 2u);
  ASSERT_TRUE(box.Take(out));  // Get() did not mark it read
  EXPECT_EQ(out, 2);
}

TEST(LatestBox, TakeReturnsOnlyNewerSamples) {
  LatestBox<int> box;
  int out = 0;
  box.Set(7);
  ASSERT_TRUE(box.Take(out));
  EXPECT_EQ(out, 7);
  out = 0;
  EXPECT_FALSE(box.Take(out));
  EXPECT_EQ(out, 0);
  box.Set(8);
  box.Set(9);  // 8 is overwritten: only the newest is kept
  ASSERT_TRUE(box.Take(out));
  EXPECT_EQ(out, 9);
  EXPECT_FALSE(box.Take(out));
  box.Set(9);  // same value, new sample
  EXPECT_TRUE(box.Take(out));
}

TEST(LatestBox, ConcurrentReaderNeverSeesATornSample) {
  LatestBox<Pair> box;
  constexpr std::uint64_t kWrites = 200000;
  std::atomic<bool> done{false};
  std::thread producer([&] {
    for (std::uint64_t i = 1; i <= kWrites; ++i) {
      box.Set(Pair{i, ~i});
    }
    done.store(true);
  });
  std::uint64_t last = 0;
  std::uint64_t torn = 0;
  std::uint64_t backwards = 0;
  Pair out;
  for (;;) {
    const bool finished = done.load();  // read before Take(): no sample is missed
    if (box.Take(out)) {
      torn += (out.b != ~out.a) ? 1 : 0;
      backwards += (out.a <= last) ? 1 : 0;
      last = out.a;
    } else if (finished) {
      break;
    }
  }
  producer.join();
  EXPECT_EQ(torn, 0u);
  EXPECT_EQ(backwards, 0u);
  EXPECT_EQ(last, kWrites);
}

// A value whose copy blocks until released: a Set() of it holds the box's
// lock for as long as the test wants (a listener preempted mid-copy).
struct SlowCopy {
  static std::atomic<bool>* hold;
  static std::atomic<bool>* copying;
  int value{0};
  SlowCopy() = default;
  SlowCopy(const SlowCopy&) = default;
  SlowCopy& operator=(const SlowCopy& other) {
    if (hold != nullptr && hold->load()) {
      copying->store(true);
      while (hold->load()) std::this_thread::sleep_for(std::chrono::microseconds(100));
    }
    value = other.value;
    return *this;
  }
};
std::atomic<bool>* SlowCopy::hold = nullptr;
std::atomic<bool>* SlowCopy::copying = nullptr;

TEST(LatestBox, TakeNeverWaitsForTheListenersLock) {
  LatestBox<SlowCopy> box;
  std::atomic<bool> hold{false};
  std::atomic<bool> copying{false};
  SlowCopy::hold = &hold;
  SlowCopy::copying = &copying;
  SlowCopy first;
  first.value = 1;
  box.Set(first);
  SlowCopy out;
  ASSERT_TRUE(box.Take(out));
  EXPECT_EQ(out.value, 1);

  hold.store(true);
  std::thread listener([&] {
    SlowCopy second;
    second.value = 2;
    box.Set(second);  // blocks inside the copy, holding the lock
  });
  while (!copying.load()) std::this_thread::yield();
  // The loop's Take() returns at once with nothing while the lock is held
  // (bounded: a Take() that waited would only return once hold is released).
  auto take = std::async(std::launch::async, [&] { return box.Take(out); });
  const bool returned = take.wait_for(std::chrono::seconds(2)) == std::future_status::ready;
  hold.store(false);
  ASSERT_TRUE(returned) << "Take() waited for the listener's lock";
  EXPECT_FALSE(take.get());
  EXPECT_EQ(box.contended_takes(), 1u);
  listener.join();
  // Once the listener is done the new sample is there.
  ASSERT_TRUE(box.Take(out));
  EXPECT_EQ(out.value, 2);
  SlowCopy::hold = nullptr;
  SlowCopy::copying = nullptr;
}

}  // namespace
}  // namespace stiction::dds
