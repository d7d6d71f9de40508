#include "robot_bridge/ros/ros_robot.h"

#include <ros/callback_queue.h>
#include <ros/master.h>
#include <ros/names.h>
#include <ros/ros.h>
#include <ros/spinner.h>

#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/Twist.h>
#include <nav_msgs/Odometry.h>
#include <sensor_msgs/LaserScan.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <mutex>
#include <thread>
#include <utility>

#include "absl/strings/str_cat.h"
#include "logging/logging.h"
#include "robot_bridge/ros/ros_convert.h"
#include "robot_bridge/warn_throttle.h"

namespace mirage::robot_bridge {
namespace {

using Clock = std::chrono::steady_clock;

constexpr double kWaitSlice = 0.02;        // WaitUntil checks ros::ok() this often (seconds)
constexpr double kMasterPollPeriod = 0.1;  // seconds between master checks in Create

// One RosRobot at a time per process (ROS 1 has one node per process).
std::mutex g_create_mutex;
bool g_robot_alive = false;
std::string g_node_name;

absl::Status CheckTopic(const char* field, const std::string& name) {
  std::string error;
  if (name.empty() || !ros::names::validate(name, error)) {
    return absl::InvalidArgumentError(
        absl::StrCat("ros option ", field, " '", name, "' is not a valid ROS name: ", error));
  }
  return absl::OkStatus();
}

absl::Status CheckQueue(const char* field, int queue) {
  if (queue < 1 || queue > 1000) {
    return absl::InvalidArgumentError(
        absl::StrCat("ros option ", field, " must be in [1, 1000], got ", queue));
  }
  return absl::OkStatus();
}

double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

}  // namespace

absl::Status RosRobotOptions::Validate() const {
  for (const auto& [field, topic] :
       {std::pair<const char*, const std::string*>{"scan_topic", &scan_topic},
        {"odom_topic", &odom_topic},
        {"goal_topic", &goal_topic},
        {"cmd_vel_topic", &cmd_vel_topic},
        {"goal_reached_topic", &goal_reached_topic}}) {
    if (absl::Status s = CheckTopic(field, *topic); !s.ok()) return s;
  }
  for (const auto& [field, queue] : {std::pair<const char*, int>{"scan_queue", scan_queue},
                                     {"odom_queue", odom_queue},
                                     {"goal_queue", goal_queue},
                                     {"cmd_vel_queue", cmd_vel_queue}}) {
    if (absl::Status s = CheckQueue(field, queue); !s.ok()) return s;
  }
  if (!std::isfinite(laser_mount.x) || !std::isfinite(laser_mount.y) ||
      !std::isfinite(laser_mount.yaw)) {
    return absl::InvalidArgumentError("ros option laser_mount must be finite");
  }
  if (!(master_timeout_s > 0.0 && master_timeout_s <= 600.0)) {
    return absl::InvalidArgumentError(
        absl::StrCat("ros option master_timeout_s must be in (0, 600], got ", master_timeout_s));
  }
  return absl::OkStatus();
}

struct RosRobot::Impl {
  explicit Impl(const RosRobotOptions& o) : options(o), start(Clock::now()) {}

  double Now() const { return Seconds(Clock::now() - start); }

  // A warning of 'kind' unless one was logged in the last 5 s (then counted).
  void Warn(int kind, const std::string& message) {
    int64_t suppressed = 0;
    if (!warnings.Admit(kind, Now(), &suppressed)) return;
    logging::Warn(message,
                  {{"node", ros::this_node::getName()}, {"suppressed_since_last", suppressed}});
  }

  bool InOdomFrame(const std::string& frame) const {
    return options.odom_frame.empty() || SameFrame(frame, options.odom_frame);
  }

  void OnScan(const sensor_msgs::LaserScan::ConstPtr& msg) {
    const double now = Now();
    absl::Status s = ScanFromMessage(*msg, options.laser_mount, &scan_buffer);
    if (!s.ok()) {
      inbox.Count(&BackendStats::dropped_scans);
      Warn(0, absl::StrCat("ros: dropped a LaserScan on ", scan_sub.getTopic(), ": ", s.message()));
      return;
    }
    inbox.PutScan(now, &scan_buffer);
  }

