#ifndef MIRAGE_CLIENT_COMMANDS_PROGRESS_H_
#define MIRAGE_CLIENT_COMMANDS_PROGRESS_H_

#include <chrono>
#include <cstddef>
#include <string>

namespace mirage::client {

// Prints "label: done/total (pct) elapsed, ETA" on one stderr line, refreshed in place when
// stderr is a terminal and at most every few seconds otherwise.
class Progress {
 public:
  explicit Progress(std::string label);
  void Update(size_t done, size_t total);
  // Ends the line with the total time.
  void Finish();
  double ElapsedSeconds() const;

 private:
  std::string label_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_print_;
  bool tty_;
  bool printed_ = false;
};

}  // namespace mirage::client

#endif  // MIRAGE_CLIENT_COMMANDS_PROGRESS_H_
