// The robot's side of planning across a slow link: pipelined requests, the horizon played by
// age, lost and reordered answers, the onboard check.
#include "core/remote/horizon_client.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace mirage::remote {
namespace {

planning::Scan Open() {
  return {geometry::LidarSpec::Ust10lx(30.0),
          std::vector<float>(720, std::numeric_limits<float>::infinity())};
}

std::vector<robot::Twist> Horizon(double v, int n) {
  std::vector<robot::Twist> h;
  for (int k = 0; k < n; ++k) h.push_back({v + 0.01 * k, 0.0});
  return h;
}

HorizonClientConfig Config() {
  HorizonClientConfig c;
  c.period_s = 0.05;
  c.horizon_steps = 6;
  c.max_in_flight = 3;
  c.initial_rtt_s = 0.1;
  return c;
}

TEST(HorizonClientTest, TheDefaultsAreValidAndBadOnesAreNamed) {
  EXPECT_TRUE(HorizonClientConfig{}.Validate().ok());
  HorizonClientConfig c;
  c.max_in_flight = 0;
  EXPECT_NE(c.Validate().message().find("max_in_flight"), std::string::npos);
  c = HorizonClientConfig{};
  c.horizon_steps = 100;
  EXPECT_NE(c.Validate().message().find("lookahead.horizon_steps"), std::string::npos);
  c = HorizonClientConfig{};
  c.initial_rtt_s = std::nan("");
  EXPECT_FALSE(c.Validate().ok());
}

TEST(HorizonClientTest, AnAnswerAppliesAtThePeriodItWasPlannedFor) {
  HorizonClient client(Config());
  const Play first = client.PlayAt(0.0, Open(), robot::Twist{});
  EXPECT_FALSE(first.from_horizon);  // nothing yet: zero
  EXPECT_EQ(first.cmd.v, 0.0);
  ASSERT_TRUE(client.CanSend(0.0));
  const PendingRequest r = client.Send(0.0);
  EXPECT_NEAR(r.apply_at, 0.1, 1e-12);          // the 100 ms initial estimate, two periods
  ASSERT_EQ(r.lookahead.in_flight.size(), 2u);  // this period's zero, then the gap: zero
  EXPECT_NEAR(TotalDuration(r.lookahead.in_flight), 0.1, 1e-12);
  EXPECT_EQ(r.lookahead.steps, 6);
  ASSERT_TRUE(client.OnAnswer(r.id, 0.08, Horizon(0.5, 6), "s1"));
  EXPECT_FALSE(client.PlayAt(0.05, Open(), robot::Twist{}).from_horizon);  // not yet applying
  const Play now = client.PlayAt(0.1, Open(), robot::Twist{});
  EXPECT_TRUE(now.from_horizon);
  EXPECT_DOUBLE_EQ(now.cmd.v, 0.5);
  EXPECT_EQ(client.Send(0.1).state, "s1");
}

TEST(HorizonClientTest, RequestsCarryWhatTheRobotWillDoUntilTheyApply) {
  HorizonClient client(Config());
  client.PlayAt(0.0, Open(), robot::Twist{});
  const PendingRequest r1 = client.Send(0.0);
  ASSERT_TRUE(client.OnAnswer(r1.id, 0.1, Horizon(0.5, 6), ""));  // measured: 100 ms
  const Play p = client.PlayAt(0.1, Open(), robot::Twist{});
  const PendingRequest r2 = client.Send(0.1);
  // Planned for 0.1 + 0.1 (the measured round trip, mean + 2 deviations = 0.1 + 0.1 = 0.2 s,
  // four periods): this period's command, then the horizon's steps 1..3.
  EXPECT_NEAR(r2.apply_at - 0.1, client.rtt().Expected(), 0.05);
  ASSERT_GE(r2.lookahead.in_flight.size(), 2u);
  EXPECT_EQ(r2.lookahead.in_flight[0].cmd.v, p.cmd.v);
  EXPECT_NEAR(r2.lookahead.in_flight[1].cmd.v, 0.51, 1e-12);
  EXPECT_NEAR(TotalDuration(r2.lookahead.in_flight), r2.apply_at - 0.1, 1e-9);
}

TEST(HorizonClientTest, LostAnswersAreRiddenOutThenTheRobotStops) {
  HorizonClient client(Config());
  const PendingRequest r = client.Send(0.0);
  ASSERT_TRUE(client.OnAnswer(r.id, 0.09, Horizon(0.5, 6), ""));
  // Every later answer is lost: the horizon (0.1 .. 0.4 s) plays on, then zero.
  for (int k = 2; k < 8; ++k) {
    const double t = 0.05 * k;
    EXPECT_TRUE(client.PlayAt(t, Open(), robot::Twist{}).from_horizon) << t;
    if (client.CanSend(t)) client.Send(t);
  }
  const Play after = client.PlayAt(0.40, Open(), robot::Twist{});
  EXPECT_FALSE(after.from_horizon);
  EXPECT_EQ(after.cmd.v, 0.0);
  EXPECT_EQ(after.cmd.w, 0.0);
}

TEST(HorizonClientTest, ReorderedAndAbandonedAnswersAreDropped) {
  HorizonClient client(Config());
  const PendingRequest a = client.Send(0.0);
  const PendingRequest b = client.Send(0.05);
  ASSERT_TRUE(client.OnAnswer(b.id, 0.12, Horizon(0.7, 6), "b"));
  EXPECT_FALSE(client.OnAnswer(a.id, 0.13, Horizon(0.1, 6), "a"));  // older than b
  EXPECT_DOUBLE_EQ(client.PlayAt(0.15, Open(), robot::Twist{}).cmd.v, 0.7);
  EXPECT_EQ(client.Send(0.15).state, "b");
  EXPECT_FALSE(client.OnAnswer(12345, 0.2, Horizon(0.1, 6), "x"));  // never sent
}

TEST(HorizonClientTest, AtMostMaxInFlightAndSlotsFreeWhenTheirHorizonIsOver) {
  HorizonClient client(Config());
  for (int k = 0; k < 3; ++k) {
    ASSERT_TRUE(client.CanSend(0.05 * k));
    client.Send(0.05 * k);
  }
  EXPECT_FALSE(client.CanSend(0.15));
  EXPECT_EQ(client.in_flight(), 3);
  // The first was planned for 0.1 with a 0.3 s horizon: abandoned at 0.4.
  EXPECT_TRUE(client.CanSend(0.4));
  EXPECT_EQ(client.in_flight(), 2);
  client.OnFailure(2);
  EXPECT_EQ(client.in_flight(), 1);
}

TEST(HorizonClientTest, TheOnboardCheckSlowsAFullSpeedHorizonAtAWall) {
  HorizonClient client(Config());
  const PendingRequest r = client.Send(0.0);
  ASSERT_TRUE(client.OnAnswer(r.id, 0.05, std::vector<robot::Twist>(6, {2.0, 0.0}), ""));
  planning::Scan wall = Open();
  for (int i = 0; i < wall.layout.beams; ++i) {
    const double c = std::cos(wall.layout.BeamAngle(i));
    if (c > 0.05) wall.ranges[static_cast<size_t>(i)] = static_cast<float>(0.92 / c);
  }
  // At 1.5 m/s, 2 m/s for a period and then braking would not stop short of the wall.
  const Play p = client.PlayAt(0.1, wall, robot::Twist{1.5, 0.0});
  EXPECT_TRUE(p.from_horizon);
  EXPECT_EQ(p.checked.verdict, Verdict::kSlowed);
  EXPECT_LT(p.cmd.v, 1.6);
}

TEST(HorizonClientTest, MalformedHorizonsAreDropped) {
  HorizonClient client(Config());
  const PendingRequest a = client.Send(0.0);
  EXPECT_FALSE(client.OnAnswer(a.id, 0.05, Horizon(0.5, 3), ""));  // 3 steps, 6 asked for
  const PendingRequest b = client.Send(0.05);
  std::vector<robot::Twist> nan = Horizon(0.5, 6);
  nan[2].w = std::nan("");
  EXPECT_FALSE(client.OnAnswer(b.id, 0.1, nan, ""));
  const PendingRequest c = client.Send(0.1);
  std::vector<robot::Twist> inf = Horizon(0.5, 6);
  inf[0].v = INFINITY;
  EXPECT_FALSE(client.OnAnswer(c.id, 0.15, inf, ""));
  EXPECT_EQ(client.malformed(), 3);
  EXPECT_FALSE(client.PlayAt(0.2, Open(), robot::Twist{}).from_horizon);
}

TEST(HorizonClientTest, AnswersToRequestsSentBeforeAResetAreDropped) {
  HorizonClient client(Config());
  const PendingRequest old_goal = client.Send(0.0);
  client.Reset();  // a new goal
  EXPECT_FALSE(client.OnAnswer(old_goal.id, 0.1, Horizon(0.5, 6), "old"));
  EXPECT_FALSE(client.PlayAt(0.1, Open(), robot::Twist{}).from_horizon);
  EXPECT_EQ(client.Send(0.1).state, "");
}

// A link that slows past the horizon: no answer ever comes in time, so every request is
// abandoned - and each counts as a round trip of at least its age, so the estimate grows and the
// requests are planned further ahead until they fit.
TEST(HorizonClientTest, AbandonedRequestsRaiseTheRoundTripEstimate) {
  HorizonClient client(Config());
  const double before = client.rtt().Expected();
  for (int k = 0; k < 40; ++k) {
    const double t = 0.05 * k;
    if (client.CanSend(t)) client.Send(t);
  }
  EXPECT_GT(client.rtt().Expected(), before + 0.2);
}

TEST(HorizonClientTest, TheScansAgeIsInFlightToo) {
  HorizonClient client(Config());
  const PendingRequest r = client.Send(0.0);
  ASSERT_TRUE(client.OnAnswer(r.id, 0.1, Horizon(0.5, 6), ""));
  client.PlayAt(0.1, Open(), robot::Twist{0.5, 0.0});
  client.PlayAt(0.15, Open(), robot::Twist{0.5, 0.0});
  // The scan is 30 ms old: the robot drove the previous period's command (0.5) meanwhile.
  const PendingRequest s = client.Send(0.15, 0.03);
  ASSERT_GE(s.lookahead.in_flight.size(), 2u);
  EXPECT_NEAR(s.lookahead.in_flight[0].duration_s, 0.03, 1e-12);
  EXPECT_DOUBLE_EQ(s.lookahead.in_flight[0].cmd.v, 0.5);
  EXPECT_NEAR(s.lookahead.in_flight[1].cmd.v, 0.51, 1e-12);  // this period's, as played
  EXPECT_NEAR(TotalDuration(s.lookahead.in_flight), s.apply_at - 0.15 + 0.03, 1e-9);
}

// A planner whose state counts the periods it has planned (recovery's phases are such a
// count): the server rolls it through the horizon, step by step. With a round trip of four
// periods and requests every period, each request carries the count of the step the robot
// plays just before its answer applies, so the count keeps up with the periods - not the
// newest answer's own, which would advance once per round trip and stretch a 10-cycle back-up
// into 40. Without step states (an older server) the newest answer's state is sent, as before.
TEST(HorizonClientTest, ThePlannerStateAdvancesAPeriodAtATimeWithRequestsInFlight) {
  for (bool with_states : {true, false}) {
    SCOPED_TRACE(with_states ? "step states" : "first state only");
    HorizonClientConfig config = Config();
    config.max_in_flight = 8;
    config.initial_rtt_s = 0.2;
    config.rtt_deviations = 0.0;
    HorizonClient client(config);
    struct InFlight {
      uint64_t id;
      int arrives;  // cycle
      int state;    // the count sent
    };
    std::vector<InFlight> flight;
    std::vector<int> sent;
    for (int cycle = 0; cycle < 40; ++cycle) {
      const double t = 0.05 * cycle;
      for (auto it = flight.begin(); it != flight.end();) {
        if (it->arrives != cycle) {
          ++it;
          continue;
        }
        std::vector<std::string> states;
        for (int k = 1; k <= 6; ++k) states.push_back(std::to_string(it->state + k));
        client.OnAnswer(it->id, t, Horizon(0.5, 6), states[0],
                        with_states ? states : std::vector<std::string>{});
        it = flight.erase(it);
      }
      client.PlayAt(t, Open(), robot::Twist{0.5, 0.0});
      ASSERT_TRUE(client.CanSend(t));
      const PendingRequest r = client.Send(t);
      const int count = r.state.empty() ? 0 : std::stoi(r.state);
      sent.push_back(count);
      flight.push_back({r.id, cycle + 4, count});  // back four periods later
    }
    // Requests sent before any answer came share a state, so the count moves in jumps of a
    // round trip (4) - at one per period on average.
    const int advance = sent[39] - sent[19];
    if (with_states) {
      EXPECT_NEAR(advance, 20, 4) << "a step per period";
    } else {
      EXPECT_LE(advance, 6) << "a step per round trip";
    }
  }
}

// An answer whose states are not one per step is malformed: dropped, counted.
TEST(HorizonClientTest, StepStatesNotOneAStepAreMalformed) {
  HorizonClient client(Config());
  const PendingRequest r = client.Send(0.0);
  EXPECT_FALSE(client.OnAnswer(r.id, 0.05, Horizon(0.5, 6), "a", {"a", "b"}));
  EXPECT_EQ(client.malformed(), 1);
}

TEST(HorizonClientTest, ResetForgetsTheHorizonAndTheState) {
  HorizonClient client(Config());
  const PendingRequest r = client.Send(0.0);
  ASSERT_TRUE(client.OnAnswer(r.id, 0.05, Horizon(0.5, 6), "s"));
  client.Reset();
  EXPECT_FALSE(client.PlayAt(0.1, Open(), robot::Twist{}).from_horizon);
  EXPECT_EQ(client.Send(0.1).state, "");
}

}  // namespace
}  // namespace mirage::remote
