// The control loop cycle by cycle, with a fake robot backend and a fake planner link: every
// safety-stop reason, the planner state's travel and clearing, the goal reported once, the
// bridge's limits, and overruns. No processes and no wall-clock timing: the fake robot's clock
// moves only when the test (or the loop's WaitUntil) moves it.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "robot_bridge/control_loop.h"

namespace mirage::robot_bridge {
namespace {

// A robot whose every reading the test sets. It records the commands and goal reports.
class FakeRobot final : public RobotBackend {
 public:
  FakeRobot() {
    ScanReading s;
    s.scan.layout = geometry::LidarSpec::Ust10lx(2.5);
    s.scan.ranges.assign(s.scan.layout.beams, 2.5f);
    scan = s;
    odom = OdometryReading{};
    goal = GoalReading{1, {5.0, 0.0}};
  }
  std::string Name() const override { return "fake"; }
  double Now() override { return t; }
  absl::Status WaitUntil(double until) override {
    t = std::max(t, until) + wait_overshoot_s;  // a robot that wakes late by this much
    ++waits;
    return absl::OkStatus();
  }
  std::optional<ScanReading> LatestScan() override { return scan; }
  std::optional<OdometryReading> LatestOdometry() override { return odom; }
  std::optional<GoalReading> LatestGoal() override { return goal; }
  void SendCommand(const robot::Twist& cmd) override { commands.push_back(cmd); }
  void ReportGoalReached(uint64_t sequence) override { reported.push_back(sequence); }
  bool Finished() const override { return waits >= finish_after_waits; }

  // Fresh readings, stamped now.
  void Stamp() {
    if (scan) scan->stamp = t;
    if (odom) odom->stamp = t;
  }

  double t = 0.0;
  double wait_overshoot_s = 0.0;
  int waits = 0;
  int finish_after_waits = 1 << 30;
  std::optional<ScanReading> scan;
  std::optional<OdometryReading> odom;
  std::optional<GoalReading> goal;
  std::vector<robot::Twist> commands;
  std::vector<uint64_t> reported;
};

// Answers from a script: each call takes the next reply (the last one repeats). It records
// the requests it got.
class FakeLink final : public PlannerLink {
 public:
  struct Reply {
    absl::Status status;  // not OK: the call fails with it
    double v = 0.3, w = 0.0;
    std::string state;
  };
  static Reply Fail(absl::Status status) {
    Reply r;
    r.status = std::move(status);
    return r;
  }
  static Reply Cmd(double v, double w, std::string state = "") {
    Reply r;
    r.v = v;
    r.w = w;
    r.state = std::move(state);
    return r;
  }
  absl::StatusOr<v1::PlanResponse> Plan(const v1::PlanRequest& request,
                                        std::chrono::steady_clock::time_point) override {
    requests.push_back(request);
    const Reply& r = replies.empty() ? Reply{} : replies[std::min(next_++, replies.size() - 1)];
    if (!r.status.ok()) return r.status;
    v1::PlanResponse response;
    response.mutable_cmd()->set_v(r.v);
    response.mutable_cmd()->set_w(r.w);
    response.set_mode(v1::MODE_FOLLOW);
    response.set_planner_state(r.state);
    return response;
  }
  int WaitForConnected(std::chrono::steady_clock::time_point) override { return 1; }
  std::string last_server() const override { return "fake:1"; }
  PlannerLinkStats stats() const override { return {}; }

  std::vector<Reply> replies;
  std::vector<v1::PlanRequest> requests;

