// TSan builds only (preset `tsan`, STICTION_TSAN_CLOCKLOCK_SHIM=ON): GCC 12's
// ThreadSanitizer has no interceptor for pthread_mutex_clocklock, which
// libstdc++'s std::timed_mutex::try_lock_until/try_lock_for call, and Fast DDS
// 2.9 takes most of its locks that way. TSan then sees the unlock but not the
// lock and reports "unlock of an unlocked mutex" inside Fast DDS on every test
// (llvm/llvm-project#62623, google/sanitizers#1620, eProsima/Fast-DDS#3222),
// and it loses the happens-before edges of those locks.
//
// This definition comes before libc's in the symbol lookup order of every
// executable of the TSan build and re-expresses the call as
// pthread_mutex_timedlock, which TSan intercepts: the deadline is converted to
// CLOCK_REALTIME once (a wall-clock step during the wait shifts it; harmless
// for a test build). Nothing else changes.
#include <pthread.h>
#include <time.h>

extern "C" int pthread_mutex_clocklock(pthread_mutex_t* mutex, clockid_t clock,
                                       const struct timespec* deadline) {
  if (clock == CLOCK_REALTIME) return pthread_mutex_timedlock(mutex, deadline);
  timespec now_clock{};
  timespec now_realtime{};
  clock_gettime(clock, &now_clock);
  clock_gettime(CLOCK_REALTIME, &now_realtime);
  constexpr long kNanoPerSecond = 1000000000L;
  long long remaining_ns =
      (static_cast<long long>(deadline->tv_sec) - now_clock.tv_sec) * kNanoPerSecond +
      (deadline->tv_nsec - now_clock.tv_nsec);
  if (remaining_ns < 0) remaining_ns = 0;
  long long target_ns = static_cast<long long>(now_realtime.tv_sec) * kNanoPerSecond +
                        now_realtime.tv_nsec + remaining_ns;
  timespec realtime_deadline{};
  realtime_deadline.tv_sec = static_cast<time_t>(target_ns / kNanoPerSecond);
  realtime_deadline.tv_nsec = static_cast<long>(target_ns % kNanoPerSecond);
  return pthread_mutex_timedlock(mutex, &realtime_deadline);
}
