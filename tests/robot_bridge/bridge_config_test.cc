// The bridge's config file (mirage.config.v1.BridgeConfig) and its defaults.
#include "robot_bridge/bridge_config.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <ostream>
#include <string>

namespace mirage::robot_bridge {
namespace {

using ::testing::HasSubstr;

TEST(BridgeConfigTest, ShippedFileEqualsTheBuiltInDefaults) {
  absl::StatusOr<BridgeSettings> file =
      LoadBridgeConfig(std::string(MIRAGE_SOURCE_DIR) + "/config/bridge.textproto");
  ASSERT_TRUE(file.ok()) << file.status();
  const BridgeSettings d;
  EXPECT_EQ(file->loop.rate_hz, d.loop.rate_hz);
  EXPECT_EQ(file->loop.policy, d.loop.policy);
  EXPECT_EQ(file->loop.deadline_fraction, d.loop.deadline_fraction);
  EXPECT_EQ(file->loop.request_timeout_s, d.loop.request_timeout_s);
  EXPECT_EQ(file->loop.scan_timeout_s, d.loop.scan_timeout_s);
  EXPECT_EQ(file->loop.odom_timeout_s, d.loop.odom_timeout_s);
  EXPECT_EQ(file->loop.global_path, d.loop.global_path);
  EXPECT_EQ(file->loop.max_speed, d.loop.max_speed);
  EXPECT_EQ(file->loop.link_mode, d.loop.link_mode);
  EXPECT_EQ(file->loop.horizon.horizon_steps, d.loop.horizon.horizon_steps);
  EXPECT_EQ(file->loop.horizon.max_in_flight, d.loop.horizon.max_in_flight);
  EXPECT_EQ(file->loop.horizon.initial_rtt_s, d.loop.horizon.initial_rtt_s);
  EXPECT_EQ(file->loop.limits.v_min, d.loop.limits.v_min);
  EXPECT_EQ(file->loop.limits.v_max, d.loop.limits.v_max);
  EXPECT_EQ(file->loop.limits.w_max, d.loop.limits.w_max);
  EXPECT_EQ(file->loop.limits.linear_accel, d.loop.limits.linear_accel);
  EXPECT_EQ(file->loop.limits.angular_accel, d.loop.limits.angular_accel);
  EXPECT_EQ(file->loop.navigator.goal_tolerance, d.loop.navigator.goal_tolerance);
  EXPECT_EQ(file->link.servers, d.link.servers);
  EXPECT_EQ(file->link.stream, d.link.stream);
  EXPECT_EQ(file->link.backoff_initial_s, d.link.backoff_initial_s);
  EXPECT_EQ(file->link.backoff_max_s, d.link.backoff_max_s);
  EXPECT_EQ(file->link.channel.ca_file, "");
  EXPECT_EQ(file->sim.world, d.sim.world);
  EXPECT_EQ(file->sim.real_time, d.sim.real_time);
  EXPECT_EQ(file->sim.seed, d.sim.seed);
  EXPECT_EQ(file->sim.network.delay_s, d.sim.network.delay_s);
  EXPECT_EQ(file->sim.network.jitter_s, d.sim.network.jitter_s);
  EXPECT_EQ(file->sim.network.jitter, d.sim.network.jitter);
  EXPECT_EQ(file->sim.network.loss, d.sim.network.loss);
  EXPECT_EQ(file->sim.network.in_order, d.sim.network.in_order);
  EXPECT_EQ(file->sim.network.retransmit_s, d.sim.network.retransmit_s);
  EXPECT_TRUE(file->sim.network.Ideal());
  EXPECT_EQ(file->ros.scan_topic, d.ros.scan_topic);
  EXPECT_EQ(file->ros.goal_topic, d.ros.goal_topic);
  EXPECT_EQ(file->ros.cmd_vel_topic, d.ros.cmd_vel_topic);
  EXPECT_EQ(file->ros.odom_frame, d.ros.odom_frame);
  EXPECT_EQ(file->ros2.ns, d.ros2.ns);
  EXPECT_EQ(file->ros2.scan_topic, d.ros2.scan_topic);
  EXPECT_EQ(file->ros2.odom_topic, d.ros2.odom_topic);
  EXPECT_EQ(file->ros2.goal_topic, d.ros2.goal_topic);
  EXPECT_EQ(file->ros2.cmd_vel_topic, d.ros2.cmd_vel_topic);
  EXPECT_EQ(file->ros2.goal_reached_topic, d.ros2.goal_reached_topic);
  EXPECT_EQ(file->ros2.cmd_vel_stamped, d.ros2.cmd_vel_stamped);
  EXPECT_EQ(file->ros2.cmd_vel_frame, d.ros2.cmd_vel_frame);
  EXPECT_EQ(file->ros2.odom_frame, d.ros2.odom_frame);
  EXPECT_EQ(file->ros2.laser_mount.yaw, d.ros2.laser_mount.yaw);
  EXPECT_EQ(file->ros2.domain_id, d.ros2.domain_id);
  EXPECT_EQ(file->log_level, d.log_level);
}

// The old link has no horizon: its rates are not bound by the horizon's period (0.01 s).
TEST(BridgeConfigTest, TheSyncLinkTakesAnyRateAndThePredictiveOneItsHorizon) {
  EXPECT_TRUE(ParseBridgeConfig("rate_hz: 500", "fast.textproto").ok());
  absl::StatusOr<BridgeSettings> p = ParseBridgeConfig(
      "link { mode: \"predictive\" horizon_steps: 6 max_in_flight: 2 initial_rtt_s: 0.2 }",
      "p.textproto");
  ASSERT_TRUE(p.ok()) << p.status();
  EXPECT_EQ(p->loop.link_mode, LinkMode::kPredictive);
  EXPECT_EQ(p->loop.horizon.horizon_steps, 6);
  EXPECT_EQ(p->loop.horizon.max_in_flight, 2);
  EXPECT_EQ(p->loop.horizon.initial_rtt_s, 0.2);
  EXPECT_FALSE(ParseBridgeConfig("rate_hz: 500 link { mode: \"predictive\" }", "p.textproto").ok());
}

// The simulated robot's network runs in simulation time: with the old link only when it is
// not ideal; the new link's horizons always cross it (ideal by default) unless in real time.
TEST(BridgeConfigTest, TheSimulatedNetworkIsUsedInSimulationTime) {
  absl::StatusOr<BridgeSettings> s = ParseBridgeConfig(
      R"pb(sim {
             network {
               delay_s: 0.05
               jitter_s: 0.01
               jitter: "exponential"
               loss: 0.01
               stream: true
               retransmit_s: 0.3
             }
           })pb",
      "n.textproto");
  ASSERT_TRUE(s.ok()) << s.status();
  EXPECT_EQ(s->sim.network.delay_s, 0.05);
  EXPECT_EQ(s->sim.network.jitter_s, 0.01);
  EXPECT_EQ(s->sim.network.jitter, sim::Jitter::kExponential);
  EXPECT_EQ(s->sim.network.loss, 0.01);
  EXPECT_TRUE(s->sim.network.in_order);
  EXPECT_EQ(s->sim.network.retransmit_s, 0.3);
  EXPECT_TRUE(s->sim.UsesNetwork(s->loop));
  const BridgeSettings d;
  EXPECT_FALSE(d.sim.UsesNetwork(d.loop)) << "sync and ideal: the bridge as it always was";
  ControlLoopConfig predictive = d.loop;
  predictive.link_mode = LinkMode::kPredictive;
  EXPECT_TRUE(d.sim.UsesNetwork(predictive));
  BridgeSettings real_time;
  real_time.sim.real_time = true;
  EXPECT_FALSE(real_time.sim.UsesNetwork(predictive)) << "real time: the real network";
}

