#ifndef MIRAGE_CORE_DATA_SAMPLE_SET_H_
#define MIRAGE_CORE_DATA_SAMPLE_SET_H_

#include <cstdint>
#include <string>
#include <vector>

#include "core/geometry/lidar_spec.h"

namespace mirage::data {

// Which hallucination produced a sample set.
enum class Technique : uint32_t {
  kMostConstrained = 1,  // LfH
  kMinimal = 2,          // HLSD
};

// "most-constrained" or "minimal".
const char* TechniqueName(Technique t);

// Training samples (scan, local goal, current velocity) -> action, stored column-wise.
// Sample i: ranges[i*beams .. (i+1)*beams) metres from the sensor, clipped to lidar.range_max;
// goal[2i..2i+1] unit vector to the local goal in the robot frame; velocity[2i..] the measured
// (v, w) at the sample; action[2i..] the recorded command (v, w); source[i] the record index in
// the run it came from; flipped[i] 1 for a left-right mirrored copy.
struct SampleSet {
  Technique technique = Technique::kMostConstrained;
  std::string provenance;
  geometry::LidarSpec lidar;
  std::vector<float> ranges;
  std::vector<float> goal;
  std::vector<float> velocity;
  std::vector<float> action;
  std::vector<uint32_t> source;
  std::vector<uint8_t> flipped;

  size_t size() const { return source.size(); }
  const float* Scan(size_t i) const { return ranges.data() + i * lidar.beams; }
};

}  // namespace mirage::data

#endif  // MIRAGE_CORE_DATA_SAMPLE_SET_H_
