#include "robot_bridge/ros2/dds_participant.h"

#include <cstdlib>
#include <memory>
#include <utility>

#include "absl/strings/str_cat.h"

namespace mirage::robot_bridge::ros2 {
namespace {

struct QosDeleter {
  void operator()(dds_qos_t* q) const { dds_delete_qos(q); }
};
using QosPtr = std::unique_ptr<dds_qos_t, QosDeleter>;

QosPtr MakeQos(const EndpointQos& e, bool writer) {
  QosPtr q(dds_create_qos());
  dds_qset_reliability(q.get(), e.reliable ? DDS_RELIABILITY_RELIABLE : DDS_RELIABILITY_BEST_EFFORT,
                       DDS_MSECS(100));
  dds_qset_history(q.get(), DDS_HISTORY_KEEP_LAST, e.depth);
  if (e.transient_local) {
    dds_qset_durability(q.get(), DDS_DURABILITY_TRANSIENT_LOCAL);
    dds_qset_durability_service(q.get(), 0, DDS_HISTORY_KEEP_LAST, e.depth, DDS_LENGTH_UNLIMITED,
                                DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
  } else {
    dds_qset_durability(q.get(), DDS_DURABILITY_VOLATILE);
  }
  if (writer) {
    const dds_data_representation_id_t xcdr1 = DDS_DATA_REPRESENTATION_XCDR1;
    dds_qset_data_representation(q.get(), 1, &xcdr1);
    dds_qset_writer_data_lifecycle(q.get(), false);
  }
  return q;
}

}  // namespace

absl::Status DdsError(const std::string& what, dds_return_t rc) {
  return absl::UnavailableError(absl::StrCat(what, ": ", dds_strretcode(rc)));
}

absl::StatusOr<DdsParticipant> DdsParticipant::Create(uint32_t domain) {
  QosPtr qos(dds_create_qos());
  static constexpr char kUserData[] = "enclave=/;";
  dds_qset_userdata(qos.get(), kUserData, sizeof(kUserData) - 1);
  const dds_entity_t p = dds_create_participant(domain, qos.get(), nullptr);
  if (p < 0) {
    const char* uri = std::getenv("CYCLONEDDS_URI");
    return DdsError(absl::StrCat("Cyclone DDS could not join domain ", domain,
                                 " (CYCLONEDDS_URI: ", uri != nullptr ? uri : "unset", ")"),
                    p);
  }
  return DdsParticipant(p, domain);
}

DdsParticipant::DdsParticipant(DdsParticipant&& other) noexcept
    : participant_(std::exchange(other.participant_, 0)), domain_(other.domain_) {}

DdsParticipant& DdsParticipant::operator=(DdsParticipant&& other) noexcept {
  if (this != &other) {
    if (participant_ > 0) dds_delete(participant_);
    participant_ = std::exchange(other.participant_, 0);
    domain_ = other.domain_;
  }
  return *this;
}

DdsParticipant::~DdsParticipant() {
  if (participant_ > 0) dds_delete(participant_);
}

absl::StatusOr<dds_entity_t> DdsParticipant::Topic(const dds_topic_descriptor_t* desc,
                                                   const std::string& dds_name) {
  const dds_entity_t t = dds_create_topic(participant_, desc, dds_name.c_str(), nullptr, nullptr);
  if (t < 0) return DdsError(absl::StrCat("DDS topic ", dds_name), t);
  return t;
}

absl::StatusOr<dds_entity_t> DdsParticipant::Reader(dds_entity_t topic, const EndpointQos& qos) {
  const dds_entity_t r = dds_create_reader(participant_, topic, MakeQos(qos, false).get(), nullptr);
  if (r < 0) return DdsError("DDS reader", r);
  return r;
}

absl::StatusOr<dds_entity_t> DdsParticipant::Writer(dds_entity_t topic, const EndpointQos& qos) {
  const dds_entity_t w = dds_create_writer(participant_, topic, MakeQos(qos, true).get(), nullptr);
  if (w < 0) return DdsError("DDS writer", w);
  return w;
}

int MatchedCount(dds_entity_t entity, bool is_writer) {
  if (is_writer) {
    dds_publication_matched_status_t st;
    return dds_get_publication_matched_status(entity, &st) == DDS_RETCODE_OK
               ? static_cast<int>(st.current_count)
               : 0;
  }
  dds_subscription_matched_status_t st;
  return dds_get_subscription_matched_status(entity, &st) == DDS_RETCODE_OK
             ? static_cast<int>(st.current_count)
             : 0;
}

}  // namespace mirage::robot_bridge::ros2