TEST(BridgeConfigTest, FieldsOverrideTheDefaults) {
  absl::StatusOr<BridgeSettings> s = ParseBridgeConfig(
      R"pb(
        rate_hz: 10
        policy: "hlsd-1.0-safety"
        servers {
          address: "a:1"
          address: "b:2"
          stream: true
          tls_ca_file: "ca.crt"
          load_balancing: "pick_first"
          connect_timeout_s: 0
        }
        limits { v_max: 1.0 }
        navigation { goal_tolerance: 0.5 }
        sim { world: "w.txt" real_time: true seed: 7 }
        ros { scan_topic: "front/scan" laser_x: 0.12 }
        ros2 {
          namespace: "/j100"
          scan_topic: "sensors/lidar2d_0/scan"
          cmd_vel_stamped: true
          domain_id: 7
          laser_yaw: 0.5
        }
        log { level: "debug" format: FORMAT_JSON }
      )pb",
      "t.textproto");
  ASSERT_TRUE(s.ok()) << s.status();
  EXPECT_EQ(s->loop.rate_hz, 10.0);
  EXPECT_DOUBLE_EQ(s->loop.period(), 0.1);
  EXPECT_EQ(s->loop.policy, "hlsd-1.0-safety");
  EXPECT_EQ(s->link.servers, (std::vector<std::string>{"a:1", "b:2"}));
  EXPECT_TRUE(s->link.stream);
  EXPECT_EQ(s->link.channel.ca_file, "ca.crt");
  EXPECT_EQ(s->link.channel.load_balancing, "pick_first");
  EXPECT_EQ(s->link.connect_timeout_s, 0.0);
  EXPECT_EQ(s->loop.limits.v_max, 1.0);
  EXPECT_EQ(s->loop.limits.w_max, 3.14);  // untouched
  EXPECT_EQ(s->loop.navigator.goal_tolerance, 0.5);
  EXPECT_EQ(s->sim.world, "w.txt");
  EXPECT_TRUE(s->sim.real_time);
  EXPECT_EQ(s->sim.seed, 7u);
  EXPECT_EQ(s->ros.scan_topic, "front/scan");
  EXPECT_EQ(s->ros.laser_mount.x, 0.12);
  EXPECT_EQ(s->ros2.ns, "/j100");
  EXPECT_EQ(s->ros2.scan_topic, "sensors/lidar2d_0/scan");
  EXPECT_EQ(s->ros2.odom_topic, "odom");  // untouched
  EXPECT_TRUE(s->ros2.cmd_vel_stamped);
  EXPECT_EQ(s->ros2.domain_id, 7);
  EXPECT_EQ(s->ros2.laser_mount.yaw, 0.5);
  EXPECT_EQ(s->log_level, "debug");
  EXPECT_TRUE(s->log_json);
}

