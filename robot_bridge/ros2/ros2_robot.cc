#include "robot_bridge/ros2/ros2_robot.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <deque>
#include <thread>
#include <utility>

#include "absl/strings/str_cat.h"
#include "core/common/quote.h"
#include "logging/logging.h"
#include "robot_bridge/readings_inbox.h"
#include "robot_bridge/ros2/dds_participant.h"
#include "robot_bridge/ros2/ros2_convert.h"
#include "robot_bridge/ros2/ros2_names.h"
#include "robot_bridge/scan_convert.h"
#include "robot_bridge/warn_throttle.h"

namespace mirage::robot_bridge {
namespace {

using Clock = std::chrono::steady_clock;
using ros2::DdsParticipant;
using ros2::EndpointQos;

constexpr size_t kRecentGoalKeys = 16;  // (writer, source time) of goals seen, to drop repeats
constexpr double kWaitSlice = 0.02;     // WaitUntil checks for a stop this often (seconds)
enum WarnKind { kWarnScan, kWarnOdom, kWarnGoal, kWarnCommand, kWarnWrite, kWarnKinds };

double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

// A goal as it came, kept to be published back on goal_reached.
struct StoredGoal {
  builtin_interfaces_msg_dds__Time_ stamp{};
  std::string frame;
  geometry_msgs_msg_dds__Pose_ pose{};
};

}  // namespace

absl::Status Ros2RobotOptions::Validate() const {
  if (ns.empty() || ns.front() != '/') {
    return absl::InvalidArgumentError(
        absl::StrCat("ros2 option namespace '", ns, "' must be absolute (\"/\" or \"/a/b\")"));
  }
  if (ns != "/") {
    if (absl::StatusOr<std::string> n = ros2::FullyQualifiedName(ns); !n.ok()) {
      return absl::InvalidArgumentError(
          absl::StrCat("ros2 option namespace: ", n.status().message()));
    }
  }
  for (const auto& [field, topic] :
       {std::pair<const char*, const std::string*>{"scan_topic", &scan_topic},
        {"odom_topic", &odom_topic},
        {"goal_topic", &goal_topic},
        {"cmd_vel_topic", &cmd_vel_topic},
        {"goal_reached_topic", &goal_reached_topic}}) {
    if (absl::StatusOr<std::string> n = ros2::DdsTopicName(*topic, ns); !n.ok()) {
      return absl::InvalidArgumentError(
          absl::StrCat("ros2 option ", field, ": ", n.status().message()));
    }
  }
  if (!std::isfinite(laser_mount.x) || !std::isfinite(laser_mount.y) ||
      !std::isfinite(laser_mount.yaw)) {
    return absl::InvalidArgumentError("ros2 option laser_mount must be finite");
  }
  if (domain_id < -1 || domain_id > 232) {
    return absl::InvalidArgumentError(absl::StrCat(
        "ros2 option domain_id must be in [0, 232], or -1 for ROS_DOMAIN_ID; got ", domain_id));
  }
  if (cmd_vel_stamped && cmd_vel_frame.empty()) {
    return absl::InvalidArgumentError("ros2 option cmd_vel_frame must be set for stamped cmd_vel");
  }
  return absl::OkStatus();
}

struct Ros2Robot::Impl {
  Impl(const Ros2RobotOptions& o, DdsParticipant p)
      : options(o), start(Clock::now()), participant(std::move(p)) {}

  double Now() const { return Seconds(Clock::now() - start); }

  // A warning of 'kind' unless one was logged in the last 5 s (then counted).
  void Warn(int kind, const std::string& message) {
    int64_t suppressed = 0;
    if (!warnings.Admit(kind, Now(), &suppressed)) return;
    logging::Warn(message, {{"domain", static_cast<int64_t>(topics.domain)},
                            {"suppressed_since_last", suppressed}});
  }

  absl::Status FrameProblem(const char* frame) const {
    const std::string f = frame != nullptr ? frame : "";
    if (options.odom_frame.empty() || SameFrame(f, options.odom_frame)) return absl::OkStatus();
    // The robot's strings are quoted and cut (a frame id may be any length on the wire).
    return absl::InvalidArgumentError(absl::StrCat("frame ", common::QuoteForMessage(f),
                                                   " is not the odometry frame '",
                                                   options.odom_frame, "'"));
  }

  absl::Status CreateEndpoints();
  void ReceiveLoop();
  void OnScan(const sensor_msgs_msg_dds__LaserScan_& msg);
  void OnOdometry(const nav_msgs_msg_dds__Odometry_& msg);
  void OnGoal(const geometry_msgs_msg_dds__PoseStamped_& msg, const dds_sample_info_t& info);
  void Publish(const robot::Twist& cmd);

