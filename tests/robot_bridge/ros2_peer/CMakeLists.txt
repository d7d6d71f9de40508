# The robot's side of the ROS 2 tests on the other DDS implementation (docs/design/ros2_backend.md
# sections 2-4): Fast DDS, whose types fastddsgen generates in the build from the same IDL idlc
# compiles for the bridge (robot_bridge/ros2/idl/ros2_msgs.idl), so Cyclone DDS <-> Fast DDS
# interoperability is tested as a ROS 2 robot on Humble's or Jazzy's default RMW would talk.
# Optional: without Fast DDS (libfastrtps-dev, libfastcdr-dev) or fastddsgen (which needs Java)
# nothing here is built and the build stays green.
find_package(fastcdr CONFIG QUIET)
if(fastcdr_FOUND)
  # Fast DDS's own config finds fastcdr REQUIRED: without it, that would stop the configure.
  find_package(fastrtps 2.9 CONFIG QUIET)
endif()
find_program(MIRAGE_FASTDDSGEN fastddsgen)
set(_mirage_fastdds_missing "")
if(NOT fastcdr_FOUND)
  list(APPEND _mirage_fastdds_missing "Fast CDR (Debian: libfastcdr-dev)")
endif()
if(NOT fastrtps_FOUND)
  list(APPEND _mirage_fastdds_missing "Fast DDS 2.9 (Debian: libfastrtps-dev)")
endif()
if(NOT MIRAGE_FASTDDSGEN OR NOT EXISTS "${MIRAGE_FASTDDSGEN}")
  list(APPEND _mirage_fastdds_missing "fastddsgen (Debian: fastddsgen)")
endif()
if(_mirage_fastdds_missing)
  list(JOIN _mirage_fastdds_missing ", " _mirage_fastdds_missing)
  message(STATUS "ROS 2 Fast DDS test peer: not built (not found: ${_mirage_fastdds_missing})")
  return()
endif()
message(STATUS "ROS 2 Fast DDS test peer: built (Fast DDS ${fastrtps_VERSION})")

# The message types for Fast DDS, generated in the build (never committed: fastddsgen writes Java
# object hashes into its comments, so its output differs on every run). fastddsgen needs its
# output folder to exist. Not -typeros2: the IDL already spells ROS 2's names (pkg::msg::dds_::X_).
set(_idl ${PROJECT_SOURCE_DIR}/robot_bridge/ros2/idl/ros2_msgs.idl)
set(_fg ${CMAKE_CURRENT_BINARY_DIR}/fastdds)
add_custom_command(
  OUTPUT ${_fg}/ros2_msgs.cxx ${_fg}/ros2_msgs.h ${_fg}/ros2_msgsPubSubTypes.cxx
         ${_fg}/ros2_msgsPubSubTypes.h
  COMMAND ${CMAKE_COMMAND} -E make_directory ${_fg}
  COMMAND ${MIRAGE_FASTDDSGEN} -replace -d ${_fg} ${_idl}
  DEPENDS ${_idl}
  COMMENT "fastddsgen: the ROS 2 message types for Fast DDS"
  VERBATIM)
# Generated code: no project warning flags, and its headers are SYSTEM so they don't trip them in
# the targets that include them.
add_library(mirage_ros2_msgs_fastdds STATIC ${_fg}/ros2_msgs.cxx ${_fg}/ros2_msgsPubSubTypes.cxx)
target_include_directories(mirage_ros2_msgs_fastdds SYSTEM PUBLIC ${_fg})
target_link_libraries(mirage_ros2_msgs_fastdds PUBLIC fastrtps fastcdr)

# The peer: a BARN world in real time (RealtimeSimLoop) behind ROS 2's topics on Fast DDS; the
# ROS 2 bridge test script runs it ($<TARGET_FILE:ros2_fastdds_peer>). It shares no DDS code
# with the bridge: its topic names and domain are ROS 2's rules written out on its own.
add_executable(ros2_fastdds_peer ros2_fastdds_peer.cc fastdds_peer.cc peer_checks.cc)
target_include_directories(ros2_fastdds_peer PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(ros2_fastdds_peer PRIVATE mirage_ros2_msgs_fastdds fastrtps fastcdr
                                                mirage::robot_bridge_realtime_sim mirage::common
                                                absl::status absl::statusor absl::strings
                                                CLI11::CLI11 Threads::Threads)
mirage_set_warnings(ros2_fastdds_peer)

# Fast DDS's serializer against the same hand-written XCDR1 encodings as Cyclone's
# (tests/robot_bridge/ros2/cdr_vectors.h); no network.
mirage_test(ros2_fastdds_cdr_test ros2_fastdds_cdr_test.cc
            DEPS mirage_ros2_msgs_fastdds)
