#include "core/hallucination/hallucinator.h"

#include <algorithm>

namespace mirage::hallucination {

Hallucinator::Hallucinator(const HallucinationConfig& config)
    : config_(config), caster_(config.lidar), sampler_(config.lidar, config.sampler) {}

void Hallucinator::MostConstrained(const Plan& plan, HallucinatedScan* out) {
  out->swept.Reset(config_.footprint, plan);
  caster_.Cast(out->swept, &out->exits);
  out->minimal.walls.clear();
  out->minimal.points.clear();
  out->max_range.clear();
}

void Hallucinator::Minimal(const Plan& plan, HallucinatedScan* out) {
  MostConstrained(plan, out);
  out->minimal = BuildMinimalSet(plan, out->swept, config_.footprint.HalfWidth(), config_.minimal);
  out->max_range = out->exits.reentry;  // already capped at range_max
  CastMinimalSet(caster_.fan(), out->minimal, out->max_range.data());
  for (size_t i = 0; i < out->max_range.size(); ++i) {
    out->max_range[i] = std::max(out->max_range[i], out->exits.exit[i]);
  }
}

void Hallucinator::SampleScans(const HallucinatedScan& scan, robot::Twist velocity, int count,
                               common::Rng& rng, float* out) {
  sampler_.SetBounds(scan.exits.exit.data(), scan.max_range.data(), velocity);
  for (int k = 0; k < count; ++k) sampler_.Sample(rng, out + k * config_.lidar.beams);
}

}  // namespace mirage::hallucination
