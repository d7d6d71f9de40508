#include "robot_bridge/ros2/ros2_sim_node.h"

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <utility>

#include "absl/strings/str_cat.h"
#include "robot_bridge/ros2/ros2_convert.h"
#include "robot_bridge/ros2/ros2_names.h"

namespace mirage::robot_bridge {
namespace {

using ros2::EndpointQos;

std::atomic<bool> g_stop{false};
static_assert(std::atomic<bool>::is_always_lock_free, "Stop() is called from a signal handler");

}  // namespace

Ros2SimNode::Ros2SimNode(const Ros2SimOptions& options, uint32_t domain,
                         std::unique_ptr<RealtimeSimLoop> loop)
    : options_(options), domain_(domain), loop_(std::move(loop)) {}

Ros2SimNode::~Ros2SimNode() = default;

absl::StatusOr<std::unique_ptr<Ros2SimNode>> Ros2SimNode::Create(const Ros2SimOptions& options) {
  // The names and the domain first: cheap, and no world is loaded for a bad flag.
  absl::StatusOr<uint32_t> domain = ros2::DomainId(options.domain_id, std::getenv("ROS_DOMAIN_ID"));
  if (!domain.ok()) return domain.status();
  Names names;
  for (const auto& [name, out] : {std::pair<const char*, std::string*>{"scan", &names.scan},
                                  {"odom", &names.odom},
                                  {"cmd_vel", &names.cmd_vel},
                                  {"goal_pose", &names.goal}}) {
    absl::StatusOr<std::string> n = ros2::DdsTopicName(name, options.ns);
    if (!n.ok()) {
      return absl::InvalidArgumentError(absl::StrCat("--namespace: ", n.status().message()));
    }
    *out = *n;
  }
  absl::StatusOr<std::unique_ptr<RealtimeSimLoop>> loop = RealtimeSimLoop::Create(options.sim);
  if (!loop.ok()) return loop.status();
  std::unique_ptr<Ros2SimNode> node(new Ros2SimNode(options, *domain, *std::move(loop)));
  node->names_ = std::move(names);
  return node;
}

absl::Status Ros2SimNode::CreateEndpoints() {
  ros2::DdsParticipant& p = *participant_;
  absl::StatusOr<dds_entity_t> scan_t = p.Topic(&sensor_msgs_msg_dds__LaserScan__desc, names_.scan);
  absl::StatusOr<dds_entity_t> odom_t = p.Topic(&nav_msgs_msg_dds__Odometry__desc, names_.odom);
  absl::StatusOr<dds_entity_t> cmd_t =
      p.Topic(options_.cmd_vel_stamped ? &geometry_msgs_msg_dds__TwistStamped__desc
                                       : &geometry_msgs_msg_dds__Twist__desc,
              names_.cmd_vel);
  for (const auto* t : {&scan_t, &odom_t, &cmd_t}) {
    if (!t->ok()) return t->status();
  }
  absl::StatusOr<dds_entity_t> scan_w = p.Writer(
      *scan_t, options_.reliable_scan ? EndpointQos::Reliable(10) : EndpointQos::SensorData(5));
  absl::StatusOr<dds_entity_t> odom_w = p.Writer(*odom_t, EndpointQos::Reliable(10));
  absl::StatusOr<dds_entity_t> cmd_r = p.Reader(*cmd_t, EndpointQos::Reliable(10));
  for (const auto* e : {&scan_w, &odom_w, &cmd_r}) {
    if (!e->ok()) return e->status();
  }
  scan_writer_ = *scan_w;
  odom_writer_ = *odom_w;
  cmd_reader_ = *cmd_r;
  if (options_.publish_goal) {
    absl::StatusOr<dds_entity_t> goal_t =
        p.Topic(&geometry_msgs_msg_dds__PoseStamped__desc, names_.goal);
    if (!goal_t.ok()) return goal_t.status();
    absl::StatusOr<dds_entity_t> goal_w = p.Writer(*goal_t, EndpointQos::Latched());
    if (!goal_w.ok()) return goal_w.status();
    goal_writer_ = *goal_w;
  }
  return absl::OkStatus();
}

void Ros2SimNode::PublishGoal() {
  const sim::BarnWorld& w = loop_->world();
  geometry_msgs_msg_dds__PoseStamped_ goal{};
  goal.header.stamp = ros2::StampNow();
  goal.header.frame_id = const_cast<char*>(options_.odom_frame.c_str());
  goal.pose.position.x = w.goal.x;
  goal.pose.position.y = w.goal.y;
  goal.pose.orientation =
      ros2::QuaternionFromYaw(std::atan2(w.goal.y - w.start.y, w.goal.x - w.start.x));
  dds_write(goal_writer_, &goal);
}

absl::Status Ros2SimNode::Start() {
  absl::StatusOr<ros2::DdsParticipant> p = ros2::DdsParticipant::Create(domain_);
  if (!p.ok()) return p.status();
  participant_.emplace(*std::move(p));
  if (absl::Status s = CreateEndpoints(); !s.ok()) return s;
  if (options_.publish_goal) PublishGoal();
  std::printf(
      "mirage-ros2-sim: world %d at %g Hz, %s sim, domain %u; publishing %s %s%s%s, "
      "listening on %s (%s)\n",
      loop_->world().index, options_.sim.rate_hz,
      proto_convert::DescribeSimModel(options_.sim.sim_model).c_str(), domain_, names_.scan.c_str(),
      names_.odom.c_str(), options_.publish_goal ? " " : "",
      options_.publish_goal ? names_.goal.c_str() : "", names_.cmd_vel.c_str(),
      options_.cmd_vel_stamped ? "TwistStamped" : "Twist");
  std::fflush(stdout);
  return absl::OkStatus();
}

void Ros2SimNode::TakeCommands() {
  const auto take = [this](const geometry_msgs_msg_dds__Twist_& t) {
    loop_->OnCommand({t.linear.x, t.angular.z});
  };
  if (options_.cmd_vel_stamped) {
    ros2::TakeEach<geometry_msgs_msg_dds__TwistStamped_>(
        cmd_reader_, [&take](const auto& m, const dds_sample_info_t&) { take(m.twist); });
  } else {
    ros2::TakeEach<geometry_msgs_msg_dds__Twist_>(
        cmd_reader_, [&take](const auto& m, const dds_sample_info_t&) { take(m); });
  }
}

void Ros2SimNode::PublishReadings(const sim::Observation& obs) {
  const sim::EpisodeConfig& config = loop_->config();
  const builtin_interfaces_msg_dds__Time_ stamp = ros2::StampNow();
  sensor_msgs_msg_dds__LaserScan_ scan{};
  scan.header.stamp = stamp;
  scan.header.frame_id = const_cast<char*>(options_.laser_frame.c_str());
  ros2::ScanToMessage(config.lidar, obs.ranges, &scan);  // dds_write copies
  scan.scan_time = static_cast<float>(config.control_period);
  dds_write(scan_writer_, &scan);
  nav_msgs_msg_dds__Odometry_ odom{};
  odom.header.stamp = stamp;
  odom.header.frame_id = const_cast<char*>(options_.odom_frame.c_str());
  odom.child_frame_id = const_cast<char*>(options_.base_frame.c_str());
  odom.pose.pose.position.x = obs.pose.x;
  odom.pose.pose.position.y = obs.pose.y;
  odom.pose.pose.orientation = ros2::QuaternionFromYaw(obs.pose.yaw);
  odom.twist.twist.linear.x = obs.velocity.v;
  odom.twist.twist.angular.z = obs.velocity.w;
  dds_write(odom_writer_, &odom);
}

absl::Status Ros2SimNode::Run() {
  loop_->Run([] { return !g_stop.load(); }, [this] { TakeCommands(); },
             [this](const sim::Observation& obs) { PublishReadings(obs); });
  return loop_->Report("mirage-ros2-sim");
}

void Ros2SimNode::Stop() { g_stop = true; }

}  // namespace mirage::robot_bridge
