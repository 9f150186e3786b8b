#include "stiction/cli/process_group.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <thread>

extern char** environ;

namespace stiction::cli {

ProcessGroup::~ProcessGroup() { StopAll(); }

void ProcessGroup::Start(const std::string& name, const std::vector<std::string>& argv,
                         const std::string& log_path, const std::string& working_dir) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  // The log is opened before the chdir: its path is the caller's.
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log_path.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (!working_dir.empty()) {
    posix_spawn_file_actions_addchdir_np(&actions, working_dir.c_str());
  }
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  posix_spawn_file_actions_addclose(&actions, STDIN_FILENO);
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  // The environment, with this process's pid as the child's parent.
  const std::string parent = std::string(kParentPidVariable) + "=" + std::to_string(getpid());
  std::vector<char*> env;
  for (char** e = environ; *e != nullptr; ++e) {
    if (std::strncmp(*e, kParentPidVariable, std::strlen(kParentPidVariable)) != 0) {
      env.push_back(*e);
    }
  }
  env.push_back(const_cast<char*>(parent.c_str()));
  env.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, args[0], &actions, nullptr, args.data(), env.data());
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) {
    throw std::runtime_error("cannot start " + name + " (" + argv[0] + "): " + std::strerror(rc));
  }
  children_.push_back({name, log_path, pid, true});
}

std::vector<ProcessGroup::Exit> ProcessGroup::Poll() {
  std::vector<Exit> exits;
  for (Child& c : children_) {
    if (!c.running) continue;
    int status = 0;
    const pid_t r = waitpid(c.pid, &status, WNOHANG);
    if (r != c.pid) continue;
    c.running = false;
    Exit e;
    e.name = c.name;
    e.log_path = c.log_path;
    e.exited = WIFEXITED(status);
    e.status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    exits.push_back(e);
  }
  return exits;
}

std::size_t ProcessGroup::running() const {
  std::size_t n = 0;
  for (const Child& c : children_) n += c.running ? 1 : 0;
  return n;
}

pid_t ProcessGroup::Pid(const std::string& name) const {
  for (const Child& c : children_) {
    if (c.running && c.name == name) return c.pid;
  }
  return -1;
}

bool ProcessGroup::Signal(const std::string& name, int signal) {
  for (Child& c : children_) {
    if (c.running && c.name == name) return kill(c.pid, signal) == 0;
  }
  return false;
}

std::map<std::string, int> ProcessGroup::WaitAll(std::chrono::milliseconds bound) {
  std::map<std::string, int> status;
  const auto deadline = std::chrono::steady_clock::now() + bound;
  while (running() > 0 && std::chrono::steady_clock::now() < deadline) {
    for (const Exit& e : Poll()) status[e.name] = e.status;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  for (const Exit& e : Poll()) status[e.name] = e.status;
  return status;
}

void ProcessGroup::StopAll(std::chrono::milliseconds grace) {
  for (Child& c : children_) {
    if (c.running) kill(c.pid, SIGTERM);
  }
  const auto deadline = std::chrono::steady_clock::now() + grace;
  while (running() > 0 && std::chrono::steady_clock::now() < deadline) {
    Poll();
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  for (Child& c : children_) {
    if (!c.running) continue;
    kill(c.pid, SIGKILL);
    int status = 0;
    waitpid(c.pid, &status, 0);
    c.running = false;
  }
}

std::string SelfExecutable() {
  char buffer[4096];
  const ssize_t n = readlink("/proc/self/exe", buffer, sizeof(buffer) - 1);
  if (n <= 0) throw std::runtime_error("cannot find the stiction executable (/proc/self/exe)");
  buffer[n] = '\0';
  return buffer;
}

std::string FindProgram(const std::string& name) {
  if (name.find('/') != std::string::npos) return access(name.c_str(), X_OK) == 0 ? name : "";
  const char* env = std::getenv("PATH");
  std::string dirs = (env != nullptr ? std::string(env) : std::string()) + ":/usr/sbin:/sbin";
  std::size_t start = 0;
  while (start <= dirs.size()) {
    const std::size_t end = std::min(dirs.find(':', start), dirs.size());
    const std::string dir = dirs.substr(start, end - start);
    if (!dir.empty()) {
      const std::string candidate = dir + "/" + name;
      if (access(candidate.c_str(), X_OK) == 0) return candidate;
    }
    start = end + 1;
  }
  return "";
}

std::vector<std::string> InNetworkNamespace(const std::string& netns,
                                            std::vector<std::string> argv) {
  if (netns.empty()) return argv;
  const std::string ip = FindProgram("ip");
  if (ip.empty()) {
    throw std::runtime_error("cannot run in network namespace '" + netns +
                             "': no `ip` binary (package iproute2)");
  }
  std::vector<std::string> all = {ip, "netns", "exec", netns};
  all.insert(all.end(), argv.begin(), argv.end());
  return all;
}

std::string LastLogLine(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::string last;
  while (std::getline(in, line)) {
    if (!line.empty()) last = line;
  }
  return last;
}

void WaitForGroupOrThrow(ProcessGroup& group, double timeout_s, const std::string& what) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (group.running() > 0) {
    for (const ProcessGroup::Exit& e : group.Poll()) {
      if (e.status != 0) {
        group.StopAll();
        throw std::runtime_error(e.name + " failed (exit " + std::to_string(e.status) +
                                 "): " + LastLogLine(e.log_path));
      }
    }
    if (std::chrono::steady_clock::now() > deadline) {
      group.StopAll();
      throw std::runtime_error(what + " did not finish within " + std::to_string(timeout_s) + " s");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

}  // namespace stiction::cli
