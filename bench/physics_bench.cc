// The MuJoCo Jackal's speed: simulated seconds per second of one core (the real-time factor),
// the scan and the planner left out. The world is BARN-sized: a 30 x 30 grid of 0.15 m cells
// with every third cell a 0.075 m cylinder (189 of them) outside a clearing of 1.5 m radius in
// which the robot drives a circle, plus 120 containment-wall cylinders around it.
// Goal: >= 20x.
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <vector>

#include "core/sim/physics_robot.h"

namespace {

using mirage::geometry::Circle;

std::vector<Circle> BarnSizedWorld() {
  std::vector<Circle> obstacles;
  for (int r = 0; r < 30; ++r) {
    for (int c = 0; c < 30; ++c) {
      const double x = -2.25 + 0.15 * r, y = -2.25 + 0.15 * c;
      if ((r * 30 + c) % 3 == 0 && std::hypot(x, y) > 1.5) obstacles.push_back({{x, y}, 0.075});
    }
  }
  for (int k = 0; k < 120; ++k) {
    const double a = 2.0 * M_PI * k / 120.0;
    obstacles.push_back({{3.0 * std::cos(a), 3.0 * std::sin(a)}, 0.075});
  }
  return obstacles;
}

void BM_PhysicsRealTimeFactor(benchmark::State& state) {
  auto robot =
      *mirage::sim::PhysicsRobot::Create(mirage::sim::JackalConfig{}, BarnSizedWorld(), {}, 1);
  constexpr double kPeriod = 0.05;  // one control period per iteration
  for (auto _ : state) {
    robot->Step({0.3, 1.0}, kPeriod);  // a circle of about 0.4 m radius (with the slip)
    benchmark::DoNotOptimize(robot->pose());
  }
  state.counters["real_time_factor"] = benchmark::Counter(
      kPeriod * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["contacts"] = robot->contact().part.empty() ? 0 : 1;
}
BENCHMARK(BM_PhysicsRealTimeFactor)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
