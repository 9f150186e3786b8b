#pragma once

namespace stiction::dds {

/// Fault injection for the nodes' loops (`--inject-stall-ms MS
/// --inject-stall-at-s T`): the loop thread sleeps `duration_s` once, at the
/// first cycle at or after `at_s` of simulated time, as a machine that stalls
/// (a page fault storm, an SMI, a preempted core) would. A run reproduces the
/// stall without outside help; SIGSTOP/SIGCONT from a test is the outside way.
struct StallInjection {
  double duration_s{0.0};  // [s]; 0: none
  double at_s{0.0};        // [s] simulated time
  bool active() const { return duration_s > 0.0; }
};

}  // namespace stiction::dds
