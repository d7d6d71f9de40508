#ifndef MIRAGE_TESTS_SUPPORT_SERVER_PROCESS_H_
#define MIRAGE_TESTS_SUPPORT_SERVER_PROCESS_H_

#include <signal.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

namespace mirage::testing {

// A real `mirage-server` process for end-to-end tests: started on port 0, its port read from
// the "listening on HOST:PORT" line it prints, stopped with SIGTERM (graceful drain).
class ServerProcess {
 public:
  ServerProcess() = default;
  ServerProcess(const ServerProcess&) = delete;
  ServerProcess& operator=(const ServerProcess&) = delete;
  ~ServerProcess() {
    if (pid_ > 0) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
    if (out_ != nullptr) std::fclose(out_);
  }

  // Starts 'binary' with 'args' and '--address 127.0.0.1:0' unless 'args' name an address;
  // false if it exits or prints no port. 'first_line' receives what it printed first.
  bool Start(const std::string& binary, const std::vector<std::string>& args,
             std::string* first_line) {
    int fds[2];
    if (pipe(fds) != 0) return false;
    pid_ = fork();
    if (pid_ == 0) {
      dup2(fds[1], STDOUT_FILENO);
      close(fds[0]);
      close(fds[1]);
      std::vector<std::string> argv_s = {binary};
      if (std::find(args.begin(), args.end(), "--address") == args.end()) {
        argv_s.insert(argv_s.end(), {"--address", "127.0.0.1:0"});
      }
      argv_s.insert(argv_s.end(), args.begin(), args.end());
      std::vector<char*> argv;
      for (std::string& a : argv_s) argv.push_back(a.data());
      argv.push_back(nullptr);
      execv(binary.c_str(), argv.data());
      _exit(127);
    }
    close(fds[1]);
    out_ = fdopen(fds[0], "r");
    char line[512];
    if (std::fgets(line, sizeof(line), out_) == nullptr) return false;
    *first_line = line;
    const std::string s = line;
    const size_t colon = s.rfind(':');
    if (s.find("listening on") == std::string::npos || colon == std::string::npos) return false;
    port_ = std::stoi(s.substr(colon + 1));
    return port_ > 0;
  }

  // SIGTERM, then the exit status (-1 if it did not exit normally).
  int Stop() {
    if (pid_ <= 0) return -1;
    kill(pid_, SIGTERM);
    int status = 0;
    waitpid(pid_, &status, 0);
    pid_ = -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }

  // The next line the server prints on stdout (e.g. the metrics URL after the listening line);
  // empty at end of output.
  std::string ReadLine() {
    char line[512];
    if (out_ == nullptr || std::fgets(line, sizeof(line), out_) == nullptr) return "";
    return line;
  }

  // Starts 'binary' serving 'models_dir' with Prometheus metrics on a free port (a config file
  // written into 'config_dir'); the metrics port, or -1 with 'error' saying what it printed.
  int StartWithMetrics(const std::string& binary, const std::string& models_dir,
                       const std::string& config_dir, std::string* error) {
    const std::string config = config_dir + "/server.textproto";
    std::FILE* f = std::fopen(config.c_str(), "w");
    if (f == nullptr) return -1;
    std::fputs("metrics { address: \"127.0.0.1:0\" }\n", f);
    std::fclose(f);
    if (!Start(binary, {"--config", config, "--models", models_dir}, error)) return -1;
    const std::string line = ReadLine();
    const size_t colon = line.rfind(':');
    if (line.find("metrics on http://127.0.0.1:") == std::string::npos) {
      *error = line;
      return -1;
    }
    return std::stoi(line.substr(colon + 1));
  }

  // Sends 'signal' (e.g. SIGHUP: reload) to the running server.
  void Signal(int signal) const {
    if (pid_ > 0) kill(pid_, signal);
  }

  int port() const { return port_; }
  std::string target() const { return "127.0.0.1:" + std::to_string(port_); }

 private:
  pid_t pid_ = -1;
  FILE* out_ = nullptr;
  int port_ = 0;
};

}  // namespace mirage::testing

#endif  // MIRAGE_TESTS_SUPPORT_SERVER_PROCESS_H_
