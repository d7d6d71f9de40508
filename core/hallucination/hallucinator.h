#ifndef MIRAGE_CORE_HALLUCINATION_HALLUCINATOR_H_
#define MIRAGE_CORE_HALLUCINATION_HALLUCINATOR_H_

#include <vector>

#include "core/common/rng.h"
#include "core/hallucination/hallucination_config.h"
#include "core/hallucination/minimal_set.h"
#include "core/hallucination/plan_window.h"
#include "core/hallucination/range_sampler.h"
#include "core/hallucination/swept_footprint.h"

namespace mirage::hallucination {

// Everything hallucinated for one plan, robot frame at c_t. Ranges are metres from the sensor,
// one per beam of the configured LiDAR.
struct HallucinatedScan {
  SweptFootprint swept;          // C*_free of the most constrained set
  BeamExits exits;               // exits.exit: the LfH scan and the HLSD min range
  MinimalSet minimal;            // HLSD representative minimal set (minimal technique only)
  std::vector<float> max_range;  // HLSD per-beam max range (minimal technique only)
};

// Hallucinates obstacles for plans, with both techniques. Holds scratch memory and a sampler:
// one instance per thread. The configuration must be valid (HallucinationConfig::Validate).
class Hallucinator {
 public:
  explicit Hallucinator(const HallucinationConfig& config);

  // LfH: swept footprint and per-beam exit ranges.
  void MostConstrained(const Plan& plan, HallucinatedScan* out);
  // HLSD: everything MostConstrained gives, plus the minimal set and the max ranges
  // (max = nearest of the minimal set, re-entry into the swept footprint, range_max).
  void Minimal(const Plan& plan, HallucinatedScan* out);
  // Draws 'count' augmented scans (count * beams values) between the min and max ranges of
  // 'scan' (from Minimal) with the speed-dependent clearance for 'velocity'.
  void SampleScans(const HallucinatedScan& scan, robot::Twist velocity, int count, common::Rng& rng,
                   float* out);

  const HallucinationConfig& config() const { return config_; }
  const RangeSampler& sampler() const { return sampler_; }

 private:
  HallucinationConfig config_;
  SweptFootprintCaster caster_;
  RangeSampler sampler_;
};

}  // namespace mirage::hallucination

#endif  // MIRAGE_CORE_HALLUCINATION_HALLUCINATOR_H_
