# The ROS 1 robot backend (RosRobot) and the ROS-side simulated robot (mirage-ros-sim).
# MIRAGE_WITH_ROS: AUTO (default) builds them when roscpp and the message headers are found,
# ON requires them, OFF skips them. roscpp comes through pkg-config (Debian's roscpp.pc), which
# needs no catkin (catkin's find_package of message packages wants PYTHON_EXECUTABLE); the
# message packages are header-only, so their headers are all that is looked for. Only this
# folder sees ROS headers; ros_robot.h itself includes none.
set(MIRAGE_WITH_ROS AUTO CACHE STRING "Build the ROS 1 robot backend: AUTO, ON or OFF")
set_property(CACHE MIRAGE_WITH_ROS PROPERTY STRINGS AUTO ON OFF)

if(MIRAGE_WITH_ROS STREQUAL "OFF")
  message(STATUS "ROS 1 robot backend: off (MIRAGE_WITH_ROS=OFF)")
  return()
endif()

pkg_check_modules(ROSCPP QUIET IMPORTED_TARGET roscpp)
set(_mirage_ros_missing "")
if(NOT ROSCPP_FOUND)
  set(_mirage_ros_missing "roscpp (pkg-config roscpp.pc; Debian: libroscpp-dev)")
else()
  foreach(header sensor_msgs/LaserScan.h nav_msgs/Odometry.h geometry_msgs/PoseStamped.h
                 geometry_msgs/Twist.h)
    string(MAKE_C_IDENTIFIER "MIRAGE_ROS_HEADER_${header}" var)
    find_path(${var} ${header} HINTS ${ROSCPP_INCLUDE_DIRS})
    if(NOT ${var})
      list(APPEND _mirage_ros_missing ${header})
    endif()
  endforeach()
endif()

if(_mirage_ros_missing)
  if(MIRAGE_WITH_ROS STREQUAL "ON")
    message(FATAL_ERROR "MIRAGE_WITH_ROS=ON but not found: ${_mirage_ros_missing} "
                        "(scripts/install_deps.sh installs them)")
  endif()
  message(STATUS "ROS 1 robot backend: not built (not found: ${_mirage_ros_missing})")
  return()
endif()
message(STATUS "ROS 1 robot backend: built (roscpp ${ROSCPP_VERSION})")

# Message conversions and the RosRobot backend. Users get MIRAGE_HAVE_ROS defined.
mirage_library(robot_bridge_ros
  SOURCES
    ros_convert.cc
    ros_robot.cc
  DEPS mirage::planner_api mirage::robot_bridge_convert mirage::logging absl::status
       absl::statusor absl::strings Threads::Threads)
# PUBLIC: ros_convert.h includes message headers (imported: on the SYSTEM include path).
target_link_libraries(mirage_robot_bridge_ros PUBLIC PkgConfig::ROSCPP)
target_compile_definitions(mirage_robot_bridge_ros INTERFACE MIRAGE_HAVE_ROS=1)

# The simulated robot on the ROS side: a BARN world in real time behind scan/odom/cmd_vel.
# ros_sim_node.cc is the node (RosSimNode), mirage_ros_sim.cc its flags.
add_executable(mirage-ros-sim mirage_ros_sim.cc ros_sim_node.cc)
target_link_libraries(mirage-ros-sim PRIVATE mirage::robot_bridge_ros
                                             mirage::robot_bridge_realtime_sim CLI11::CLI11)
mirage_set_warnings(mirage-ros-sim)
