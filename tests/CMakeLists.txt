include(GoogleTest)

# Shared fixtures and helpers for every test (tests/support/).
add_library(mirage_test_support STATIC
  support/cspace_search.cc
  support/swept_hulls.cc
  support/synthetic_samples.cc
  support/tcp_delay_proxy.cc
  support/temp_dir.cc
  support/test_plans.cc)
add_library(mirage::test_support ALIAS mirage_test_support)
target_include_directories(mirage_test_support PUBLIC ${PROJECT_SOURCE_DIR})
# proto_convert: OpenPlanRequest (open_plan_request.h) builds with proto_convert::ToPlanRequest.
target_link_libraries(mirage_test_support PUBLIC mirage::hallucination mirage::nn
                                                 mirage::proto_convert GTest::gtest)
mirage_set_warnings(mirage_test_support)

# mirage_test(<name> <source> DEPS ...): one gtest binary, its tests registered with CTest.
function(mirage_test name source)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} mirage::test_support GTest::gtest_main
                                        GTest::gmock)
  target_compile_definitions(${name} PRIVATE MIRAGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  mirage_set_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

mirage_test(rng_test core/common/rng_test.cc DEPS mirage::common)
mirage_test(crc32c_test core/common/crc32c_test.cc DEPS mirage::common)
mirage_test(atomic_file_test core/common/atomic_file_test.cc DEPS mirage::common)
mirage_test(quote_test core/common/quote_test.cc DEPS mirage::common)
mirage_test(tcp_delay_proxy_test support/tcp_delay_proxy_test.cc DEPS Threads::Threads)
mirage_test(pose_test core/geometry/pose_test.cc DEPS mirage::geometry)
mirage_test(ray_cast_test core/geometry/ray_cast_test.cc DEPS mirage::geometry)
mirage_test(beam_fan_test core/geometry/beam_fan_test.cc DEPS mirage::geometry)
mirage_test(lidar_spec_test core/geometry/lidar_spec_test.cc DEPS mirage::geometry)
mirage_test(unicycle_test core/robot/unicycle_test.cc DEPS mirage::robot)
mirage_test(exploration_test core/data/exploration_test.cc DEPS mirage::data)
mirage_test(container_file_test core/data/container_file_test.cc DEPS mirage::data)
mirage_test(run_file_test core/data/run_file_test.cc DEPS mirage::data)
mirage_test(sample_file_test core/data/sample_file_test.cc DEPS mirage::data)
mirage_test(plan_window_test core/hallucination/plan_window_test.cc DEPS mirage::hallucination)
mirage_test(swept_footprint_test core/hallucination/swept_footprint_test.cc
            DEPS mirage::hallucination)
mirage_test(minimal_set_test core/hallucination/minimal_set_test.cc DEPS mirage::hallucination)
mirage_test(range_sampler_test core/hallucination/range_sampler_test.cc
            DEPS mirage::hallucination)
mirage_test(optimality_test core/hallucination/optimality_test.cc DEPS mirage::hallucination)
mirage_test(sample_builder_test core/hallucination/sample_builder_test.cc
            DEPS mirage::hallucination)
mirage_test(trajectory_hallucination_test core/hallucination/trajectory_hallucination_test.cc
            DEPS mirage::hallucination)
mirage_test(backprop_test core/nn/backprop_test.cc DEPS mirage::nn)
mirage_test(trainer_test core/nn/trainer_test.cc DEPS mirage::nn)
mirage_test(half_matrix_test core/nn/half_matrix_test.cc DEPS mirage::proto_convert)
mirage_test(status_codes_test core/common/status_codes_test.cc
            DEPS mirage::common mirage::grpc_status)
mirage_test(barn_world_test core/sim/barn_world_test.cc DEPS mirage::sim)
mirage_test(barn_paths_test core/sim/barn_paths_test.cc DEPS mirage::sim)
mirage_test(barn_metric_test core/sim/barn_metric_test.cc DEPS mirage::sim)
mirage_test(robot_outline_test core/sim/robot_outline_test.cc DEPS mirage::sim)
mirage_test(lidar_simulator_test core/sim/lidar_simulator_test.cc DEPS mirage::sim)
mirage_test(link_model_test core/sim/link_model_test.cc DEPS mirage::sim)
mirage_test(episode_test core/sim/episode_test.cc DEPS mirage::sim)
if(MIRAGE_WITH_PHYSICS)
  mirage_test(physics_robot_test core/sim/physics_robot_test.cc DEPS mirage::physics mirage::sim)
  mirage_test(physics_replay_test core/sim/physics_replay_test.cc
              DEPS mirage::physics mirage::eval mirage::planning)
endif()
mirage_test(occupancy_grid_test core/navigation/occupancy_grid_test.cc DEPS mirage::navigation)
mirage_test(grid_planner_test core/navigation/grid_planner_test.cc DEPS mirage::navigation)
mirage_test(grid_planner_clearance_test core/navigation/grid_planner_clearance_test.cc
            DEPS mirage::navigation)
mirage_test(progress_monitor_test core/navigation/progress_monitor_test.cc
            DEPS mirage::navigation)
mirage_test(navigator_test core/navigation/navigator_test.cc DEPS mirage::navigation mirage::sim)
mirage_test(planner_test core/planning/planner_test.cc DEPS mirage::planner_api)
mirage_test(local_goal_test core/planning/local_goal_test.cc DEPS mirage::planner_api mirage::common)
mirage_test(dwa_planner_test core/planning/dwa_planner_test.cc DEPS mirage::dwa mirage::sim)
mirage_test(dwa_closed_loop_test core/planning/dwa_closed_loop_test.cc DEPS mirage::dwa mirage::sim)
mirage_test(scan_resampler_test core/planning/scan_resampler_test.cc DEPS mirage::planning)
mirage_test(path_smoother_test core/planning/path_smoother_test.cc DEPS mirage::planning)
mirage_test(safety_check_test core/planning/safety_check_test.cc DEPS mirage::planning)
mirage_test(planner_state_test core/planning/planner_state_test.cc DEPS mirage::planning)
mirage_test(hlsd_planner_test core/planning/hlsd_planner_test.cc
            DEPS mirage::planning mirage::proto_convert)
mirage_test(lfh_planner_test core/planning/lfh_planner_test.cc
            DEPS mirage::planning mirage::proto_convert)
mirage_test(closed_loop_test core/eval/closed_loop_test.cc DEPS mirage::eval mirage::dwa)
mirage_test(trajectory_replay_test core/eval/trajectory_replay_test.cc DEPS mirage::eval)
mirage_test(evaluation_test core/eval/evaluation_test.cc DEPS mirage::eval mirage::dwa)
mirage_test(pipeline_config_test proto/pipeline_config_test.cc DEPS mirage::proto_convert)
mirage_test(planner_config_test proto/planner_config_test.cc DEPS mirage::proto_convert)
mirage_test(navigation_config_test proto/navigation_config_test.cc DEPS mirage::proto_convert)
mirage_test(physics_config_test proto/physics_config_test.cc DEPS mirage::proto_convert)
mirage_test(plan_request_test proto/plan_request_test.cc DEPS mirage::proto_convert)
mirage_test(lookahead_test proto/lookahead_test.cc DEPS mirage::proto_convert)
mirage_test(model_file_test proto/model_file_test.cc DEPS mirage::proto_convert)
mirage_test(shipped_models_test models/shipped_models_test.cc DEPS mirage::proto_convert)
mirage_test(scene_renderer_test client/scene_renderer_test.cc DEPS mirage::render)
mirage_test(learning_curve_test client/learning_curve_test.cc DEPS mirage::render)
mirage_test(line_chart_test client/line_chart_test.cc DEPS mirage::render)

# End-to-end: a real mirage-server process on port 0 and the generated gRPC client.
mirage_test(server_end_to_end_test server/server_end_to_end_test.cc
            DEPS mirage::grpc_api mirage::proto_convert)
target_compile_definitions(server_end_to_end_test
                           PRIVATE MIRAGE_SERVER_BINARY="$<TARGET_FILE:mirage-server>")
add_dependencies(server_end_to_end_test mirage-server)
mirage_test(hallucinate_request_test proto/hallucinate_request_test.cc DEPS mirage::proto_convert)
mirage_test(hallucinate_rpc_test server/hallucinate_rpc_test.cc DEPS mirage::server_lib)
mirage_test(hallucinate_end_to_end_test server/hallucinate_end_to_end_test.cc
            DEPS mirage::grpc_api mirage::proto_convert)
target_compile_definitions(hallucinate_end_to_end_test
                           PRIVATE MIRAGE_SERVER_BINARY="$<TARGET_FILE:mirage-server>")
add_dependencies(hallucinate_end_to_end_test mirage-server)

# The server's config, logging, reload/admin, deadlines, TLS, metrics, and client-side load
# balancing over two servers.
mirage_test(server_config_test server/server_config_test.cc DEPS mirage::server_lib)
mirage_test(far_goal_test server/far_goal_test.cc DEPS mirage::server_lib)
# The Server class in-process (start on port 0, Health and Plan, drain, wait).
mirage_test(server_test server/server_test.cc DEPS mirage::server_lib mirage::grpc_health)
mirage_test(logging_test logging/logging_test.cc DEPS mirage::logging)
foreach(t server_admin_end_to_end_test tls_end_to_end_test
         metrics_end_to_end_test load_balancing_end_to_end_test bounded_requests_end_to_end_test
         lookahead_end_to_end_test)
  mirage_test(${t} server/${t}.cc DEPS mirage::grpc_api mirage::grpc_health mirage::service_client)
  target_compile_definitions(${t} PRIVATE MIRAGE_SERVER_BINARY="$<TARGET_FILE:mirage-server>")
  add_dependencies(${t} mirage-server)
endforeach()
# The bounds on PlanStream sessions (server-wide and per connection), and the bridge's link
# moving to another replica when one is full.
mirage_test(stream_limits_end_to_end_test server/stream_limits_end_to_end_test.cc
            DEPS mirage::grpc_api mirage::robot_bridge_link)
target_compile_definitions(stream_limits_end_to_end_test
                           PRIVATE MIRAGE_SERVER_BINARY="$<TARGET_FILE:mirage-server>")
add_dependencies(stream_limits_end_to_end_test mirage-server)
# gRPC's ResourceQuota (limits.memory_quota_bytes, limits.max_threads) under a flood of
# connections: other clients keep being served, the server's memory and threads stay bounded.
mirage_test(connection_flood_end_to_end_test server/connection_flood_end_to_end_test.cc
            DEPS mirage::grpc_api)
target_compile_definitions(connection_flood_end_to_end_test
                           PRIVATE MIRAGE_SERVER_BINARY="$<TARGET_FILE:mirage-server>")
add_dependencies(connection_flood_end_to_end_test mirage-server)

# The server's Prometheus metrics: registry and families, the /metrics endpoint over real sockets,
# and the interceptor inside a real in-process gRPC server.
mirage_test(metrics_registry_test server/metrics_registry_test.cc DEPS mirage::server_metrics)
mirage_test(server_metrics_test server/server_metrics_test.cc DEPS mirage::server_metrics)
mirage_test(http_endpoint_test server/http_endpoint_test.cc DEPS mirage::server_metrics)
mirage_test(metrics_interceptor_test server/metrics_interceptor_test.cc
            DEPS mirage::server_metrics_grpc mirage::grpc_health)

# End-to-end: the real `mirage` binary, run as a user would.
add_test(NAME cli_end_to_end
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/client/cli_end_to_end_test.sh $<TARGET_FILE:mirage>)
set_tests_properties(cli_end_to_end PROPERTIES TIMEOUT 300)
add_test(NAME eval_command
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/client/eval_command_test.sh $<TARGET_FILE:mirage>)
set_tests_properties(eval_command PROPERTIES TIMEOUT 300)
# `mirage render --trajectory`: a run's picture from its trajectory file; bad files refused.
add_test(NAME render_trajectory
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/client/render_trajectory_test.sh $<TARGET_FILE:mirage>
                 ${PROJECT_SOURCE_DIR}/data/barn)
set_tests_properties(render_trajectory PROPERTIES TIMEOUT 60)
# `mirage plot`: a line chart from a CSV file; bad files, columns and values refused.
add_test(NAME plot_command
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/client/plot_command_test.sh $<TARGET_FILE:mirage>)
set_tests_properties(plot_command PROPERTIES TIMEOUT 60)

# End-to-end: the CLI's online commands against a real server.
add_test(NAME online_commands
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/client/online_commands_test.sh $<TARGET_FILE:mirage>
                 $<TARGET_FILE:mirage-server> ${PROJECT_SOURCE_DIR}/models)
set_tests_properties(online_commands PROPERTIES TIMEOUT 120)
add_test(NAME hallucinate_online
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/client/hallucinate_online_test.sh
                 $<TARGET_FILE:mirage> $<TARGET_FILE:mirage-server> ${PROJECT_SOURCE_DIR}/models)
set_tests_properties(hallucinate_online PROPERTIES TIMEOUT 120)

# End-to-end: the Python example client (examples/python/) against a real server, with Debian's
# /usr/bin/python3, python3-grpcio and python3-protobuf.
add_test(NAME python_client
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/examples/python_client_test.sh
                 $<TARGET_FILE:mirage-server> ${PROJECT_SOURCE_DIR}/models)
set_tests_properties(python_client PROPERTIES TIMEOUT 120)
# Plan calls with "grpc-timeout: 1u" over raw HTTP/2 (Debian's python3-hyperframe and hpack):
# an expired deadline gets DEADLINE_EXCEEDED, never a command.
add_test(NAME raw_deadline
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/server/raw_deadline_test.sh
                 $<TARGET_FILE:mirage-server> ${PROJECT_SOURCE_DIR}/models)
set_tests_properties(raw_deadline PROPERTIES TIMEOUT 120)

# The robot bridge.
mirage_test(bridge_config_test robot_bridge/bridge_config_test.cc DEPS mirage::robot_bridge_core)
# The control loop against a scripted robot and link (its statistics in constant memory), and
# its latency histogram.
mirage_test(control_loop_test robot_bridge/control_loop_test.cc DEPS mirage::robot_bridge_core)
mirage_test(control_loop_cycle_test robot_bridge/control_loop_cycle_test.cc
            DEPS mirage::robot_bridge_core)
mirage_test(latency_histogram_test robot_bridge/latency_histogram_test.cc
            DEPS mirage::robot_bridge_core)
mirage_test(bridge_end_to_end_test robot_bridge/bridge_end_to_end_test.cc
            DEPS mirage::robot_bridge_core mirage::robot_bridge_link mirage::robot_bridge_sim
                 mirage::eval mirage::planning mirage::proto_convert)
target_compile_definitions(bridge_end_to_end_test
                           PRIVATE MIRAGE_SERVER_BINARY="$<TARGET_FILE:mirage-server>")
add_dependencies(bridge_end_to_end_test mirage-server)
add_test(NAME bridge_cli
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/robot_bridge/bridge_cli_test.sh
                 $<TARGET_FILE:mirage-bridge>
                 $<TARGET_FILE:mirage-server> ${PROJECT_SOURCE_DIR}/models
                 ${PROJECT_SOURCE_DIR}/data/barn $<TARGET_FILE:mirage>)
set_tests_properties(bridge_cli PROPERTIES TIMEOUT 300)
mirage_test(planner_link_test robot_bridge/planner_link_test.cc
            DEPS mirage::robot_bridge_link mirage::proto_convert)
target_compile_definitions(planner_link_test
                           PRIVATE MIRAGE_SERVER_BINARY="$<TARGET_FILE:mirage-server>")
add_dependencies(planner_link_test mirage-server)
# The pipelined link's request pool against a real server behind a real TCP delay proxy.
mirage_test(async_planner_test robot_bridge/async_planner_test.cc
            DEPS mirage::robot_bridge_link mirage::proto_convert)
target_compile_definitions(async_planner_test
                           PRIVATE MIRAGE_SERVER_BINARY="$<TARGET_FILE:mirage-server>")
add_dependencies(async_planner_test mirage-server)
# The new link end to end: the simulated robot in real time through a real server behind a
# delaying, jittering, stalling TCP proxy; the onboard check against a full-speed test server.
mirage_test(remote_link_end_to_end_test robot_bridge/remote_link_end_to_end_test.cc
            DEPS mirage::robot_bridge_core mirage::robot_bridge_link mirage::robot_bridge_sim
                 mirage::grpc_api)
target_compile_definitions(remote_link_end_to_end_test
                           PRIVATE MIRAGE_SERVER_BINARY="$<TARGET_FILE:mirage-server>")
add_dependencies(remote_link_end_to_end_test mirage-server)
# The bridge through a real server across a simulated network = the evaluation over that link.
mirage_test(simulated_network_end_to_end_test robot_bridge/simulated_network_end_to_end_test.cc
            DEPS mirage::robot_bridge_core mirage::robot_bridge_link mirage::robot_bridge_sim
                 mirage::eval mirage::planning mirage::proto_convert)
target_compile_definitions(simulated_network_end_to_end_test
                           PRIVATE MIRAGE_SERVER_BINARY="$<TARGET_FILE:mirage-server>")
add_dependencies(simulated_network_end_to_end_test mirage-server)
mirage_test(sim_robot_test robot_bridge/sim_robot_test.cc DEPS mirage::robot_bridge_sim mirage::dwa)
mirage_test(warn_throttle_test robot_bridge/warn_throttle_test.cc DEPS Threads::Threads)
mirage_test(readings_inbox_test robot_bridge/readings_inbox_test.cc
            DEPS mirage::planner_api Threads::Threads)

# The robot bridge, ROS 2 on DDS (built when robot_bridge/ros2 is: MIRAGE_WITH_ROS2): ROS 2's
# names, and the bytes Cyclone DDS puts on the wire against a hand-written XCDR1 encoding, on
# loopback only (the tests set CYCLONEDDS_URI to tests/robot_bridge/ros2/cyclonedds_loopback.xml),
# each test in a domain of its own (60-99) so parallel tests don't cross.
if(TARGET mirage::robot_bridge_ros2)
  mirage_test(ros2_names_test robot_bridge/ros2/ros2_names_test.cc DEPS mirage::robot_bridge_ros2)
  mirage_test(ros2_convert_test robot_bridge/ros2/ros2_convert_test.cc
              DEPS mirage::robot_bridge_ros2)
  mirage_test(ros2_cdr_test robot_bridge/ros2/ros2_cdr_test.cc DEPS mirage::robot_bridge_ros2)
  mirage_test(ros2_robot_test robot_bridge/ros2/ros2_robot_test.cc DEPS mirage::robot_bridge_ros2)
  mirage_test(ros2_sim_test robot_bridge/ros2/ros2_sim_test.cc DEPS mirage::robot_bridge_ros2)
  target_compile_definitions(ros2_sim_test
                             PRIVATE MIRAGE_ROS2_SIM_BINARY="$<TARGET_FILE:mirage-ros2-sim>")
  add_dependencies(ros2_sim_test mirage-ros2-sim)
  # The robot's side on the other DDS implementation (Fast DDS, types from fastddsgen), when
  # Fast DDS and fastddsgen are found.
  add_subdirectory(robot_bridge/ros2_peer)
  # The whole loop across implementations: mirage-server, mirage-bridge --robot ros2 (Cyclone)
  # and the Fast DDS peer (or mirage-ros2-sim) on the robot's side; faults; domain 90.
  if(TARGET ros2_fastdds_peer)
    add_test(NAME ros2_bridge
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/robot_bridge/ros2_bridge_test.sh
                     $<TARGET_FILE:mirage-bridge> $<TARGET_FILE:mirage-ros2-sim>
                     $<TARGET_FILE:ros2_fastdds_peer> $<TARGET_FILE:mirage-server>
                     ${PROJECT_SOURCE_DIR}/models ${PROJECT_SOURCE_DIR}/data/barn
                     ${PROJECT_SOURCE_DIR} 90)
    set_tests_properties(ros2_bridge PROPERTIES TIMEOUT 240)
  endif()
endif()

# The robot bridge, ROS (built when robot_bridge/ros is: MIRAGE_WITH_ROS): the message conversions,
# then against a real roscore (ros_robot_test.sh starts it) RosRobot with in-process peers and
# mirage-ros-sim driven through a RosRobot; those two binaries only run under the script.
if(TARGET mirage::robot_bridge_ros)
  mirage_test(ros_convert_test robot_bridge/ros_convert_test.cc DEPS mirage::robot_bridge_ros)
  foreach(t ros_robot_test ros_sim_test)
    add_executable(${t} robot_bridge/${t}.cc)
    target_link_libraries(${t} PRIVATE mirage::robot_bridge_ros mirage::test_support GTest::gtest_main)
    target_compile_definitions(${t} PRIVATE MIRAGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                            MIRAGE_ROS_SIM_BINARY="$<TARGET_FILE:mirage-ros-sim>")
    mirage_set_warnings(${t})
  endforeach()
  if(MIRAGE_WITH_PHYSICS)
    target_compile_definitions(ros_sim_test PRIVATE MIRAGE_WITH_PHYSICS=1)
  endif()
  add_dependencies(ros_sim_test mirage-ros-sim)
  add_test(NAME ros_robot
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/robot_bridge/ros_robot_test.sh
                   $<TARGET_FILE:ros_robot_test> $<TARGET_FILE:ros_sim_test>
                   $<TARGET_FILE:mirage-ros-sim> ${PROJECT_SOURCE_DIR}/data/barn)
  set_tests_properties(ros_robot PROPERTIES TIMEOUT 120)
  # The whole loop over ROS: roscore, mirage-server, mirage-bridge --robot ros, mirage-ros-sim.
  add_test(NAME ros_bridge
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/robot_bridge/ros_bridge_test.sh
                   $<TARGET_FILE:mirage-bridge> $<TARGET_FILE:mirage-ros-sim>
                   $<TARGET_FILE:mirage-server> ${PROJECT_SOURCE_DIR}/models
                   ${PROJECT_SOURCE_DIR}/data/barn)
  set_tests_properties(ros_bridge PROPERTIES TIMEOUT 180)
endif()

# The repository stands alone: nothing names a path outside it (tests/repo/).
add_test(NAME self_contained
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/repo/self_contained_test.py
                 ${PROJECT_SOURCE_DIR})

# The layers keep their shape: core/ includes no transport, client/ no server/ (tests/repo/).
add_test(NAME layering
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/repo/layering_test.py
                 ${PROJECT_SOURCE_DIR})

# Style: every C++ source is clang-formatted (.clang-format).
find_program(CLANG_FORMAT clang-format)
if(CLANG_FORMAT)
  add_test(NAME clang_format
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_format.sh ${CLANG_FORMAT}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endif()

# Reliability: kill -9 during model and data set writes leaves one complete version.
mirage_test(kill_during_write_test reliability/kill_during_write_test.cc
            DEPS mirage::proto_convert mirage::data mirage::nn)

# Soak, short: full-rate PlanStream traffic for 20 s with reloads (one refused) in the middle;
# no failed call, no memory growth (bench/soak.sh; BENCHMARKS.md has the 5-minute run). Alone,
# so that its load does not disturb the timing tests.
add_test(NAME soak_short COMMAND ${PROJECT_SOURCE_DIR}/bench/soak.sh ${PROJECT_BINARY_DIR} 20 16 4)
set_tests_properties(soak_short PROPERTIES RUN_SERIAL ON TIMEOUT 120)

# Security: the server opens no file a request names (strace of the real server).
add_test(NAME no_request_files
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/reliability/no_request_files_test.sh
                 $<TARGET_FILE:mirage-server> $<TARGET_FILE:mirage> ${PROJECT_SOURCE_DIR})
set_tests_properties(no_request_files PROPERTIES TIMEOUT 120)

# Planning across a network: prediction, the moved scan, the horizon, the robot's schedule.
mirage_test(prediction_test core/remote/prediction_test.cc DEPS mirage::remote mirage::sim)
mirage_test(plan_ahead_test core/remote/plan_ahead_test.cc DEPS mirage::remote)
mirage_test(command_schedule_test core/remote/command_schedule_test.cc DEPS mirage::remote)
mirage_test(rtt_estimator_test core/remote/rtt_estimator_test.cc DEPS mirage::remote)
mirage_test(onboard_check_test core/remote/onboard_check_test.cc DEPS mirage::remote)
mirage_test(horizon_client_test core/remote/horizon_client_test.cc DEPS mirage::remote)
mirage_test(link_loop_test core/eval/link_loop_test.cc DEPS mirage::eval mirage::dwa)
mirage_test(auto_switch_test core/remote/auto_switch_test.cc DEPS mirage::remote)
