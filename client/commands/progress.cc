#include "client/commands/progress.h"

#include <unistd.h>

#include <cstdio>

namespace mirage::client {

Progress::Progress(std::string label)
    : label_(std::move(label)),
      start_(std::chrono::steady_clock::now()),
      last_print_(start_),
      tty_(isatty(STDERR_FILENO) != 0) {}

double Progress::ElapsedSeconds() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void Progress::Update(size_t done, size_t total) {
  const auto now = std::chrono::steady_clock::now();
  const double since = std::chrono::duration<double>(now - last_print_).count();
  if (since < (tty_ ? 0.2 : 5.0) && done < total) return;
  last_print_ = now;
  const double elapsed = ElapsedSeconds();
  const double fraction = total > 0 ? static_cast<double>(done) / static_cast<double>(total) : 1;
  const double eta = fraction > 0 ? elapsed * (1.0 - fraction) / fraction : 0.0;
  std::fprintf(stderr, "%s%s: %zu/%zu (%.0f%%) %.1f s elapsed, ETA %.1f s%s", tty_ ? "\r" : "",
               label_.c_str(), done, total, 100.0 * fraction, elapsed, eta, tty_ ? "" : "\n");
  printed_ = true;
}

void Progress::Finish() {
  if (printed_ && tty_) std::fprintf(stderr, "\n");
  std::fprintf(stderr, "%s: done in %.2f s\n", label_.c_str(), ElapsedSeconds());
}

}  // namespace mirage::client