  const Ros2RobotOptions options;
  const Clock::time_point start;
  DdsParticipant participant;
  Topics topics;
  // Goals: reliable + volatile (RViz2's and other reliable writers, retransmitted when the
  // writer saw us before we saw it), best effort + volatile (best-effort writers), reliable +
  // transient local (a latched goal sent before we joined).
  dds_entity_t scan_reader = 0, odom_reader = 0, goal_readers[3] = {0, 0, 0};
  dds_entity_t cmd_writer = 0, reached_writer = 0;
  dds_entity_t waitset = 0, guard = 0;
  std::thread receiver;
  std::atomic<bool> stop_requested{false};

  planning::Scan scan_buffer;  // receive thread only: converted into, then swapped in

  WarnThrottle warnings{kWarnKinds};

  // Receive thread only: (writer, source time) of the goals seen, to drop repeats.
  std::deque<std::pair<dds_instance_handle_t, dds_time_t>> recent_goal_keys;

  ReadingsInbox<StoredGoal> inbox;
};

absl::Status Ros2Robot::Impl::CreateEndpoints() {
  struct Endpoint {
    const std::string* name;
    std::string* dds_name;
  };
  for (const Endpoint& e :
       {Endpoint{&options.scan_topic, &topics.scan}, Endpoint{&options.odom_topic, &topics.odom},
        Endpoint{&options.goal_topic, &topics.goal},
        Endpoint{&options.cmd_vel_topic, &topics.cmd_vel},
        Endpoint{&options.goal_reached_topic, &topics.goal_reached}}) {
    absl::StatusOr<std::string> n = ros2::DdsTopicName(*e.name, options.ns);
    if (!n.ok()) return n.status();
    *e.dds_name = *n;
  }
  DdsParticipant& p = participant;
  absl::StatusOr<dds_entity_t> scan_t = p.Topic(&sensor_msgs_msg_dds__LaserScan__desc, topics.scan);
  absl::StatusOr<dds_entity_t> odom_t = p.Topic(&nav_msgs_msg_dds__Odometry__desc, topics.odom);
  absl::StatusOr<dds_entity_t> goal_t =
      p.Topic(&geometry_msgs_msg_dds__PoseStamped__desc, topics.goal);
  absl::StatusOr<dds_entity_t> cmd_t =
      p.Topic(options.cmd_vel_stamped ? &geometry_msgs_msg_dds__TwistStamped__desc
                                      : &geometry_msgs_msg_dds__Twist__desc,
              topics.cmd_vel);
  absl::StatusOr<dds_entity_t> reached_t =
      p.Topic(&geometry_msgs_msg_dds__PoseStamped__desc, topics.goal_reached);
  for (const auto* t : {&scan_t, &odom_t, &goal_t, &cmd_t, &reached_t}) {
    if (!t->ok()) return t->status();
  }
  absl::StatusOr<dds_entity_t> endpoints[] = {
      p.Reader(*scan_t, EndpointQos::SensorData(1)), p.Reader(*odom_t, EndpointQos::SensorData(1)),
      p.Reader(*goal_t, EndpointQos::Reliable(5)),   p.Reader(*goal_t, EndpointQos::SensorData(5)),
      p.Reader(*goal_t, EndpointQos::Latched()),     p.Writer(*cmd_t, EndpointQos::Reliable(1)),
      p.Writer(*reached_t, EndpointQos::Latched())};
  for (const auto& e : endpoints) {
    if (!e.ok()) return e.status();
  }
  scan_reader = *endpoints[0];
  odom_reader = *endpoints[1];
  for (int i = 0; i < 3; ++i) goal_readers[i] = *endpoints[2 + i];
  cmd_writer = *endpoints[5];
  reached_writer = *endpoints[6];

  waitset = dds_create_waitset(p.handle());
  guard = dds_create_guardcondition(p.handle());
  if (waitset < 0) return ros2::DdsError("DDS waitset", waitset);
  if (guard < 0) return ros2::DdsError("DDS guard condition", guard);
  if (dds_return_t rc = dds_waitset_attach(waitset, guard, 0); rc < 0) {
    return ros2::DdsError("DDS waitset attach", rc);
  }
  for (dds_entity_t reader :
       {scan_reader, odom_reader, goal_readers[0], goal_readers[1], goal_readers[2]}) {
    const dds_entity_t cond = dds_create_readcondition(reader, DDS_ANY_STATE);
    if (cond < 0) return ros2::DdsError("DDS read condition", cond);
    if (dds_return_t rc = dds_waitset_attach(waitset, cond, reader); rc < 0) {
      return ros2::DdsError("DDS waitset attach", rc);
    }
  }
  return absl::OkStatus();
}

void Ros2Robot::Impl::ReceiveLoop() {
  dds_attach_t triggered[8];
  while (!stop_requested.load()) {
    const dds_return_t n = dds_waitset_wait(waitset, triggered, 8, DDS_MSECS(100));
    if (n < 0) {
      Warn(kWarnWrite, absl::StrCat("ros2: waiting for messages failed: ", dds_strretcode(n)));
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      continue;
    }
    ros2::TakeEach<sensor_msgs_msg_dds__LaserScan_>(
        scan_reader, [this](const auto& m, const dds_sample_info_t&) { OnScan(m); });
    ros2::TakeEach<nav_msgs_msg_dds__Odometry_>(
        odom_reader, [this](const auto& m, const dds_sample_info_t&) { OnOdometry(m); });
    for (dds_entity_t reader : goal_readers) {
      ros2::TakeEach<geometry_msgs_msg_dds__PoseStamped_>(
          reader, [this](const auto& m, const dds_sample_info_t& si) { OnGoal(m, si); });
    }
  }
}

void Ros2Robot::Impl::OnScan(const sensor_msgs_msg_dds__LaserScan_& msg) {
  const double now = Now();
  absl::Status s = ros2::ScanFromMessage(msg, options.laser_mount, &scan_buffer);
  if (!s.ok()) {
    inbox.Count(&BackendStats::dropped_scans);
    Warn(kWarnScan, absl::StrCat("ros2: dropped a LaserScan on ", topics.scan, ": ", s.message()));
    return;
  }
  inbox.PutScan(now, &scan_buffer);
}

void Ros2Robot::Impl::OnOdometry(const nav_msgs_msg_dds__Odometry_& msg) {
  const double now = Now();
  geometry::Pose2 pose;
  robot::Twist velocity;
  absl::Status s = FrameProblem(msg.header.frame_id);
  if (s.ok()) s = ros2::OdometryFromMessage(msg, &pose, &velocity);
  if (!s.ok()) {
    inbox.Count(&BackendStats::dropped_odometry);
    Warn(kWarnOdom, absl::StrCat("ros2: dropped an Odometry on ", topics.odom, ": ", s.message()));
    return;
  }
  inbox.PutOdometry(OdometryReading{now, pose, velocity});
}

void Ros2Robot::Impl::OnGoal(const geometry_msgs_msg_dds__PoseStamped_& msg,
                             const dds_sample_info_t& info) {
  const geometry_msgs_msg_dds__Point_& p = msg.pose.position;
  // A goal reaches every reader its writer matches: the same writer and source time is the
  // same sample, taken (or refused) once.
  const std::pair<dds_instance_handle_t, dds_time_t> key{info.publication_handle,
                                                         info.source_timestamp};
  if (std::find(recent_goal_keys.begin(), recent_goal_keys.end(), key) != recent_goal_keys.end()) {
    inbox.Count(&BackendStats::duplicate_goals);
    return;
  }
  recent_goal_keys.push_back(key);
  if (recent_goal_keys.size() > kRecentGoalKeys) recent_goal_keys.pop_front();
  absl::Status s = FrameProblem(msg.header.frame_id);
  if (s.ok() && (!std::isfinite(p.x) || !std::isfinite(p.y))) {
    s = absl::InvalidArgumentError("non-finite position");
  }
  if (!s.ok()) {
    inbox.Count(&BackendStats::dropped_goals);
    Warn(kWarnGoal, absl::StrCat("ros2: refused a goal on ", topics.goal, ": ", s.message(),
                                 " (goals must be given in the odometry frame)"));
    return;
  }
  const uint64_t sequence = inbox.PutGoal(
      {p.x, p.y}, StoredGoal{msg.header.stamp,
                             msg.header.frame_id != nullptr ? msg.header.frame_id : "", msg.pose});
  logging::Info("ros2: new goal", {{"sequence", sequence}, {"x", p.x}, {"y", p.y}});
}

void Ros2Robot::Impl::Publish(const robot::Twist& cmd) {
  dds_return_t rc = 0;
  if (options.cmd_vel_stamped) {
    geometry_msgs_msg_dds__TwistStamped_ msg{};
    msg.header.stamp = ros2::StampNow();
    msg.header.frame_id = const_cast<char*>(options.cmd_vel_frame.c_str());
    msg.twist = ros2::TwistMessage(cmd);
    rc = dds_write(cmd_writer, &msg);
  } else {
    const geometry_msgs_msg_dds__Twist_ msg = ros2::TwistMessage(cmd);
    rc = dds_write(cmd_writer, &msg);
  }
  if (rc < 0) {
    Warn(kWarnWrite,
         absl::StrCat("ros2: writing ", topics.cmd_vel, " failed: ", dds_strretcode(rc)));
  }
}

absl::StatusOr<std::unique_ptr<Ros2Robot>> Ros2Robot::Create(const Ros2RobotOptions& options) {
  if (absl::Status s = options.Validate(); !s.ok()) return s;
  absl::StatusOr<uint32_t> domain = ros2::DomainId(options.domain_id, std::getenv("ROS_DOMAIN_ID"));
  if (!domain.ok()) return domain.status();
  absl::StatusOr<DdsParticipant> participant = DdsParticipant::Create(*domain);
  if (!participant.ok()) return participant.status();
  auto impl = std::make_unique<Impl>(options, *std::move(participant));
  impl->topics.domain = *domain;
  if (absl::Status s = impl->CreateEndpoints(); !s.ok()) return s;
  Impl* p = impl.get();
  p->receiver = std::thread([p] { p->ReceiveLoop(); });
  logging::Info("ros2 robot up", {{"domain", static_cast<int64_t>(p->topics.domain)},
                                  {"namespace", options.ns},
                                  {"scan", p->topics.scan},
                                  {"odom", p->topics.odom},
                                  {"goal", p->topics.goal},
                                  {"cmd_vel", p->topics.cmd_vel},
                                  {"cmd_vel_stamped", options.cmd_vel_stamped},
                                  {"goal_reached", p->topics.goal_reached},
                                  {"odom_frame", options.odom_frame}});
  return std::unique_ptr<Ros2Robot>(new Ros2Robot(std::move(impl)));
}

Ros2Robot::Ros2Robot(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

Ros2Robot::~Ros2Robot() {
  Impl& p = *impl_;
  p.Publish({});
  p.stop_requested = true;
  dds_set_guardcondition(p.guard, true);
  if (p.receiver.joinable()) p.receiver.join();
  // ~DdsParticipant deletes the endpoints; the reliable writer lingers for the zero's ack.
}

std::string Ros2Robot::Name() const {
  return absl::StrCat("ros2:", impl_->options.ns, " (domain ", impl_->topics.domain, ")");
}

double Ros2Robot::Now() { return impl_->Now(); }

absl::Status Ros2Robot::WaitUntil(double t) {
  while (true) {
    if (impl_->stop_requested.load()) return absl::CancelledError("the ROS 2 robot was stopped");
    const double left = t - impl_->Now();
    if (left <= 0.0) return absl::OkStatus();
    std::this_thread::sleep_for(std::chrono::duration<double>(std::min(left, kWaitSlice)));
  }
}

void Ros2Robot::RequestStop() { impl_->stop_requested = true; }

std::optional<ScanReading> Ros2Robot::LatestScan() { return impl_->inbox.LatestScan(); }

std::optional<OdometryReading> Ros2Robot::LatestOdometry() { return impl_->inbox.LatestOdometry(); }

std::optional<GoalReading> Ros2Robot::LatestGoal() { return impl_->inbox.LatestGoal(); }

void Ros2Robot::SendCommand(const robot::Twist& cmd) {
  robot::Twist sent = cmd;
  if (!std::isfinite(cmd.v) || !std::isfinite(cmd.w)) {
    impl_->Warn(kWarnCommand,
                absl::StrCat("ros2: non-finite command (", cmd.v, ", ", cmd.w, ") sent as zero"));
    sent = {};
  }
  impl_->Publish(sent);
  impl_->inbox.Count(&BackendStats::commands);
}

void Ros2Robot::ReportGoalReached(uint64_t sequence) {
  StoredGoal found;
  using Report = ReadingsInbox<StoredGoal>::Report;
  switch (impl_->inbox.GoalToReport(sequence, &found)) {
    case Report::kAlready:
      return;
    case Report::kUnknown:
      logging::Warn("ros2: goal reached is not one of the recent goals; not published",
                    {{"sequence", sequence}});
      return;
    case Report::kPublish:
      break;
  }
  geometry_msgs_msg_dds__PoseStamped_ msg{};
  msg.header.stamp = found.stamp;
  msg.header.frame_id = const_cast<char*>(found.frame.c_str());
  msg.pose = found.pose;
  if (dds_return_t rc = dds_write(impl_->reached_writer, &msg); rc < 0) {
    impl_->Warn(kWarnWrite, absl::StrCat("ros2: writing ", impl_->topics.goal_reached,
                                         " failed: ", dds_strretcode(rc)));
    return;
  }
  logging::Info("ros2: goal reached", {{"sequence", sequence}});
}

const Ros2Robot::Topics& Ros2Robot::topics() const { return impl_->topics; }

Ros2Robot::Stats Ros2Robot::stats() const { return impl_->inbox.stats(); }

}  // namespace mirage::robot_bridge
