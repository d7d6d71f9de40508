// Analytic ray casting primitives: rays per second against one shape.
#include <benchmark/benchmark.h>

#include <vector>

#include "core/common/rng.h"
#include "core/geometry/ray_cast.h"

namespace mirage::bench {
namespace {

using geometry::Ray;

std::vector<Ray> RandomRays(int n) {
  common::Rng rng(3);
  std::vector<Ray> rays;
  for (int i = 0; i < n; ++i) {
    const double a = rng.Uniform(-M_PI, M_PI);
    rays.push_back({{rng.Uniform(-1, 1), rng.Uniform(-1, 1)}, {std::cos(a), std::sin(a)}});
  }
  return rays;
}

template <typename Shape>
void CastAll(benchmark::State& state, const Shape& shape) {
  const std::vector<Ray> rays = RandomRays(1024);
  size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(geometry::RayCast(rays[i++ & 1023], shape));
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_RayCircle(benchmark::State& state) { CastAll(state, geometry::Circle{{1.5, 0.3}, 0.2}); }
BENCHMARK(BM_RayCircle);

void BM_RaySegment(benchmark::State& state) {
  CastAll(state, geometry::Segment{{1.0, -1.0}, {1.2, 1.0}});
}
BENCHMARK(BM_RaySegment);

void BM_RayBox(benchmark::State& state) {
  geometry::OrientedBox box;
  box.centre = {1.0, 0.5};
  box.cos_yaw = std::cos(0.4);
  box.sin_yaw = std::sin(0.4);
  box.half_length = 0.254;
  box.half_width = 0.215;
  CastAll(state, box);
}
BENCHMARK(BM_RayBox);

}  // namespace
}  // namespace mirage::bench

BENCHMARK_MAIN();