  void OnOdometry(const nav_msgs::Odometry::ConstPtr& msg) {
    const double now = Now();
    geometry::Pose2 pose;
    robot::Twist velocity;
    absl::Status s = InOdomFrame(msg->header.frame_id)
                         ? OdometryFromMessage(*msg, &pose, &velocity)
                         : absl::InvalidArgumentError(absl::StrCat("frame '", msg->header.frame_id,
                                                                   "' is not the odometry frame '",
                                                                   options.odom_frame, "'"));
    if (!s.ok()) {
      inbox.Count(&BackendStats::dropped_odometry);
      Warn(1, absl::StrCat("ros: dropped an Odometry on ", odom_sub.getTopic(), ": ", s.message()));
      return;
    }
    inbox.PutOdometry(OdometryReading{now, pose, velocity});
  }

  void OnGoal(const geometry_msgs::PoseStamped::ConstPtr& msg) {
    const geometry_msgs::Point& p = msg->pose.position;
    std::string problem;
    if (!InOdomFrame(msg->header.frame_id)) {
      problem = absl::StrCat("frame '", msg->header.frame_id, "' is not the odometry frame '",
                             options.odom_frame, "' (goals must be given in it)");
    } else if (!std::isfinite(p.x) || !std::isfinite(p.y)) {
      problem = "non-finite position";
    }
    if (!problem.empty()) {
      inbox.Count(&BackendStats::dropped_goals);
      Warn(2, absl::StrCat("ros: refused a goal on ", goal_sub.getTopic(), ": ", problem));
      return;
    }
    const uint64_t sequence = inbox.PutGoal({p.x, p.y}, msg);
    logging::Info("ros: new goal", {{"sequence", sequence}, {"x", p.x}, {"y", p.y}});
  }

  void Publish(const robot::Twist& cmd) {
    geometry_msgs::Twist msg;
    msg.linear.x = cmd.v;
    msg.angular.z = cmd.w;
    cmd_pub.publish(msg);
  }

  const RosRobotOptions options;
  const Clock::time_point start;

  // ROS objects: the callback queue outlives the subscribers and the spinner that serve it.
  ros::CallbackQueue queue;
  std::unique_ptr<ros::NodeHandle> nh;
  ros::Subscriber scan_sub, odom_sub, goal_sub;
  ros::Publisher cmd_pub, reached_pub;
  std::unique_ptr<ros::AsyncSpinner> spinner;

  planning::Scan scan_buffer;  // spinner thread only: converted into, then swapped in

  WarnThrottle warnings{4};

