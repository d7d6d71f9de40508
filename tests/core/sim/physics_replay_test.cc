// The kinematic collision outline against MuJoCo's contacts: physics runs on BARN worlds, each
// replayed by eval::ReplayTrajectory with the whole-Jackal outline (chassis and wheels), must
// reach the same verdict at the same place. A blind controller (straight for the goal, turning
// towards it, never looking) makes most runs end in a contact, so the comparison has many
// collisions to judge, on wheels and on the chassis.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "absl/strings/str_format.h"
#include "core/eval/closed_loop.h"
#include "core/eval/trajectory_replay.h"
#include "core/planning/planner_factory.h"
#include "core/sim/barn_world.h"
#include "core/sim/episode.h"
#include "core/sim/jackal_model.h"
#include "core/sim/physics_model.h"
#include "core/sim/robot_outline.h"
#include "tests/support/barn_dir.h"

namespace mirage::sim {
namespace {

robot::Twist Blind(const Observation& obs) {
  const geometry::Vec2 to_goal = obs.goal - obs.pose.Position();
  const double heading = std::atan2(to_goal.y, to_goal.x);
  const double error = std::remainder(heading - obs.pose.yaw, 2.0 * M_PI);
  return {0.8, std::clamp(2.0 * error, -1.5, 1.5)};
}

TEST(PhysicsReplayTest, TheKinematicOutlineAgreesWithMujocosContacts) {
  const std::string barn = testing::BarnDir();
  EpisodeConfig config;
  config.robot_model = PhysicsModelFactory(JackalConfig{});
  eval::ReplayConfig replay;  // the whole-Jackal outline
  ASSERT_EQ(replay.collision_outline.parts.size(), 5u);
  int collisions = 0, agreed = 0;
  // Every 20th of the 200 worlds (their indices run 0-299 with gaps): ten worlds, easy to hard.
  std::vector<int> indices;
  for (int index = 0; index < 300; ++index) {
    if (std::filesystem::exists(absl::StrFormat("%s/worlds/world_%03d.txt", barn, index))) {
      indices.push_back(index);
    }
  }
  ASSERT_EQ(indices.size(), 200u);
  for (size_t i = 0; i < indices.size(); i += 20) {
    const int index = indices[i];
    absl::StatusOr<BarnWorld> world = LoadBarnWorld(
        absl::StrFormat("%s/worlds/world_%03d.txt", barn, index), barn + "/containment_walls.txt");
    ASSERT_TRUE(world.ok()) << world.status();
    const EpisodeResult run = RunEpisode(*world, config, Blind);
    const eval::ReplayResult r = ReplayTrajectory(*world, run.trajectory, replay);
    SCOPED_TRACE(absl::StrFormat("world %d: physics %s at %.3f s", index,
                                 run.collision ? "collision"
                                 : run.success ? "success"
                                               : "timeout",
                                 run.time));
    if (run.collision) {
      ++collisions;
      // MuJoCo's first contact ends the trajectory; the plan-view outline holds every body's
      // plan projection, so it touches no later, and (its wheels are rectangles where the
      // tyres are round: 4 mm further at a corner; the chassis rocks a few millimetres on its
      // tyres) no more than 0.1 s of travel earlier (8 cm at 0.8 m/s).
      ASSERT_TRUE(r.collision) << "the replay finds no contact where MuJoCo found one";
      const double ahead = run.trajectory.back().t - run.trajectory[r.end_row].t;
      EXPECT_LE(ahead, 0.1);
      if (ahead <= 0.02) ++agreed;
    } else {
      EXPECT_FALSE(r.collision) << "the replay finds a contact MuJoCo did not, at row "
                                << r.end_row;
      EXPECT_EQ(r.success, run.success);
    }
  }
  EXPECT_GE(collisions, 5) << "the blind controller should collide in most worlds";
  // All contacts but at most one are found within 20 ms (four 5 ms sub-steps) of MuJoCo's.
  EXPECT_GE(agreed, collisions - 1) << agreed << " of " << collisions << " within 20 ms";
}

// The outline padded by 'pad' metres on every side of every part.
RobotOutline Padded(RobotOutline outline, double pad) {
  for (OutlinePart& p : outline.parts) {
    p.length += 2.0 * pad;
    p.width += 2.0 * pad;
  }
  return outline;
}

// Where the plan-view outline and MuJoCo part: a planner that keeps no margin (DWA grazes posts
// with a wheel) can touch in MuJoCo while the plan-view outline is still clear by a fraction of
// a millimetre - the chassis pitches and rolls on its tyres, so its bodies' plan projections
// grow a little past their footprints. Three of these DWA runs (world, seed) end in such a
// contact: the replay misses it with the bare outline and finds it with 1 mm of padding,
// within two sub-steps of MuJoCo's; world 1 ends in a contact both find; in worlds 2 and 8 DWA
// gets through, and 1 mm of padding finds no contact MuJoCo did not have.
TEST(PhysicsReplayTest, WheelGrazesTheOutlineMissesAreWithinAMillimetre) {
  const std::string barn = testing::BarnDir();
  eval::ClosedLoopConfig config;  // as `mirage eval --sim physics` runs DWA
  config.episode.robot_model = PhysicsModelFactory(JackalConfig{});
  absl::StatusOr<std::unique_ptr<planning::Planner>> dwa =
      planning::MakeDwaPlanner(planning::PlannerConfig{});
  ASSERT_TRUE(dwa.ok()) << dwa.status();
  eval::ReplayConfig bare, padded;
  padded.collision_outline = Padded(bare.collision_outline, 0.001);
  struct Run {
    int world;
    uint64_t seed;
    bool missed;  // by the bare outline
  };
  int missed = 0;
  for (const Run& run : {Run{23, 1, true}, Run{133, 1, true}, Run{211, 2, true}, Run{1, 1, false},
                         Run{2, 1, false}, Run{8, 1, false}}) {
    SCOPED_TRACE(absl::StrFormat("world %d seed %d", run.world, run.seed));
    absl::StatusOr<BarnWorld> world =
        LoadBarnWorld(absl::StrFormat("%s/worlds/world_%03d.txt", barn, run.world),
                      barn + "/containment_walls.txt");
    ASSERT_TRUE(world.ok()) << world.status();
    const eval::RunRecord r = eval::RunClosedLoop(*world, **dwa, config, run.seed);
    const eval::ReplayResult plain = ReplayTrajectory(*world, r.result.trajectory, bare);
    const eval::ReplayResult wide = ReplayTrajectory(*world, r.result.trajectory, padded);
    if (!r.result.collision) {
      EXPECT_FALSE(plain.collision);
      EXPECT_FALSE(wide.collision) << "1 mm of padding found a contact MuJoCo did not have";
      EXPECT_FALSE(run.missed) << "this run no longer ends in a graze";
      continue;
    }
    ASSERT_TRUE(wide.collision) << "more than 1 mm apart";
    // At MuJoCo's row, or a sub-step or two (5-10 ms) before it.
    EXPECT_GE(wide.end_row + 2, r.result.trajectory.size() - 1);
    if (!plain.collision) ++missed;
    EXPECT_EQ(!plain.collision, run.missed);
  }
  EXPECT_EQ(missed, 3);
}

}  // namespace
}  // namespace mirage::sim
