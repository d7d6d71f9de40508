# The core: everything that thinks. No gRPC and no protobuf anywhere in it.

mirage_library(common
  SOURCES
    common/atomic_file.cc
    common/crc32c.cc
    common/json_string.cc
    common/percentile.cc
    common/quote.cc
    common/status_codes.cc
  DEPS absl::status absl::statusor absl::strings)

mirage_library(geometry
  SOURCES
    geometry/beam_fan.cc
    geometry/footprint.cc
    geometry/lidar_spec.cc
    geometry/pose.cc
    geometry/ray_cast.cc
  DEPS mirage::common)

mirage_library(robot
  SOURCES
    robot/unicycle.cc
  DEPS mirage::geometry)

mirage_library(data
  SOURCES
    data/container_file.cc
    data/exploration.cc
    data/run_file.cc
    data/sample_file.cc
  DEPS mirage::robot)

mirage_library(hallucination
  SOURCES
    hallucination/hallucination_config.cc
    hallucination/hallucinator.cc
    hallucination/minimal_set.cc
    hallucination/plan_window.cc
    hallucination/range_sampler.cc
    hallucination/sample_builder.cc
    hallucination/swept_footprint.cc
    hallucination/trajectory_hallucination.cc
  DEPS mirage::data Threads::Threads)
# The per-beam slab loops vectorise only when the compiler may ignore floating-point traps;
# Mirage never enables FP exceptions, so this changes no result.
target_compile_options(mirage_hallucination PRIVATE -fno-trapping-math)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
mirage_library(nn
  SOURCES
    nn/activation.cc
    nn/adam.cc
    nn/half_matrix.cc
    nn/backprop.cc
    nn/mlp.cc
    nn/model.cc
    nn/thread_team.cc
    nn/training_step.cc
    nn/trainer.cc
  DEPS mirage::data Eigen3::Eigen Threads::Threads)

# The 2-D simulator's worlds (the BARN benchmark).
mirage_library(sim
  SOURCES
    sim/barn_metric.cc
    sim/barn_paths.cc
    sim/barn_world.cc
    sim/episode.cc
    sim/jackal_model.cc
    sim/lidar_simulator.cc
    sim/link_model.cc
    sim/robot_model.cc
    sim/robot_outline.cc
  DEPS mirage::robot mirage::common)
# The BARN data shipped in the repository (data/barn), the default when neither
# $MIRAGE_BARN_DIR nor the working directory's data/barn says otherwise.
target_compile_definitions(mirage_sim PRIVATE
                           MIRAGE_DEFAULT_BARN_DIR="${PROJECT_SOURCE_DIR}/data/barn")

# The physics simulator: a Jackal in MuJoCo (skid-steer, torque limits, friction, contacts),
# its MJCF generated from config.
if(MIRAGE_WITH_PHYSICS)
  mirage_library(physics
    SOURCES
      sim/physics_model.cc
      sim/physics_robot.cc
    DEPS mirage::sim mirage::robot mirage::common absl::status absl::statusor absl::strings
         mujoco::mujoco)
endif()

# The robot side of navigation: rolling occupancy map, global path planner, progress checks.
mirage_library(navigation
  SOURCES
    navigation/grid_planner.cc
    navigation/grid_planner_path.cc
    navigation/navigator.cc
    navigation/occupancy_grid.cc
    navigation/progress_monitor.cc
  DEPS mirage::geometry)

# The Planner interface that the server, the evaluation and the tests call, with what every
# planner shares of its input's geometry (the planning reach, the path ahead, the local goal).
mirage_library(planner_api
  SOURCES
    planning/local_goal.cc
    planning/planner.cc
  DEPS mirage::robot)

# The DWA baseline (Fox, Burgard, Thrun 1997).
mirage_library(dwa
  SOURCES
    planning/dwa_planner.cc
    planning/dwa_rollouts.cc
    planning/dwa_scoring.cc
  DEPS mirage::planner_api)

# The learned planners' deployment pipelines (LfH, HLSD) and the planner factory.
mirage_library(planning
  SOURCES
    planning/hlsd_planner.cc
    planning/lfh_planner.cc
    planning/path_smoother.cc
    planning/planner_factory.cc
    planning/planner_state.cc
    planning/recovery.cc
    planning/safety_check.cc
    planning/scan_resampler.cc
  DEPS mirage::dwa mirage::navigation mirage::hallucination mirage::nn)
target_compile_options(mirage_planning PRIVATE -fno-trapping-math)

# Planning across a network (docs/remote_planning.md): the robot's predicted state when a remote
# command applies, the scan moved there, the command horizon (server side); the robot's
# schedule of horizons, its round-trip estimate and its own check of every remote command
# (robot side).
mirage_library(remote
  SOURCES
    remote/auto_switch.cc
    remote/command_schedule.cc
    remote/horizon_client.cc
    remote/onboard_check.cc
    remote/plan_ahead.cc
    remote/prediction.cc
    remote/rtt_estimator.cc
  DEPS mirage::planning)

# Closed-loop evaluation on BARN worlds: a planner, the navigator and the simulator.
mirage_library(eval
  SOURCES
    eval/closed_loop.cc
    eval/evaluation.cc
    eval/link_loop.cc
    eval/trajectory_replay.cc
  DEPS mirage::sim mirage::navigation mirage::planner_api mirage::remote absl::synchronization
       Threads::Threads)
