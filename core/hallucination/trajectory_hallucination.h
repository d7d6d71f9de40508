#ifndef MIRAGE_CORE_HALLUCINATION_TRAJECTORY_HALLUCINATION_H_
#define MIRAGE_CORE_HALLUCINATION_TRAJECTORY_HALLUCINATION_H_

#include <cstdint>
#include <functional>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "core/data/recorded_run.h"
#include "core/hallucination/hallucination_config.h"
#include "core/hallucination/hallucinator.h"

namespace mirage::hallucination {

// A trajectory as a recorded run (record k at t = k * dt) so that it goes through the same
// plan extraction as `mirage hallucinate`. From commands: integrated exactly on the unicycle
// from the origin, n commands giving n + 1 records; each record's velocity and command are the
// command applied from it (the last record repeats the last command).
data::RecordedRun RunFromCommands(const std::vector<robot::Twist>& commands, double dt);

// From poses (any fixed frame), one per dt seconds. 'velocities' (one per pose) are the
// measured velocities; when empty they are estimated by finite differences (record k from
// poses k and k + 1, the last record repeating the one before). The command (the label) of
// each record is its velocity.
data::RecordedRun RunFromPoses(const std::vector<geometry::Pose2>& poses,
                               const std::vector<robot::Twist>& velocities, double dt);

// The record indices that become configurations c_t: of the records with a full plan horizon
// after them (a prefix of the run), all when there are at most 'max_configurations', else
// 'max_configurations' spread evenly from the first to the last. InvalidArgument naming the
// trajectory when no record has a full horizon after it.
absl::StatusOr<std::vector<size_t>> SelectConfigurations(const data::RecordedRun& run,
                                                         const PlanConfig& plan,
                                                         int max_configurations);

// What was hallucinated at one configuration, robot frame at c_t unless said otherwise.
struct ConfigurationHallucination {
  size_t index = 0;            // record index of c_t
  geometry::Pose2 pose;        // c_t in the trajectory's frame
  Plan plan;                   // c_t .. c_{t+H}
  geometry::Vec2 local_goal;   // unit vector
  HallucinatedScan scan;       // exits.exit: LfH scan / HLSD min; max_range: HLSD max
  std::vector<float> samples;  // minimal: samples x beams augmented scans, row-major
};

// Called once per configuration, in order; a non-OK status stops the walk and is returned
// (a server returns Cancelled here when its caller went away).
using ConfigurationVisitor = std::function<absl::Status(const ConfigurationHallucination&)>;

// Hallucinates with config.technique at each of 'indices' of 'run' (as SelectConfigurations
// gives them): the plan as ExtractPlan cuts it, the local goal at local_goal_distance_m, and
// for the minimal technique 'samples' augmented scans drawn from Rng(DeriveSeed(seed, index)),
// the stream BuildSamples uses for that record. 'config' must be valid; samples >= 0.
// Indices without a full horizon are skipped.
absl::Status HallucinateConfigurations(const data::RecordedRun& run,
                                       const std::vector<size_t>& indices,
                                       const HallucinationConfig& config, int samples,
                                       uint64_t seed, const ConfigurationVisitor& visit);

}  // namespace mirage::hallucination

#endif  // MIRAGE_CORE_HALLUCINATION_TRAJECTORY_HALLUCINATION_H_
