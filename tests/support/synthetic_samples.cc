#include "tests/support/synthetic_samples.h"

#include <cmath>

#include "core/common/rng.h"

namespace mirage::testing {

data::SampleSet KnownFunctionSamples(int n, int beams, uint64_t seed) {
  data::SampleSet s;
  s.technique = data::Technique::kMinimal;
  s.provenance = "run dataset=synthetic";
  s.lidar = geometry::LidarSpec::Ust10lx(2.5);
  s.lidar.beams = beams;
  s.lidar.angle_increment = 2.0 * 2.35619449 / (beams - 1);
  common::Rng rng(seed);
  for (int i = 0; i < n; ++i) {
    for (int b = 0; b < beams; ++b) s.ranges.push_back(static_cast<float>(rng.Uniform(0.2, 2.5)));
    const double a = rng.Uniform(-M_PI, M_PI);
    s.goal.push_back(static_cast<float>(std::cos(a)));
    s.goal.push_back(static_cast<float>(std::sin(a)));
    s.velocity.push_back(static_cast<float>(rng.Uniform(0, 1)));
    s.velocity.push_back(static_cast<float>(rng.Uniform(-1, 1)));
    const float* r = s.ranges.data() + static_cast<size_t>(i) * beams;
    s.action.push_back(0.5f + 0.2f * (r[0] - r[beams - 1]));
    s.action.push_back(static_cast<float>(std::sin(a)) + 0.3f * r[beams / 2]);
    s.source.push_back(static_cast<uint32_t>(i));
    s.flipped.push_back(0);
  }
  return s;
}

}  // namespace mirage::testing
