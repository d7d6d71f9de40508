#ifndef MIRAGE_CORE_HALLUCINATION_HALLUCINATION_CONFIG_H_
#define MIRAGE_CORE_HALLUCINATION_HALLUCINATION_CONFIG_H_

#include <string>

#include "absl/status/status.h"
#include "core/data/sample_set.h"
#include "core/geometry/footprint.h"
#include "core/geometry/lidar_spec.h"
#include "core/hallucination/minimal_set.h"
#include "core/hallucination/plan_window.h"
#include "core/hallucination/range_sampler.h"

namespace mirage::hallucination {

// Everything that turns a recorded run into training samples.
// 'lidar' is the model's input layout; its range_max is the clip range of the scans.
// Every sample_stride-th record with a full horizon becomes a sample; the minimal technique
// draws scans_per_sample augmented scans for it; 'flip' adds a left-right mirrored copy of
// every sample (scan reversed, goal y, velocity w and action w negated).
struct HallucinationConfig {
  data::Technique technique = data::Technique::kMostConstrained;
  geometry::LidarSpec lidar = geometry::LidarSpec::Ust10lx(2.5);
  geometry::Footprint footprint;
  PlanConfig plan;
  MinimalConfig minimal;
  SamplerConfig sampler;
  int sample_stride = 2;
  int scans_per_sample = 4;
  bool flip = true;
  double local_goal_distance_m = 1.5;

  // Every part's own checks, plus: the sensor sits inside the footprint, and flipping needs a
  // LiDAR layout that mirrors across the robot's x axis.
  absl::Status Validate() const;
  // One line naming every setting (stored as provenance in sample files).
  std::string Describe() const;
};

}  // namespace mirage::hallucination

#endif  // MIRAGE_CORE_HALLUCINATION_HALLUCINATION_CONFIG_H_
