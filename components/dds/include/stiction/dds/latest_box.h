#pragma once

#include <cstdint>
#include <mutex>

namespace stiction::dds {

/// A small thread-safe box holding the newest sample of a topic (the pattern
/// of ros2_control's realtime box): a DDS listener thread `Set()`s each new
/// sample, the control loop copies the newest one out.
///
/// It is a mutex around one T, held only for one copy of T. A seqlock would
/// make the reader lock-free, but a seqlock copies T byte-wise while it may be
/// written, which is only defined for trivially copyable T, and the classes
/// fastddsgen 2.3 generates are not (they declare their copy operations). T's
/// copy must not allocate: true for the fixed-size wire types.
///
/// Versions count Set() calls since construction; version 0 means empty.
/// Get/Take/Set never throw and never allocate (given a non-allocating copy).
template <typename T>
class LatestBox {
 public:
  LatestBox() = default;
  LatestBox(const LatestBox&) = delete;
  LatestBox& operator=(const LatestBox&) = delete;

  /// Replaces the held sample with `value`.
  void Set(const T& value) noexcept {
    std::lock_guard<std::mutex> lock(mutex_);
    value_ = value;
    ++version_;
  }

  /// Copies the newest sample into `out`. Returns false (and leaves `out`
  /// alone) if nothing was ever Set(). Does not affect what Take() returns.
  bool Get(T& out) const noexcept {
    std::lock_guard<std::mutex> lock(mutex_);
    if (version_ == 0) {
      return false;
    }
    out = value_;
    return true;
  }

  /// Copies the newest sample into `out` only if it is newer than the one the
  /// previous successful Take() returned; returns whether it did. Samples Set()
  /// in between are skipped (only the newest is kept). Meant for one consumer,
  /// the control loop: it never waits for the lock. If the listener holds it
  /// (a Set() in progress), Take() returns false at once, as realtime_tools'
  /// RealtimeBuffer does; the sample being Set() is there on the next call
  /// (the listener's GuardCondition wakes the loop's Waiter after Set()).
  bool Take(T& out) noexcept {
    std::unique_lock<std::mutex> lock(mutex_, std::try_to_lock);
    if (!lock.owns_lock()) {
      ++contended_takes_;
      return false;
    }
    if (version_ == taken_version_) {
      return false;
    }
    out = value_;
    taken_version_ = version_;
    return true;
  }

  /// Take() calls that found the lock held by Set() (returned nothing).
  std::uint64_t contended_takes() const noexcept { return contended_takes_; }

  /// Number of Set() calls so far (0: empty).
  std::uint64_t version() const noexcept {
    std::lock_guard<std::mutex> lock(mutex_);
    return version_;
  }

 private:
  mutable std::mutex mutex_;
  T value_{};
  std::uint64_t version_{0};          // Set() count
  std::uint64_t taken_version_{0};    // version_ at the last successful Take()
  std::uint64_t contended_takes_{0};  // consumer's own count (only Take() writes it)
};

}  // namespace stiction::dds