  ReadingsInbox<geometry_msgs::PoseStamped::ConstPtr> inbox;
};

absl::StatusOr<std::unique_ptr<RosRobot>> RosRobot::Create(const RosRobotOptions& options,
                                                           const std::string& node_name) {
  if (absl::Status s = options.Validate(); !s.ok()) return s;
  std::lock_guard<std::mutex> lock(g_create_mutex);
  if (g_robot_alive) {
    return absl::FailedPreconditionError(
        "a RosRobot exists already in this process (ROS 1: one node per process)");
  }
  if (!ros::isInitialized()) {
    uint32_t flags = 0;
    if (!options.sigint_handler) flags |= ros::init_options::NoSigintHandler;
    try {
      ros::init(options.remappings, node_name, flags);
    } catch (const ros::Exception& e) {
      return absl::InvalidArgumentError(absl::StrCat("ros::init as '", node_name, "': ", e.what()));
    }
    g_node_name = node_name;
  } else if (node_name != g_node_name) {
    return absl::FailedPreconditionError(absl::StrCat(
        "this process is ROS node '", g_node_name, "' already; cannot become '", node_name, "'"));
  }

  // Without a master, roscpp would block in its first registration and retry forever.
  const Clock::time_point deadline =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(
                         std::chrono::duration<double>(options.master_timeout_s));
  while (!ros::master::check()) {
    if (Clock::now() >= deadline) {
      return absl::UnavailableError(absl::StrCat("no ROS master at ", ros::master::getURI(),
                                                 " answered within ", options.master_timeout_s,
                                                 " s (is roscore running there? ROS_MASTER_URI "
                                                 "or the '__master' remapping sets the address)"));
    }
    std::this_thread::sleep_for(std::chrono::duration<double>(kMasterPollPeriod));
  }
  ros::master::setRetryTimeout(ros::WallDuration(options.master_timeout_s));

  auto impl = std::make_unique<Impl>(options);
  Impl* p = impl.get();
  try {
    ros::start();  // the node lives until exit, not only while a NodeHandle does
    p->nh = std::make_unique<ros::NodeHandle>();
    p->nh->setCallbackQueue(&p->queue);
    const ros::TransportHints hints = ros::TransportHints().tcpNoDelay(options.tcp_nodelay);
    p->scan_sub = p->nh->subscribe(options.scan_topic, static_cast<uint32_t>(options.scan_queue),
                                   &Impl::OnScan, p, hints);
    p->odom_sub = p->nh->subscribe(options.odom_topic, static_cast<uint32_t>(options.odom_queue),
                                   &Impl::OnOdometry, p, hints);
    p->goal_sub = p->nh->subscribe(options.goal_topic, static_cast<uint32_t>(options.goal_queue),
                                   &Impl::OnGoal, p, hints);
    p->cmd_pub = p->nh->advertise<geometry_msgs::Twist>(
        options.cmd_vel_topic, static_cast<uint32_t>(options.cmd_vel_queue));
    p->reached_pub = p->nh->advertise<geometry_msgs::PoseStamped>(options.goal_reached_topic, 1,
                                                                  /*latch=*/true);
  } catch (const ros::Exception& e) {
    return absl::InvalidArgumentError(absl::StrCat("ros: ", e.what()));
  }
  if (!p->scan_sub || !p->odom_sub || !p->goal_sub || !p->cmd_pub || !p->reached_pub) {
    return absl::UnavailableError("ros: could not subscribe or advertise (master gone?)");
  }
  p->spinner = std::make_unique<ros::AsyncSpinner>(1, &p->queue);
  p->spinner->start();
  logging::Info("ros robot up", {{"node", ros::this_node::getName()},
                                 {"master", ros::master::getURI()},
                                 {"scan", p->scan_sub.getTopic()},
                                 {"odom", p->odom_sub.getTopic()},
                                 {"goal", p->goal_sub.getTopic()},
                                 {"cmd_vel", p->cmd_pub.getTopic()},
                                 {"goal_reached", p->reached_pub.getTopic()},
                                 {"odom_frame", options.odom_frame}});
  g_robot_alive = true;
  return std::unique_ptr<RosRobot>(new RosRobot(std::move(impl)));
}

RosRobot::RosRobot(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

RosRobot::~RosRobot() {
  Impl& p = *impl_;
  if (ros::ok()) {
    p.Publish({});
    // The message leaves on roscpp's own thread: give it a moment before the publisher goes.
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  p.spinner->stop();
  p.scan_sub.shutdown();
  p.odom_sub.shutdown();
  p.goal_sub.shutdown();
  p.cmd_pub.shutdown();
  p.reached_pub.shutdown();
  p.nh.reset();
  std::lock_guard<std::mutex> lock(g_create_mutex);
  g_robot_alive = false;
}

std::string RosRobot::Name() const { return absl::StrCat("ros:", ros::this_node::getName()); }

double RosRobot::Now() { return impl_->Now(); }

absl::Status RosRobot::WaitUntil(double t) {
  while (true) {
    if (!ros::ok()) return absl::CancelledError("ROS shut down");
    const double left = t - impl_->Now();
    if (left <= 0.0) return absl::OkStatus();
    std::this_thread::sleep_for(std::chrono::duration<double>(std::min(left, kWaitSlice)));
  }
}

std::optional<ScanReading> RosRobot::LatestScan() { return impl_->inbox.LatestScan(); }

std::optional<OdometryReading> RosRobot::LatestOdometry() { return impl_->inbox.LatestOdometry(); }

std::optional<GoalReading> RosRobot::LatestGoal() { return impl_->inbox.LatestGoal(); }

void RosRobot::SendCommand(const robot::Twist& cmd) {
  robot::Twist sent = cmd;
  if (!std::isfinite(cmd.v) || !std::isfinite(cmd.w)) {
    impl_->Warn(3, absl::StrCat("ros: non-finite command (", cmd.v, ", ", cmd.w, ") sent as zero"));
    sent = {};
  }
  impl_->Publish(sent);
  impl_->inbox.Count(&BackendStats::commands);
}

void RosRobot::ReportGoalReached(uint64_t sequence) {
  geometry_msgs::PoseStamped::ConstPtr msg;
  using Report = ReadingsInbox<geometry_msgs::PoseStamped::ConstPtr>::Report;
  switch (impl_->inbox.GoalToReport(sequence, &msg)) {
    case Report::kAlready:
      return;
    case Report::kUnknown:
      logging::Warn("ros: goal reached is not one of the recent goals; not published",
                    {{"sequence", sequence}});
      return;
    case Report::kPublish:
      break;
  }
  impl_->reached_pub.publish(*msg);
  logging::Info("ros: goal reached", {{"sequence", sequence}});
}

RosRobot::Stats RosRobot::stats() const { return impl_->inbox.stats(); }

}  // namespace mirage::robot_bridge
