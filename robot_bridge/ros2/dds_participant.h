#ifndef MIRAGE_ROBOT_BRIDGE_ROS2_DDS_PARTICIPANT_H_
#define MIRAGE_ROBOT_BRIDGE_ROS2_DDS_PARTICIPANT_H_

// A ROS 2 node's presence on DDS (Cyclone DDS's C API): its participant, and topics, readers and
// writers with the QoS ROS 2 nodes use (docs/bridge.md, "ROS 2"). Used by the ROS 2 backend and
// mirage-ros2-sim.

#include <dds/dds.h>

#include <cstdint>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"

namespace mirage::robot_bridge::ros2 {

// The QoS of one endpoint, as ROS 2's profiles set them (rmw/qos_profiles.h).
struct EndpointQos {
  bool reliable = true;          // RELIABLE, else BEST_EFFORT
  bool transient_local = false;  // TRANSIENT_LOCAL (latched), else VOLATILE
  int depth = 10;                // KEEP_LAST depth

  // rmw_qos_profile_sensor_data: BEST_EFFORT, VOLATILE, KEEP_LAST 5. A best-effort reader
  // matches best-effort and reliable writers alike.
  static EndpointQos SensorData(int depth = 5) { return {false, false, depth}; }
  // rmw_qos_profile_default: RELIABLE, VOLATILE, KEEP_LAST 10.
  static EndpointQos Reliable(int depth = 10) { return {true, false, depth}; }
  // A latched topic (ROS 2's transient local): RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 1. Its
  // writer keeps the last sample for readers that join later; its reader does not match
  // volatile writers.
  static EndpointQos Latched() { return {true, true, 1}; }
};

// One DDS domain participant, owned: deleting it deletes every entity made through it.
// Move-only. Thread-safe as Cyclone's API is.
class DdsParticipant {
 public:
  // Joins 'domain' (ROS_DOMAIN_ID's value) with the USER_DATA a ROS 2 participant carries
  // ("enclave=/;", which ROS 2's graph tools look for). Unavailable with Cyclone's reason when it
  // cannot start (a bad CYCLONEDDS_URI, no usable network interface).
  static absl::StatusOr<DdsParticipant> Create(uint32_t domain);
  DdsParticipant(DdsParticipant&& other) noexcept;
  DdsParticipant& operator=(DdsParticipant&& other) noexcept;
  DdsParticipant(const DdsParticipant&) = delete;
  DdsParticipant& operator=(const DdsParticipant&) = delete;
  ~DdsParticipant();

  dds_entity_t handle() const { return participant_; }
  uint32_t domain() const { return domain_; }

  // The topic 'dds_name' ("rt/scan") of type 'desc' (its ROS 2 type name).
  absl::StatusOr<dds_entity_t> Topic(const dds_topic_descriptor_t* desc,
                                     const std::string& dds_name);
  // A reader or writer of 'topic' with 'qos'; writers write XCDR1 (what ROS 2 Humble and Jazzy
  // read and write) and do not dispose on delete (as rmw_cyclonedds).
  absl::StatusOr<dds_entity_t> Reader(dds_entity_t topic, const EndpointQos& qos);
  absl::StatusOr<dds_entity_t> Writer(dds_entity_t topic, const EndpointQos& qos);

 private:
  DdsParticipant(dds_entity_t participant, uint32_t domain)
      : participant_(participant), domain_(domain) {}

  dds_entity_t participant_ = 0;
  uint32_t domain_ = 0;
};

// Takes every sample 'reader' holds, calling on_msg(const Msg&, const dds_sample_info_t&) for
// each with data (loaned: valid only during the call; disposals are skipped).
template <typename Msg, typename F>
void TakeEach(dds_entity_t reader, F&& on_msg) {
  while (true) {
    void* samples[1] = {nullptr};
    dds_sample_info_t info[1];
    const dds_return_t n = dds_take(reader, samples, info, 1, 1);
    if (n <= 0) return;
    if (info[0].valid_data) on_msg(*static_cast<const Msg*>(samples[0]), info[0]);
    dds_return_loan(reader, samples, n);
  }
}

// The number of endpoints matched with 'reader_or_writer' now (0 on error).
int MatchedCount(dds_entity_t reader_or_writer, bool is_writer);

// A DDS error as text: "what: Cyclone's reason".
absl::Status DdsError(const std::string& what, dds_return_t rc);

}  // namespace mirage::robot_bridge::ros2

#endif  // MIRAGE_ROBOT_BRIDGE_ROS2_DDS_PARTICIPANT_H_
