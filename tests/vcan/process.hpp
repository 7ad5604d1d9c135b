#pragma once
// Child processes for the system tests: spawned with extra environment,
// stdout and stderr to files, signalled and reaped.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace brake::test {

class Process {
 public:
  Process(std::vector<std::string> argv, const std::string& output_prefix, std::vector<std::string> env = {})
      : stdout_file_(output_prefix + ".out"), stderr_file_(output_prefix + ".err") {
    std::vector<char*> args;
    for (auto& a : argv) args.push_back(a.data());
    args.push_back(nullptr);
    std::vector<std::string> environment = std::move(env);
    for (char** e = environ; *e; ++e) environment.emplace_back(*e);
    std::vector<char*> envp;
    for (auto& e : environment) envp.push_back(e.data());
    envp.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, stdout_file_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&actions, 2, stderr_file_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int rc = posix_spawnp(&pid_, args[0], &actions, nullptr, args.data(), envp.data());
    posix_spawn_file_actions_destroy(&actions);
    if (rc != 0) throw std::runtime_error("cannot start " + argv[0]);
  }
  ~Process() {
    if (pid_ > 0) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }
  Process(Process&& other) noexcept
      : stdout_file_(std::move(other.stdout_file_)), stderr_file_(std::move(other.stderr_file_)), pid_(other.pid_) {
    other.pid_ = -1;
  }
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;

  pid_t pid() const { return pid_; }
  void signal(int sig) const { kill(pid_, sig); }
  // Exit code (128 + signal when killed); -1 when it did not end within `timeout`.
  int wait(std::chrono::milliseconds timeout = std::chrono::minutes(3)) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < end) {
      int status = 0;
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return -1;
  }
  // Asks it to end as systemd does (SIGTERM) and waits up to 5 s: its exit code, as wait().
  int stop() {
    signal(SIGTERM);
    return wait(std::chrono::seconds(5));
  }
  std::string out() const { return slurp(stdout_file_); }
  std::string err() const { return slurp(stderr_file_); }

 private:
  static std::string slurp(const std::string& file) {
    std::ifstream in(file);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
  std::string stdout_file_, stderr_file_;
  pid_t pid_ = -1;
};

}  // namespace brake::test
