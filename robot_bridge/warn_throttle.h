#ifndef MIRAGE_ROBOT_BRIDGE_WARN_THROTTLE_H_
#define MIRAGE_ROBOT_BRIDGE_WARN_THROTTLE_H_

#include <cstdint>
#include <mutex>
#include <utility>
#include <vector>

namespace mirage::robot_bridge {

// Warnings of a few kinds (a robot backend's dropped scans, refused goals, ...), each logged at
// most once every 'every_s' seconds, so a sensor that sends garbage at 40 Hz does not flood the
// log; the ones held back are counted and reported with the next. Thread-safe.
class WarnThrottle {
 public:
  explicit WarnThrottle(int kinds, double every_s = 5.0)
      : every_s_(every_s),
        last_(static_cast<size_t>(kinds), -1.0),
        held_back_(static_cast<size_t>(kinds), 0) {}

  // Whether a warning of 'kind' at 'now' (seconds, any monotonic clock) is to be logged; if so
  // *held_back is how many of its kind were not since the last one logged.
  bool Admit(int kind, double now, int64_t* held_back) {
    const size_t k = static_cast<size_t>(kind);
    std::lock_guard<std::mutex> lock(mutex_);
    if (last_[k] >= 0.0 && now - last_[k] < every_s_) {
      ++held_back_[k];
      return false;
    }
    last_[k] = now;
    *held_back = std::exchange(held_back_[k], 0);
    return true;
  }

 private:
  const double every_s_;
  std::mutex mutex_;
  std::vector<double> last_;
  std::vector<int64_t> held_back_;
};

}  // namespace mirage::robot_bridge

#endif  // MIRAGE_ROBOT_BRIDGE_WARN_THROTTLE_H_
