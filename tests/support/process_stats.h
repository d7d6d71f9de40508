#ifndef MIRAGE_TESTS_SUPPORT_PROCESS_STATS_H_
#define MIRAGE_TESTS_SUPPORT_PROCESS_STATS_H_

// What a test reads of a process from /proc (its child server: the pid, RSS, threads) while a
// load runs, and this process's open-file limit.
#include <dirent.h>
#include <limits.h>
#include <stdlib.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

namespace mirage::testing {

// The pid of this process's child running 'binary' (the server: ServerProcess forks it).
pid_t ChildRunning(const std::string& binary) {
  char resolved[PATH_MAX];
  const std::string wanted = realpath(binary.c_str(), resolved) != nullptr ? resolved : binary;
  DIR* proc = opendir("/proc");
  if (proc == nullptr) return -1;
  pid_t found = -1;
  while (dirent* e = readdir(proc)) {
    const pid_t pid = static_cast<pid_t>(std::atoi(e->d_name));
    if (pid <= 0) continue;
    std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
    std::string line;
    std::getline(stat, line);
    const size_t paren = line.rfind(')');
    if (paren == std::string::npos) continue;
    std::istringstream rest(line.substr(paren + 2));
    char state = 0;
    pid_t ppid = 0;
    rest >> state >> ppid;
    if (ppid != getpid()) continue;
    char exe[4096];
    const ssize_t n =
        readlink(("/proc/" + std::to_string(pid) + "/exe").c_str(), exe, sizeof(exe) - 1);
    if (n > 0 && std::string(exe, static_cast<size_t>(n)) == wanted) found = pid;
  }
  closedir(proc);
  return found;
}

// A number from /proc/PID/status ("VmRSS" in kB, "Threads"); -1 if absent.
int64_t ProcStatus(pid_t pid, const std::string& key) {
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.compare(0, key.size() + 1, key + ":") == 0) {
      return std::strtoll(line.c_str() + key.size() + 1, nullptr, 10);
    }
  }
  return -1;
}

int64_t RssBytes(pid_t pid) { return ProcStatus(pid, "VmRSS") * 1024; }

// The threads of 'pid' that gRPC's synchronous server started (named "grpcpp_sync_ser...",
// and counted against the quota's max_threads); the others are gRPC's event engine and
// timers, and the server's own.
int SyncServerThreads(pid_t pid) {
  const std::string tasks = "/proc/" + std::to_string(pid) + "/task";
  DIR* dir = opendir(tasks.c_str());
  if (dir == nullptr) return -1;
  int n = 0;
  while (dirent* e = readdir(dir)) {
    if (e->d_name[0] == '.') continue;
    std::ifstream comm(tasks + "/" + e->d_name + "/comm");
    std::string name;
    std::getline(comm, name);
    n += name.rfind("grpcpp_sync_ser", 0) == 0 ? 1 : 0;
  }
  closedir(dir);
  return n;
}

// Samples a process's RSS and threads every 10 ms and keeps the largest.
class PeakSampler {
 public:
  explicit PeakSampler(pid_t pid) : pid_(pid), thread_([this] { Run(); }) {}
  ~PeakSampler() { Stop(); }
  void Stop() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
  }
  int64_t peak_rss() const { return peak_rss_.load(); }
  int64_t peak_threads() const { return peak_threads_.load(); }
  int64_t peak_sync_threads() const { return peak_sync_threads_.load(); }

 private:
  void Run() {
    while (!stop_) {
      const int64_t rss = RssBytes(pid_);
      const int64_t threads = ProcStatus(pid_, "Threads");
      const int64_t sync = SyncServerThreads(pid_);
      if (rss > peak_rss_) peak_rss_ = rss;
      if (threads > peak_threads_) peak_threads_ = threads;
      if (sync > peak_sync_threads_) peak_sync_threads_ = sync;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  pid_t pid_;
  std::atomic<bool> stop_{false};
  std::atomic<int64_t> peak_rss_{0};
  std::atomic<int64_t> peak_threads_{0};
  std::atomic<int64_t> peak_sync_threads_{0};
  std::thread thread_;
};

// Raises this process's open-file limit (inherited by the server it starts) towards 'want'; the
// limit it got.
int RaiseFileLimit(int want) {
  rlimit r{};
  if (getrlimit(RLIMIT_NOFILE, &r) != 0) return 0;
  if (r.rlim_cur < static_cast<rlim_t>(want)) {
    r.rlim_cur = std::min<rlim_t>(r.rlim_max, static_cast<rlim_t>(want));
    setrlimit(RLIMIT_NOFILE, &r);
    getrlimit(RLIMIT_NOFILE, &r);
  }
  return static_cast<int>(std::min<rlim_t>(r.rlim_cur, 1 << 30));
}

}  // namespace mirage::testing

#endif  // MIRAGE_TESTS_SUPPORT_PROCESS_STATS_H_
