#ifndef MIRAGE_ROBOT_BRIDGE_ROS2_ROS2_NAMES_H_
#define MIRAGE_ROBOT_BRIDGE_ROS2_ROS2_NAMES_H_

#include <cstdint>
#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace mirage::robot_bridge::ros2 {

// ROS 2's naming on the wire (docs/design/ros2_backend.md), as rmw_cyclonedds and rmw_fastrtps
// map it: a topic's DDS name is "rt" + its fully qualified ROS name.

// The fully qualified ROS 2 name of 'name' in namespace 'ns' ("/" or "/a/b"): an absolute name
// ("/scan") stays, a relative one ("scan", "front/scan") goes under the namespace. A name is
// tokens of [A-Za-z_][A-Za-z0-9_]* between single slashes, no trailing slash; "~" (private
// names) is not supported. InvalidArgument naming the name otherwise.
absl::StatusOr<std::string> FullyQualifiedName(absl::string_view name, absl::string_view ns = "/");

// The DDS topic of ROS 2 topic 'name' in 'ns': "/scan" -> "rt/scan", "cmd_vel" in "/jackal" ->
// "rt/jackal/cmd_vel". FullyQualifiedName's errors.
absl::StatusOr<std::string> DdsTopicName(absl::string_view name, absl::string_view ns = "/");

// The DDS domain a ROS 2 node joins: 'configured' when >= 0, else $ROS_DOMAIN_ID ('env', the
// variable's value or nullptr when unset; empty counts as unset), else 0. ROS 2 allows 0-232 (the
// RTPS port formula); InvalidArgument naming the source for anything else or a non-number.
absl::StatusOr<uint32_t> DomainId(int configured, const char* env);

}  // namespace mirage::robot_bridge::ros2

#endif  // MIRAGE_ROBOT_BRIDGE_ROS2_ROS2_NAMES_H_