 private:
  size_t next_ = 0;
};

bool IsZero(const robot::Twist& t) { return t.v == 0.0 && t.w == 0.0; }

TEST(ControlLoopCycleTest, WithoutAGoalTheRobotWaitsAndNothingIsAsked) {
  FakeRobot robot;
  FakeLink link;
  robot.goal.reset();
  ControlLoop loop(ControlLoopConfig{}, &robot, &link);
  robot.Stamp();
  const CycleReport& r = loop.RunCycle();
  EXPECT_EQ(r.state, CycleState::kWaitingForGoal);
  ASSERT_EQ(robot.commands.size(), 1u);
  EXPECT_TRUE(IsZero(robot.commands[0]));
  EXPECT_TRUE(link.requests.empty());
  EXPECT_EQ(loop.stats().stopped, 0);  // waiting is not a safety stop
}

// Each reason the watchdog stops the robot: a zero command at once, the reason said, one stop
// event per run of stopped cycles, and driving again when the cause goes away.
TEST(ControlLoopCycleTest, EverySafetyStopReasonGivesAZeroCommandAndItsReason) {
  struct Case {
    const char* what;
    void (*spoil)(FakeRobot*, FakeLink*);
    const char* reason;
  };
  const Case cases[] = {
      {"no scan", [](FakeRobot* r, FakeLink*) { r->scan.reset(); }, "no scan yet"},
      {"no odometry", [](FakeRobot* r, FakeLink*) { r->odom.reset(); }, "no odometry yet"},
      {"stale scan", [](FakeRobot* r, FakeLink*) { r->scan->stamp = r->t - 0.2; }, "scan stale"},
      {"stale odometry", [](FakeRobot* r, FakeLink*) { r->odom->stamp = r->t - 0.2; },
       "odometry stale"},
      {"wrong beam count", [](FakeRobot* r, FakeLink*) { r->scan->scan.ranges.pop_back(); },
       "wrong number of ranges"},
      {"server error",
       [](FakeRobot*, FakeLink* l) {
         l->replies = {FakeLink::Fail(absl::UnavailableError("replica gone"))};
       },
       "server: UNAVAILABLE (replica gone)"},
      {"deadline",
       [](FakeRobot*, FakeLink* l) {
         l->replies = {FakeLink::Fail(absl::DeadlineExceededError("late"))};
       },
       "server: DEADLINE_EXCEEDED"},
      {"NaN command",
       [](FakeRobot*, FakeLink* l) { l->replies = {FakeLink::Cmd(std::nan(""), 0.0)}; },
       "non-finite command"},
      {"infinite command",
       [](FakeRobot*, FakeLink* l) {
         l->replies = {FakeLink::Cmd(0.2, std::numeric_limits<double>::infinity())};
       },
       "non-finite command"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.what);
    FakeRobot robot;
    FakeLink link;
    ControlLoop loop(ControlLoopConfig{}, &robot, &link);
    robot.Stamp();
    ASSERT_EQ(loop.RunCycle().state, CycleState::kDriving);
    for (int k = 0; k < 3; ++k) {
      robot.t += 0.05;
      robot.Stamp();
      c.spoil(&robot, &link);
      const CycleReport& r = loop.RunCycle();
      EXPECT_EQ(r.state, CycleState::kStopped);
      EXPECT_NE(r.reason.find(c.reason), std::string::npos) << r.reason;
      EXPECT_TRUE(IsZero(robot.commands.back()));
    }
    EXPECT_EQ(loop.stats().stopped, 3);
    EXPECT_EQ(loop.stats().stop_events, 1);
    EXPECT_NE(loop.stats().first_stop_reason.find(c.reason), std::string::npos);
    // The cause goes away: driving again on the next cycle.
    FakeRobot fresh;
    robot.scan = fresh.scan;
    robot.odom = fresh.odom;
    link.replies = {FakeLink::Reply{}};
    robot.t += 0.05;
    robot.Stamp();
    EXPECT_EQ(loop.RunCycle().state, CycleState::kDriving);
    EXPECT_EQ(loop.stats().driving, 2);
  }
}

// The state bytes of each answer go into the next request; a failed cycle or a new goal
// starts afresh.
TEST(ControlLoopCycleTest, PlannerStateTravelsAndIsClearedAfterAFailureOrANewGoal) {
  FakeRobot robot;
  FakeLink link;
  link.replies = {FakeLink::Cmd(0.3, 0.0, "s1"), FakeLink::Cmd(0.3, 0.0, "s2"),
                  FakeLink::Fail(absl::UnavailableError("down")), FakeLink::Cmd(0.3, 0.0, "s3"),
                  FakeLink::Cmd(0.3, 0.0, "s4")};
  ControlLoop loop(ControlLoopConfig{}, &robot, &link);
  for (int k = 0; k < 5; ++k) {
    robot.t += 0.05;
    robot.Stamp();
    loop.RunCycle();
  }
  ASSERT_EQ(link.requests.size(), 5u);
  EXPECT_EQ(link.requests[0].planner_state(), "");
  EXPECT_EQ(link.requests[1].planner_state(), "s1");
  EXPECT_EQ(link.requests[2].planner_state(), "s2");
  EXPECT_EQ(link.requests[3].planner_state(), "");  // after the failed cycle
  EXPECT_EQ(link.requests[4].planner_state(), "s3");
  robot.goal = GoalReading{2, {0.0, 4.0}};  // a new goal
  robot.t += 0.05;
  robot.Stamp();
  loop.RunCycle();
  EXPECT_EQ(link.requests.back().planner_state(), "");
  // The request says what the loop saw: the policy, the goal in the robot frame, the velocity.
  const v1::PlanRequest& last = link.requests.back();
  EXPECT_EQ(last.policy(), "lfh-1.0");
  EXPECT_NEAR(last.goal().robot_frame().x(), 0.0, 1e-12);
  EXPECT_NEAR(last.goal().robot_frame().y(), 4.0, 1e-12);
  EXPECT_EQ(last.scan().ranges_size(), robot.scan->scan.layout.beams);
}

// Within the goal tolerance: zero, the goal reported once however many cycles follow; a new
// goal is reported again when reached.
TEST(ControlLoopCycleTest, TheGoalIsReportedOnce) {
  FakeRobot robot;
  FakeLink link;
  robot.goal = GoalReading{7, {0.3, 0.0}};  // within the navigator's tolerance of the robot
  ControlLoop loop(ControlLoopConfig{}, &robot, &link);
  for (int k = 0; k < 5; ++k) {
    robot.t += 0.05;
    robot.Stamp();
    EXPECT_EQ(loop.RunCycle().state, CycleState::kGoalReached);
    EXPECT_TRUE(IsZero(robot.commands.back()));
  }
  EXPECT_EQ(robot.reported, std::vector<uint64_t>({7}));
  EXPECT_TRUE(link.requests.empty());
  EXPECT_TRUE(loop.stats().goal_reached);
  robot.goal = GoalReading{8, {0.0, 0.2}};
  robot.t += 0.05;
  robot.Stamp();
  loop.RunCycle();
  EXPECT_EQ(robot.reported, std::vector<uint64_t>({7, 8}));
}

// The server's command goes through the bridge's limits: clamped into the bounds, and no more
// than one period of acceleration from the measured velocity.
TEST(ControlLoopCycleTest, CommandsAreBoundedByTheBridgesLimits) {
  FakeRobot robot;
  FakeLink link;
  link.replies = {FakeLink::Cmd(50.0, -50.0)};
  const ControlLoopConfig config;
  ControlLoop loop(config, &robot, &link);
  robot.odom->velocity = {0.5, 0.0};
  robot.Stamp();
  const CycleReport& r = loop.RunCycle();
  ASSERT_EQ(r.state, CycleState::kDriving);
  EXPECT_NEAR(r.command.v, 0.5 + config.limits.linear_accel * config.period(), 1e-12);
  EXPECT_NEAR(r.command.w, -config.limits.angular_accel * config.period(), 1e-12);
  EXPECT_EQ(robot.commands.back().v, r.command.v);
}

// A robot that wakes late: a cycle that starts more than a period late counts as an overrun,
// and the loop skips the missed cycles rather than rushing them; it stops the robot at the end.
TEST(ControlLoopCycleTest, OverrunsAreCountedAndMissedCyclesSkipped) {
  FakeRobot robot;
  FakeLink link;
  robot.finish_after_waits = 10;
  robot.wait_overshoot_s = 0.12;  // every wake-up more than two periods (0.05 s) late
  ControlLoop loop(ControlLoopConfig{}, &robot, &link);
  int cycles = 0;
  const std::atomic<bool> stop{false};
  ASSERT_TRUE(loop.Run(stop,
                       [&](const CycleReport&) {
                         ++cycles;
                         robot.Stamp();
                       })
                  .ok());
  EXPECT_EQ(cycles, 10);
  EXPECT_GE(loop.stats().overruns, 9);
  EXPECT_TRUE(IsZero(robot.commands.back()));  // stopped when the run ends
  // On time, none.
  FakeRobot punctual;
  FakeLink link2;
  punctual.finish_after_waits = 10;
  ControlLoop on_time(ControlLoopConfig{}, &punctual, &link2);
  ASSERT_TRUE(on_time.Run(stop, [&](const CycleReport&) { punctual.Stamp(); }).ok());
  EXPECT_EQ(on_time.stats().overruns, 0);
}

}  // namespace
}  // namespace mirage::robot_bridge
