#pragma once

#include <sys/types.h>

#include <chrono>
#include <map>
#include <string>
#include <vector>

namespace stiction::cli {

/// Set in every child's environment to the starting process's pid: the
/// `stiction` binary then asks the kernel to SIGKILL it when that process
/// dies (PR_SET_PDEATHSIG), so not even a SIGKILL of the parent leaves a
/// node behind.
inline constexpr const char* kParentPidVariable = "STICTION_PARENT_PID";

/// Child processes started by one command (the DDS participants of a
/// comparison). Every child is stopped when the group goes out of scope —
/// SIGTERM, then SIGKILL after a grace period — also on error or Ctrl-C —
/// and dies with this process (kParentPidVariable).
class ProcessGroup {
 public:
  ProcessGroup() = default;
  ~ProcessGroup();
  ProcessGroup(const ProcessGroup&) = delete;
  ProcessGroup& operator=(const ProcessGroup&) = delete;

  /// Starts `argv[0]` with `argv`, stdout and stderr to `log_path` (relative
  /// paths are the caller's), in `working_dir` if given. Throws
  /// std::runtime_error naming the program if it cannot start.
  void Start(const std::string& name, const std::vector<std::string>& argv,
             const std::string& log_path, const std::string& working_dir = "");

  struct Exit {
    std::string name;
    std::string log_path;
    int status{0};  // exit code, or 128 + signal
    bool exited{false};
  };

  /// Reaps children that have exited. Returns the ones reaped by this call.
  std::vector<Exit> Poll();
  /// Number of children still running.
  std::size_t running() const;
  /// Reaps (polling every 20 ms) until no child runs or `bound` has passed.
  /// Returns name → status of the children reaped in the wait; running() says
  /// whether any is left.
  std::map<std::string, int> WaitAll(std::chrono::milliseconds bound);
  /// SIGTERM to every running child, SIGKILL to those still there after
  /// `grace`, and reaps them.
  void StopAll(std::chrono::milliseconds grace = std::chrono::milliseconds(2000));
  /// Sends `signal` to one running child by name (fault injection in tests).
  bool Signal(const std::string& name, int signal);
  /// The process id of a running child by name, -1 if there is none (tests
  /// read /proc/<pid>/stat).
  pid_t Pid(const std::string& name) const;

 private:
  struct Child {
    std::string name;
    std::string log_path;
    pid_t pid{-1};
    bool running{false};
  };
  std::vector<Child> children_;
};

/// The running executable's own path (/proc/self/exe).
std::string SelfExecutable();

/// The absolute path of the executable `name` found on $PATH, then in /usr/sbin
/// and /sbin (where `ip` lives; not on every user's PATH); "" if none.
/// ProcessGroup::Start does not search PATH, so callers resolve names here.
std::string FindProgram(const std::string& name);

/// `argv` run inside the network namespace `netns` (`ip netns exec NETNS
/// argv...`; ip execs the command, so the started pid is the program's own).
/// Empty `netns` returns `argv` unchanged. Throws std::runtime_error if there
/// is no `ip` binary.
std::vector<std::string> InNetworkNamespace(const std::string& netns,
                                            std::vector<std::string> argv);

/// The last non-empty line of a log file ("" if none), for error messages.
std::string LastLogLine(const std::string& path);

/// Waits (polling every 20 ms, at most `timeout_s`) until every child of
/// `group` has exited. A child that exits non-zero stops the others and
/// throws std::runtime_error with its name, status and the last line of its
/// log; so does the timeout ("<what> did not finish within ... s").
void WaitForGroupOrThrow(ProcessGroup& group, double timeout_s, const std::string& what);

}  // namespace stiction::cli
