#ifndef MIRAGE_CORE_DATA_RECORDED_RUN_H_
#define MIRAGE_CORE_DATA_RECORDED_RUN_H_

#include <string>
#include <vector>

#include "core/geometry/pose.h"
#include "core/robot/unicycle.h"

namespace mirage::data {

// One recorded instant of an exploration run, odometry frame.
struct RunRecord {
  double t = 0.0;         // seconds since the start of the run
  geometry::Pose2 pose;   // robot base pose
  robot::Twist velocity;  // measured velocity at t
  robot::Twist command;   // command sent at t (the training label)
};

// A run of obstacle-free exploration: records at a fixed rate, plus provenance.
struct RecordedRun {
  std::string dataset;  // e.g. "d0.4"
  uint64_t seed = 0;
  double rate_hz = 0.0;
  std::string provenance;  // free text: the configuration that produced it
  std::vector<RunRecord> records;
};

}  // namespace mirage::data

#endif  // MIRAGE_CORE_DATA_RECORDED_RUN_H_
