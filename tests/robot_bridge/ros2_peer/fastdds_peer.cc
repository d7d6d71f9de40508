#include "tests/robot_bridge/ros2_peer/fastdds_peer.h"

#include <cmath>
#include <cstdint>
#include <thread>
#include <utility>

#include <fastdds/dds/core/status/PublicationMatchedStatus.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "absl/strings/str_cat.h"
#include "ros2_msgsPubSubTypes.h"

namespace mirage::robot_bridge::ros2_peer {
namespace {

// How long the goal writer's match count must hold still before the goal is sent.
constexpr auto kMatchesSettled = std::chrono::milliseconds(500);

namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;
using geometry_msgs::msg::dds_::PoseStamped_;
using geometry_msgs::msg::dds_::Twist_;
using geometry_msgs::msg::dds_::TwistStamped_;

// ROS 2's QoS (ros2/rmw qos_profiles.h) on a Fast DDS endpoint: always KEEP_LAST.
template <typename Qos>
Qos EndpointQos(Qos q, bool reliable, bool transient_local, int32_t depth) {
  q.reliability().kind =
      reliable ? dds::RELIABLE_RELIABILITY_QOS : dds::BEST_EFFORT_RELIABILITY_QOS;
  q.durability().kind =
      transient_local ? dds::TRANSIENT_LOCAL_DURABILITY_QOS : dds::VOLATILE_DURABILITY_QOS;
  q.history().kind = dds::KEEP_LAST_HISTORY_QOS;
  q.history().depth = depth;
  return q;
}

dds::DataWriterQos WriterQos(bool reliable, bool transient_local, int32_t depth) {
  return EndpointQos(dds::DATAWRITER_QOS_DEFAULT, reliable, transient_local, depth);
}

dds::DataReaderQos ReaderQos(bool reliable, bool transient_local, int32_t depth) {
  return EndpointQos(dds::DATAREADER_QOS_DEFAULT, reliable, transient_local, depth);
}

// The wall clock (CLOCK_REALTIME) as a ROS 2 Time, as rclcpp's system clock stamps.
builtin_interfaces::msg::dds_::Time_ StampNow() {
  const int64_t ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                         std::chrono::system_clock::now().time_since_epoch())
                         .count();
  builtin_interfaces::msg::dds_::Time_ t;
  t.sec(static_cast<int32_t>(ns / 1000000000));
  t.nanosec(static_cast<uint32_t>(ns % 1000000000));
  return t;
}

CmdVel FromTwist(const Twist_& t) {
  CmdVel c;
  c.linear[0] = t.linear().x();
  c.linear[1] = t.linear().y();
  c.linear[2] = t.linear().z();
  c.angular[0] = t.angular().x();
  c.angular[1] = t.angular().y();
  c.angular[2] = t.angular().z();
  return c;
}

// Every sample 'reader' holds, taken (so none is seen twice); invalid ones (disposals) skipped.
template <typename Msg, typename F>
void TakeAll(dds::DataReader* reader, F&& on_sample) {
  Msg msg;
  dds::SampleInfo info;
  while (reader->take_next_sample(&msg, &info) == ReturnCode_t::RETCODE_OK) {
    if (info.valid_data) on_sample(msg);
  }
}

}  // namespace

// Takes what arrived as soon as it arrives (on Fast DDS's receive thread), so the peer times
// a stop by the sample's arrival, not by the next simulation period.
class FastDdsPeer::Listener : public dds::DataReaderListener {
 public:
  explicit Listener(std::function<void(dds::DataReader*)> on_data) : on_data_(std::move(on_data)) {}
  void on_data_available(dds::DataReader* reader) override { on_data_(reader); }

 private:
  const std::function<void(dds::DataReader*)> on_data_;
};

FastDdsPeer::FastDdsPeer(const FastDdsPeerOptions& options, OnCmdVel on_cmd_vel,
                         OnGoalReached on_goal_reached)
    : options_(options) {
  const bool stamped = options.cmd_vel_stamped;
  cmd_listener_ =
      std::make_unique<Listener>([stamped, f = std::move(on_cmd_vel)](dds::DataReader* r) {
        if (stamped) {
          TakeAll<TwistStamped_>(r, [&f](const TwistStamped_& m) { f(FromTwist(m.twist())); });
        } else {
          TakeAll<Twist_>(r, [&f](const Twist_& m) { f(FromTwist(m)); });
        }
      });
  reached_listener_ =
      std::make_unique<Listener>([this, f = std::move(on_goal_reached)](dds::DataReader* r) {
        TakeAll<PoseStamped_>(r, [this, &f](const PoseStamped_& m) {
          f(m.pose().position().x(), m.pose().position().y(), SentByUs(m));
        });
      });
}

