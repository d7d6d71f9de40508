#include "robot_bridge/bridge_config.h"

#include <cmath>

#include "absl/strings/str_cat.h"
#include "client/service/channel.h"
#include "core/common/atomic_file.h"
#include "logging/logging.h"
#include "mirage/config/v1/bridge.pb.h"
#include "proto/convert/config_text.h"
#include "proto/convert/planner_config.h"

namespace mirage::robot_bridge {
namespace {

namespace pb = ::mirage::config::v1;

}  // namespace

BridgeSettings::BridgeSettings() { link.servers = {"127.0.0.1:50051"}; }

absl::Status BridgeSettings::Validate() const {
  if (absl::Status s = loop.Validate(); !s.ok()) return s;
  if (link.servers.empty()) return absl::InvalidArgumentError("servers.address is empty");
  if (absl::Status s = sim.network.Validate(); !s.ok()) {
    return absl::InvalidArgumentError(absl::StrCat("sim.network: ", s.message()));
  }
  if (sim.real_time && !sim.network.Ideal()) {
    return absl::InvalidArgumentError(
        "sim.network runs in simulation time: it needs sim.real_time false (in real time, put "
        "a real network between the bridge and the servers)");
  }
  for (const std::string& a : link.servers) {
    if (a.rfind(':') == std::string::npos || a.rfind(':') == 0 || a.back() == ':') {
      return absl::InvalidArgumentError(absl::StrCat("servers.address '", a, "' is not host:port"));
    }
  }
  if (!(link.backoff_initial_s > 0.0 && link.backoff_max_s >= link.backoff_initial_s &&
        std::isfinite(link.backoff_max_s))) {
    return absl::InvalidArgumentError(
        "servers: need 0 < backoff_initial_s <= backoff_max_s (finite)");
  }
  if (!(link.connect_timeout_s >= 0.0 && link.connect_timeout_s <= 600.0)) {
    return absl::InvalidArgumentError(absl::StrCat(
        "servers.connect_timeout_s must be in [0, 600] (got ", link.connect_timeout_s, ")"));
  }
  if (link.channel.cert_file.empty() != link.channel.key_file.empty()) {
    return absl::InvalidArgumentError("servers: tls_cert_file and tls_key_file go together");
  }
  if (!client::IsLoadBalancingPolicy(link.channel.load_balancing)) {
    return absl::InvalidArgumentError(absl::StrCat("servers.load_balancing '",
                                                   link.channel.load_balancing,
                                                   "' is not round_robin or pick_first"));
  }
  if (!std::isfinite(ros.laser_mount.x) || !std::isfinite(ros.laser_mount.y) ||
      !std::isfinite(ros.laser_mount.yaw)) {
    return absl::InvalidArgumentError("ros: the laser mount must be finite");
  }
  for (const std::string* topic : {&ros.scan_topic, &ros.odom_topic, &ros.goal_topic,
                                   &ros.cmd_vel_topic, &ros.goal_reached_topic}) {
    if (topic->empty()) return absl::InvalidArgumentError("ros: a topic name is empty");
  }
  if (!std::isfinite(ros2.laser_mount.x) || !std::isfinite(ros2.laser_mount.y) ||
      !std::isfinite(ros2.laser_mount.yaw)) {
    return absl::InvalidArgumentError("ros2: the laser mount must be finite");
  }
  for (const std::string* topic : {&ros2.ns, &ros2.scan_topic, &ros2.odom_topic, &ros2.goal_topic,
                                   &ros2.cmd_vel_topic, &ros2.goal_reached_topic}) {
    if (topic->empty())
      return absl::InvalidArgumentError("ros2: a topic name or namespace is empty");
  }
  if (ros2.domain_id < -1 || ros2.domain_id > 232) {
    return absl::InvalidArgumentError(absl::StrCat(
        "ros2.domain_id must be in [0, 232], or -1 for $ROS_DOMAIN_ID (got ", ros2.domain_id, ")"));
  }
  if (!logging::IsLevelName(log_level)) {
    return absl::InvalidArgumentError(absl::StrCat(
        "log.level '", log_level, "' is not one of trace, debug, info, warn, error, off"));
  }
  return absl::OkStatus();
}

absl::StatusOr<BridgeSettings> ParseBridgeConfig(absl::string_view text, absl::string_view name) {
  pb::BridgeConfig m;
  if (absl::Status s = proto_convert::ParseConfigText(text, name, &m); !s.ok()) return s;
  BridgeSettings c;
  ControlLoopConfig& l = c.loop;
  MIRAGE_APPLY(m, rate_hz, l.rate_hz);
  MIRAGE_APPLY(m, policy, l.policy);
  MIRAGE_APPLY(m, deadline_fraction, l.deadline_fraction);
  MIRAGE_APPLY(m, request_timeout_s, l.request_timeout_s);
  MIRAGE_APPLY(m, scan_timeout_s, l.scan_timeout_s);
  MIRAGE_APPLY(m, odom_timeout_s, l.odom_timeout_s);
  MIRAGE_APPLY(m, global_path, l.global_path);
  MIRAGE_APPLY(m, max_speed, l.max_speed);
  std::string link_mode = LinkModeName(l.link_mode);
  MIRAGE_APPLY(m.link(), mode, link_mode);
  if (absl::Status st = ParseLinkMode(link_mode, &l.link_mode); !st.ok()) {
    return absl::InvalidArgumentError(absl::StrCat(name, ": link.", st.message()));
  }
  MIRAGE_APPLY(m.link(), horizon_steps, l.horizon.horizon_steps);
  MIRAGE_APPLY(m.link(), max_in_flight, l.horizon.max_in_flight);
  MIRAGE_APPLY(m.link(), initial_rtt_s, l.horizon.initial_rtt_s);
  proto_convert::ApplyLimits(m.limits(), &l.limits);
  absl::StatusOr<navigation::NavigatorConfig> nav = proto_convert::ApplyNavigationConfig(
      m.navigation(), absl::StrCat(name, ": navigation"), l.navigator);
  if (!nav.ok()) return nav.status();
  l.navigator = *std::move(nav);

  const pb::ServersConfig& s = m.servers();
  if (s.address_size() > 0) c.link.servers.assign(s.address().begin(), s.address().end());
  MIRAGE_APPLY(s, stream, c.link.stream);
  MIRAGE_APPLY(s, backoff_initial_s, c.link.backoff_initial_s);
  MIRAGE_APPLY(s, backoff_max_s, c.link.backoff_max_s);
  MIRAGE_APPLY(s, tls_ca_file, c.link.channel.ca_file);
  MIRAGE_APPLY(s, tls_cert_file, c.link.channel.cert_file);
  MIRAGE_APPLY(s, tls_key_file, c.link.channel.key_file);
  MIRAGE_APPLY(s, tls_server_name, c.link.channel.server_name);
  MIRAGE_APPLY(s, load_balancing, c.link.channel.load_balancing);
  MIRAGE_APPLY(s, connect_timeout_s, c.link.connect_timeout_s);

  MIRAGE_APPLY(m.sim(), world, c.sim.world);
  MIRAGE_APPLY(m.sim(), walls, c.sim.walls);
  MIRAGE_APPLY(m.sim(), real_time, c.sim.real_time);
  MIRAGE_APPLY(m.sim(), seed, c.sim.seed);
  MIRAGE_APPLY(m.sim(), model, c.sim.model.sim);
  MIRAGE_APPLY(m.sim(), outline, c.sim.model.outline);
  MIRAGE_APPLY(m.sim(), physics_config, c.sim.model.physics_config);
  const pb::SimNetworkConfig& n = m.sim().network();
  MIRAGE_APPLY(n, delay_s, c.sim.network.delay_s);
  MIRAGE_APPLY(n, jitter_s, c.sim.network.jitter_s);
  if (n.has_jitter()) {
    if (absl::Status st = sim::ParseJitter(n.jitter(), &c.sim.network.jitter); !st.ok()) {
      return absl::InvalidArgumentError(absl::StrCat(name, ": sim.network.jitter: ", st.message()));
    }
  }
  MIRAGE_APPLY(n, loss, c.sim.network.loss);
  MIRAGE_APPLY(n, stream, c.sim.network.in_order);
  MIRAGE_APPLY(n, retransmit_s, c.sim.network.retransmit_s);

  const pb::RosRobotConfig& r = m.ros();
  MIRAGE_APPLY(r, scan_topic, c.ros.scan_topic);
  MIRAGE_APPLY(r, odom_topic, c.ros.odom_topic);
  MIRAGE_APPLY(r, goal_topic, c.ros.goal_topic);
  MIRAGE_APPLY(r, cmd_vel_topic, c.ros.cmd_vel_topic);
  MIRAGE_APPLY(r, goal_reached_topic, c.ros.goal_reached_topic);
  MIRAGE_APPLY(r, odom_frame, c.ros.odom_frame);
  MIRAGE_APPLY(r, laser_x, c.ros.laser_mount.x);
  MIRAGE_APPLY(r, laser_y, c.ros.laser_mount.y);
  MIRAGE_APPLY(r, laser_yaw, c.ros.laser_mount.yaw);

  const pb::Ros2RobotConfig& r2 = m.ros2();
  MIRAGE_APPLY(r2, namespace_, c.ros2.ns);
  MIRAGE_APPLY(r2, scan_topic, c.ros2.scan_topic);
  MIRAGE_APPLY(r2, odom_topic, c.ros2.odom_topic);
  MIRAGE_APPLY(r2, goal_topic, c.ros2.goal_topic);
  MIRAGE_APPLY(r2, cmd_vel_topic, c.ros2.cmd_vel_topic);
  MIRAGE_APPLY(r2, goal_reached_topic, c.ros2.goal_reached_topic);
  MIRAGE_APPLY(r2, cmd_vel_stamped, c.ros2.cmd_vel_stamped);
  MIRAGE_APPLY(r2, cmd_vel_frame, c.ros2.cmd_vel_frame);
  MIRAGE_APPLY(r2, odom_frame, c.ros2.odom_frame);
  MIRAGE_APPLY(r2, laser_x, c.ros2.laser_mount.x);
  MIRAGE_APPLY(r2, laser_y, c.ros2.laser_mount.y);
  MIRAGE_APPLY(r2, laser_yaw, c.ros2.laser_mount.yaw);
  MIRAGE_APPLY(r2, domain_id, c.ros2.domain_id);

  MIRAGE_APPLY(m.log(), level, c.log_level);
  c.log_json = m.log().format() == pb::LogConfig::FORMAT_JSON;
  if (absl::Status v = c.Validate(); !v.ok()) return proto_convert::ConfigError(name, v.message());
  return c;
}

absl::StatusOr<BridgeSettings> LoadBridgeConfig(const std::string& path) {
  if (path.empty()) return ParseBridgeConfig("", "built-in defaults");
  absl::StatusOr<std::string> text = common::ReadFile(path);
  if (!text.ok()) return text.status();
  return ParseBridgeConfig(*text, path);
}

}  // namespace mirage::robot_bridge