struct BadConfig {
  const char* text;
  const char* message;
};

void PrintTo(const BadConfig& c, std::ostream* os) {
  for (const char* p = c.message; *p != 0; ++p) *os << (*p == ' ' || *p == ':' ? '_' : *p);
}

class BadBridgeConfigTest : public ::testing::TestWithParam<BadConfig> {};

TEST_P(BadBridgeConfigTest, IsRejectedNamingTheFileAndTheProblem) {
  absl::StatusOr<BridgeSettings> s = ParseBridgeConfig(GetParam().text, "bad.textproto");
  ASSERT_FALSE(s.ok()) << GetParam().text;
  EXPECT_EQ(s.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(s.status().message()), HasSubstr("bad.textproto"));
  EXPECT_THAT(std::string(s.status().message()), HasSubstr(GetParam().message));
}

INSTANTIATE_TEST_SUITE_P(
    Cases, BadBridgeConfigTest,
    ::testing::Values(
        BadConfig{"rate: 20", "rate"}, BadConfig{"rate_hz: 0", "rate_hz"},
        BadConfig{"rate_hz: nan", "rate_hz"}, BadConfig{"policy: \"\"", "policy"},
        BadConfig{"deadline_fraction: 1.5", "deadline_fraction"},
        BadConfig{"request_timeout_s: -1", "request_timeout_s"},
        BadConfig{"request_timeout_s: nan", "request_timeout_s"},
        BadConfig{"scan_timeout_s: 0", "scan_timeout_s"},
        BadConfig{"odom_timeout_s: -1", "odom_timeout_s"}, BadConfig{"max_speed: -1", "max_speed"},
        BadConfig{"limits { v_min: 1 }", "limits"},
        BadConfig{"servers { address: \"nohost\" }", "host:port"},
        BadConfig{"servers { backoff_initial_s: 0 }", "backoff"},
        BadConfig{"servers { tls_cert_file: \"a\" }", "go together"},
        BadConfig{"servers { load_balancing: \"grpclb\" }", "round_robin"},
        BadConfig{"servers { connect_timeout_s: -1 }", "connect_timeout_s"},
        BadConfig{"servers { connect_timeout_s: nan }", "connect_timeout_s"},
        BadConfig{"navigation { goal_tolerance: -1 }", "navigation"},
        BadConfig{"ros { scan_topic: \"\" }", "topic"}, BadConfig{"ros { laser_x: inf }", "mount"},
        BadConfig{"ros2 { cmd_vel_topic: \"\" }", "ros2: a topic"},
        BadConfig{"ros2 { laser_y: nan }", "ros2: the laser mount"},
        BadConfig{"ros2 { domain_id: 233 }", "ros2.domain_id"},
        BadConfig{"ros2 { domain_id: -2 }", "ros2.domain_id"},
        BadConfig{"log { level: \"loud\" }", "log.level"},
        BadConfig{"link { mode: \"fast\" }", "link.link mode 'fast'"},
        BadConfig{"link { mode: \"predictive\" horizon_steps: 0 }", "lookahead.horizon_steps"},
        BadConfig{"link { mode: \"auto\" max_in_flight: 100 }", "max_in_flight"},
        BadConfig{"sim { network { delay_s: -0.01 } }", "sim.network: link delay"},
        BadConfig{"sim { network { jitter_s: nan } }", "sim.network: link delay"},
        BadConfig{"sim { network { loss: 1 } }", "sim.network: link loss"},
        BadConfig{"sim { network { jitter: \"pareto\" } }", "sim.network.jitter"},
        BadConfig{"sim { real_time: true network { delay_s: 0.05 } }", "simulation time"}));

}  // namespace
}  // namespace mirage::robot_bridge
