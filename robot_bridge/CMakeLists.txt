# The robot bridge (`mirage-bridge`): a robot's sensors and motors <-> the planning servers.
# Each part adds its library below.

# The control loop (navigation, requests, watchdog, limits, its fixed-memory latency histogram),
# the new link's cycle (pipelined_planning: horizons, the onboard check) and the config file.
mirage_library(robot_bridge_core
  SOURCES
    bridge_config.cc
    control_loop.cc
    latency_histogram.cc
    pipelined_planning.cc
  DEPS mirage::navigation mirage::proto_convert mirage::sim_model mirage::logging
       mirage::service_client mirage::remote mirage::robot_bridge_link)

# The link to the planning servers: round-robin over replicas, retry, backoff, PlanStream sessions,
# the pipelined requests (async_planner) and the simulated robot's simulated network.
mirage_library(robot_bridge_link
  SOURCES
    async_planner.cc
    planner_link.cc
    replica_set.cc
    simulated_network.cc
    stream_session.cc
  DEPS mirage::service_client mirage::grpc_api mirage::sim absl::status absl::statusor absl::strings
       absl::synchronization absl::time)

# The simulated robot: the built-in 2-D simulator on a BARN world as a RobotBackend.
mirage_library(robot_bridge_sim
  SOURCES
    sim_robot.cc
  DEPS mirage::sim mirage::planner_api absl::status absl::statusor absl::strings
       absl::synchronization absl::time Threads::Threads)

# The ROS-free part of the ROS backends' message conversions (both ROS versions use it).
mirage_library(robot_bridge_convert
  SOURCES
    scan_convert.cc
  DEPS mirage::planner_api mirage::geometry absl::status absl::strings)

# A simulated robot behind topics, without the topics: a BARN world stepped in real time with a
# held command (mirage-ros-sim, mirage-ros2-sim and the tests' Fast DDS peer drive it).
mirage_library(robot_bridge_realtime_sim
  SOURCES
    realtime_sim_loop.cc
  DEPS mirage::sim mirage::sim_model absl::status absl::statusor Threads::Threads)

# The ROS 1 robot backend and mirage-ros-sim, when ROS is found (MIRAGE_WITH_ROS).
add_subdirectory(ros)
# The ROS 2 robot backend on DDS, when Cyclone DDS is found (MIRAGE_WITH_ROS2).
add_subdirectory(ros2)

# mirage-bridge: the simulated robot always, ROS 1 and ROS 2 when they were built. bridge_app.cc is the
# process (BridgeApp), bridge_main.cc its flags. The robot's binary draws no pictures (no Cairo):
# `mirage render --trajectory` draws a run from its trajectory file.
add_executable(mirage-bridge bridge_main.cc bridge_app.cc)
target_link_libraries(mirage-bridge PRIVATE mirage::robot_bridge_core mirage::robot_bridge_link
                                            mirage::robot_bridge_sim CLI11::CLI11)
if(TARGET mirage_robot_bridge_ros)
  target_link_libraries(mirage-bridge PRIVATE mirage::robot_bridge_ros)
endif()
if(TARGET mirage_robot_bridge_ros2)
  target_link_libraries(mirage-bridge PRIVATE mirage::robot_bridge_ros2)
endif()
mirage_set_warnings(mirage-bridge)
