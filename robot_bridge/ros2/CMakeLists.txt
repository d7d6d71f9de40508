# The ROS 2 robot backend on DDS (docs/design/ros2_backend.md): ROS 2's wire - its topic and
# type names, XCDR1, its QoS - spoken with Cyclone DDS, so the bridge talks to a ROS 2 robot on
# either RMW without ROS 2 installed. MIRAGE_WITH_ROS2: AUTO (default) builds it when Cyclone
# DDS (cyclonedds-dev) and its IDL compiler (idlc, cyclonedds-tools) are found, ON requires
# them, OFF skips it. Only this folder sees DDS headers.
set(MIRAGE_WITH_ROS2 AUTO CACHE STRING "Build the ROS 2 (DDS) robot backend: AUTO, ON or OFF")
set_property(CACHE MIRAGE_WITH_ROS2 PROPERTY STRINGS AUTO ON OFF)

if(MIRAGE_WITH_ROS2 STREQUAL "OFF")
  message(STATUS "ROS 2 robot backend: off (MIRAGE_WITH_ROS2=OFF)")
  return()
endif()

find_package(CycloneDDS 0.10 CONFIG QUIET)
find_program(MIRAGE_IDLC idlc)
set(_mirage_ros2_missing "")
if(NOT CycloneDDS_FOUND)
  list(APPEND _mirage_ros2_missing "Cyclone DDS (Debian: cyclonedds-dev)")
endif()
if(NOT MIRAGE_IDLC)
  list(APPEND _mirage_ros2_missing "idlc (Debian: cyclonedds-tools)")
endif()
if(_mirage_ros2_missing)
  if(MIRAGE_WITH_ROS2 STREQUAL "ON")
    message(FATAL_ERROR "MIRAGE_WITH_ROS2=ON but not found: ${_mirage_ros2_missing} "
                        "(scripts/install_deps.sh installs them)")
  endif()
  message(STATUS "ROS 2 robot backend: not built (not found: ${_mirage_ros2_missing})")
  return()
endif()
message(STATUS "ROS 2 robot backend: built (Cyclone DDS ${CycloneDDS_VERSION})")

# The message types, compiled from the IDL by idlc in the build (C: a topic descriptor and a
# struct per type). Not idlc_generate(): its INTERFACE library compiles the generated .c into
# every target that links it.
set(_gen ${CMAKE_CURRENT_BINARY_DIR}/cyclone)
add_custom_command(
  OUTPUT ${_gen}/ros2_msgs.c ${_gen}/ros2_msgs.h
  COMMAND ${CMAKE_COMMAND} -E make_directory ${_gen}
  COMMAND ${MIRAGE_IDLC} -l c -x final -o ${_gen} ${CMAKE_CURRENT_SOURCE_DIR}/idl/ros2_msgs.idl
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/idl/ros2_msgs.idl
  COMMENT "idlc: the ROS 2 message types for Cyclone DDS"
  VERBATIM)
add_library(mirage_ros2_msgs STATIC ${_gen}/ros2_msgs.c)
add_library(mirage::ros2_msgs ALIAS mirage_ros2_msgs)
target_include_directories(mirage_ros2_msgs SYSTEM PUBLIC ${_gen})
target_link_libraries(mirage_ros2_msgs PUBLIC CycloneDDS::ddsc)
set_target_properties(mirage_ros2_msgs PROPERTIES POSITION_INDEPENDENT_CODE ON)

# ROS 2's naming (topic names on the wire, namespaces, the domain) and its messages <-> the
# core's types.
# The Ros2Robot backend and the participant with ROS 2's QoS (dds_participant). Users get
# MIRAGE_HAVE_ROS2 defined.
mirage_library(robot_bridge_ros2
  SOURCES
    dds_participant.cc
    ros2_convert.cc
    ros2_names.cc
    ros2_robot.cc
  DEPS mirage::ros2_msgs mirage::robot_bridge_convert mirage::planner_api mirage::logging
       mirage::common absl::status absl::statusor absl::strings Threads::Threads)
target_compile_definitions(mirage_robot_bridge_ros2 INTERFACE MIRAGE_HAVE_ROS2=1)

# The simulated robot on ROS 2 topics: a BARN world in real time behind scan/odom/cmd_vel.
# ros2_sim_node.cc is the node (Ros2SimNode), mirage_ros2_sim.cc its flags.
add_executable(mirage-ros2-sim mirage_ros2_sim.cc ros2_sim_node.cc)
target_link_libraries(mirage-ros2-sim PRIVATE mirage::robot_bridge_ros2
                                              mirage::robot_bridge_realtime_sim CLI11::CLI11)
mirage_set_warnings(mirage-ros2-sim)
