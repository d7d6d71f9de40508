#ifndef MIRAGE_TESTS_SUPPORT_CHILD_PROCESS_H_
#define MIRAGE_TESTS_SUPPORT_CHILD_PROCESS_H_

// A program the test runs as a child process (a simulated robot: mirage-ros-sim,
// mirage-ros2-sim), its output to a file, killed if the test process dies or the object goes.

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "gtest/gtest.h"

extern char** environ;

namespace mirage::testing {

class ChildProcess {
 public:
  ChildProcess() = default;
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;
  ~ChildProcess() {
    if (pid_ > 0) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }

  // Runs argv[0] with 'argv', this process's environment with 'env' ("NAME=value") over it,
  // stdout and stderr to 'out_path'.
  void Start(const std::vector<std::string>& argv, const std::vector<std::string>& env,
             const std::string& out_path) {
    out_path_ = out_path;
    // Everything the child needs is built before fork: only exec-safe calls after it.
    std::vector<std::string> env_s;
    for (char** e = environ; *e != nullptr; ++e) {
      const std::string var(*e);
      bool replaced = false;
      for (const std::string& o : env) {
        replaced = replaced || var.compare(0, o.find('=') + 1, o, 0, o.find('=') + 1) == 0;
      }
      if (!replaced) env_s.push_back(var);
    }
    env_s.insert(env_s.end(), env.begin(), env.end());
    std::vector<std::string> argv_s = argv;
    std::vector<char*> args, envp;
    for (std::string& a : argv_s) args.push_back(a.data());
    args.push_back(nullptr);
    for (std::string& e : env_s) envp.push_back(e.data());
    envp.push_back(nullptr);
    const pid_t parent = getpid();
    pid_ = fork();
    if (pid_ == 0) {
      prctl(PR_SET_PDEATHSIG, SIGKILL);
      if (getppid() != parent) _exit(127);
      const int fd = open(out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (fd >= 0) {
        dup2(fd, STDOUT_FILENO);
        dup2(fd, STDERR_FILENO);
      }
      execve(args[0], args.data(), envp.data());
      _exit(127);
    }
    ASSERT_GT(pid_, 0);
  }

  // Sends 'sig' to the process while it runs.
  void Signal(int sig) {
    if (pid_ > 0) kill(pid_, sig);
  }

  // The exit status once the process has ended (-1 if killed by a signal).
  std::optional<int> Poll() {
    if (exit_code_) return exit_code_;
    int status = 0;
    if (pid_ > 0 && waitpid(pid_, &status, WNOHANG) == pid_) {
      pid_ = -1;
      exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    }
    return exit_code_;
  }

  std::string Output() const {
    std::ifstream in(out_path_);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }

 private:
  pid_t pid_ = -1;
  std::optional<int> exit_code_;
  std::string out_path_;
};

}  // namespace mirage::testing

#endif  // MIRAGE_TESTS_SUPPORT_CHILD_PROCESS_H_