FastDdsPeer::~FastDdsPeer() {
  if (participant_ == nullptr) return;
  participant_->delete_contained_entities();
  dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

absl::StatusOr<std::unique_ptr<FastDdsPeer>> FastDdsPeer::Create(const FastDdsPeerOptions& options,
                                                                 OnCmdVel on_cmd_vel,
                                                                 OnGoalReached on_goal_reached) {
  dds::DomainParticipantFactory* factory = dds::DomainParticipantFactory::get_instance();
  // Fast DDS reads $FASTRTPS_DEFAULT_PROFILES_FILE lazily: without this the default QoS below
  // is the built-in one (every interface, multicast), not the loopback profile's.
  if (factory->load_profiles() != ReturnCode_t::RETCODE_OK) {
    return absl::UnavailableError(
        "Fast DDS could not load its XML profiles "
        "(FASTRTPS_DEFAULT_PROFILES_FILE)");
  }
  dds::DomainParticipantQos qos = factory->get_default_participant_qos();
  if (qos.transport().use_builtin_transports && !options.allow_default_transport) {
    return absl::FailedPreconditionError(
        "the default participant profile keeps Fast DDS's built-in transports (every interface): "
        "FASTRTPS_DEFAULT_PROFILES_FILE must name a profile with is_default_profile=\"true\" and "
        "useBuiltinTransports false (tests/robot_bridge/ros2/fastdds_loopback.xml)");
  }
  qos.name("ros2_fastdds_peer");
  // As rmw_fastrtps: its graph cache only lists participants that carry an enclave.
  static constexpr char kUserData[] = "enclave=/;";
  qos.user_data().data_vec(
      std::vector<eprosima::fastrtps::rtps::octet>(kUserData, kUserData + sizeof(kUserData) - 1));
  std::unique_ptr<FastDdsPeer> peer(
      new FastDdsPeer(options, std::move(on_cmd_vel), std::move(on_goal_reached)));
  peer->participant_ = factory->create_participant(options.domain, qos);
  if (peer->participant_ == nullptr) {
    return absl::UnavailableError(absl::StrCat("Fast DDS could not join domain ", options.domain));
  }
  if (absl::Status s = peer->CreateEndpoints(); !s.ok()) return s;
  return peer;
}

absl::Status FastDdsPeer::CreateEndpoints() {
  dds::DomainParticipant* p = participant_;
  // One TypeSupport per type: Fast DDS refuses a second registration of a name by another one.
  const dds::TypeSupport scan_type(new sensor_msgs::msg::dds_::LaserScan_PubSubType());
  const dds::TypeSupport odom_type(new nav_msgs::msg::dds_::Odometry_PubSubType());
  const dds::TypeSupport pose_type(new geometry_msgs::msg::dds_::PoseStamped_PubSubType());
  const dds::TypeSupport cmd_type(options_.cmd_vel_stamped
                                      ? static_cast<dds::TopicDataType*>(
                                            new geometry_msgs::msg::dds_::TwistStamped_PubSubType())
                                      : new geometry_msgs::msg::dds_::Twist_PubSubType());
  for (const dds::TypeSupport* t : {&scan_type, &odom_type, &pose_type, &cmd_type}) {
    if (t->register_type(p) != ReturnCode_t::RETCODE_OK) {
      return absl::UnavailableError(absl::StrCat("Fast DDS type ", t->get_type_name()));
    }
  }
  struct Wanted {
    const std::string& name;
    const dds::TypeSupport& type;
    dds::Topic* topic;
  } topics[] = {{options_.scan, scan_type, nullptr},
                {options_.odom, odom_type, nullptr},
                {options_.goal, pose_type, nullptr},
                {options_.cmd_vel, cmd_type, nullptr},
                {options_.goal_reached, pose_type, nullptr}};
  for (Wanted& t : topics) {
    t.topic = p->create_topic(t.name, t.type.get_type_name(), dds::TOPIC_QOS_DEFAULT);
    if (t.topic == nullptr) return absl::UnavailableError(absl::StrCat("Fast DDS topic ", t.name));
  }
  dds::Publisher* pub = p->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
  dds::Subscriber* sub = p->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
  if (pub == nullptr || sub == nullptr) return absl::UnavailableError("Fast DDS publisher");
  // Sensor data (best effort, depth 5, volatile; reliable when asked); odometry reliable, depth 10;
  // the goal as RViz2's goal tool (reliable, volatile) or latched.
  scan_writer_ =
      pub->create_datawriter(topics[0].topic, WriterQos(options_.scan_reliable, false, 5));
  odom_writer_ = pub->create_datawriter(topics[1].topic, WriterQos(true, false, 10));
  goal_writer_ =
      pub->create_datawriter(topics[2].topic, options_.latched_goal ? WriterQos(true, true, 1)
                                                                    : WriterQos(true, false, 5));
  // The bridge's cmd_vel (reliable, volatile) and goal_reached (reliable, latched).
  dds::DataReader* cmd_reader =
      sub->create_datareader(topics[3].topic, ReaderQos(true, false, 10), cmd_listener_.get());
  dds::DataReader* reached_reader =
      sub->create_datareader(topics[4].topic, ReaderQos(true, true, 1), reached_listener_.get());
  if (scan_writer_ == nullptr || odom_writer_ == nullptr || goal_writer_ == nullptr ||
      cmd_reader == nullptr || reached_reader == nullptr) {
    return absl::UnavailableError("Fast DDS refused a DataWriter or DataReader (its QoS)");
  }
  return absl::OkStatus();
}

absl::Status FastDdsPeer::WaitForGoalReader(std::chrono::milliseconds timeout,
                                            const std::function<bool()>& keep_going) {
  using std::chrono::steady_clock;
  const auto deadline = steady_clock::now() + timeout;
  int32_t count = 0;
  steady_clock::time_point since = steady_clock::now();
  while (steady_clock::now() < deadline) {
    if (!keep_going()) return absl::CancelledError("stopped while waiting for a goal reader");
    dds::PublicationMatchedStatus status;
    if (goal_writer_->get_publication_matched_status(status) == ReturnCode_t::RETCODE_OK &&
        status.current_count != count) {
      count = status.current_count;
      since = steady_clock::now();
    }
    // Every reader of the bridge matched (the count has settled): a volatile sample goes only
    // to the readers matched when it is written, so one sent after the first match alone could
    // reach a best-effort reader that drops it, and miss the reliable one.
    if (count > 0 && steady_clock::now() - since >= kMatchesSettled) return absl::OkStatus();
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return absl::DeadlineExceededError(absl::StrCat("no reader of ", options_.goal, " within ",
                                                  static_cast<double>(timeout.count()) / 1000.0,
                                                  " s"));
}

bool FastDdsPeer::SentByUs(const PoseStamped_& reached) {
  std::lock_guard<std::mutex> lock(goal_mutex_);
  for (const eprosima::fastrtps::Time_t& t : sent_stamps_) {
    if (reached.header().stamp().sec() == t.seconds &&
        reached.header().stamp().nanosec() == t.nanosec) {
      return true;
    }
  }
  return false;
}

void FastDdsPeer::PublishGoal(double x, double y) {
  std::lock_guard<std::mutex> lock(goal_mutex_);
  eprosima::fastrtps::Time_t::now(goal_time_);
  sent_stamps_.push_back(goal_time_);
  PoseStamped_& goal = goal_.emplace();
  goal.header().stamp().sec(goal_time_.seconds);
  goal.header().stamp().nanosec(goal_time_.nanosec);
  goal.header().frame_id(options_.odom_frame);
  goal.pose().position().x(x);
  goal.pose().position().y(y);
  goal.pose().orientation().w(1.0);
  goal_writer_->write_w_timestamp(&goal, dds::HANDLE_NIL, goal_time_);
}

void FastDdsPeer::PublishScan(const geometry::LidarSpec& spec, const std::vector<float>& ranges,
                              double scan_time) {
  scan_.header().stamp(StampNow());
  scan_.header().frame_id(options_.laser_frame);
  scan_.angle_min(static_cast<float>(spec.angle_min));
  scan_.angle_max(static_cast<float>(spec.AngleMax()));
  scan_.angle_increment(static_cast<float>(spec.angle_increment));
  scan_.time_increment(0.0f);
  scan_.scan_time(static_cast<float>(scan_time));
  scan_.range_min(static_cast<float>(spec.range_min));
  scan_.range_max(static_cast<float>(spec.range_max));
  scan_.ranges() = ranges;
  scan_writer_->write(&scan_);
}

void FastDdsPeer::PublishOdometry(const sim::Observation& obs) {
  odom_.header().stamp(StampNow());
  odom_.header().frame_id(options_.odom_frame);
  odom_.child_frame_id(options_.base_frame);
  odom_.pose().pose().position().x(obs.pose.x);
  odom_.pose().pose().position().y(obs.pose.y);
  odom_.pose().pose().orientation().z(std::sin(obs.pose.yaw / 2.0));
  odom_.pose().pose().orientation().w(std::cos(obs.pose.yaw / 2.0));
  odom_.twist().twist().linear().x(obs.velocity.v);
  odom_.twist().twist().angular().z(obs.velocity.w);
  odom_writer_->write(&odom_);
}

}  // namespace mirage::robot_bridge::ros2_peer
