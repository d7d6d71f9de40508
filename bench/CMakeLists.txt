# Google Benchmark binaries; run them all with scripts/bench.sh.
function(mirage_benchmark name source)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} benchmark::benchmark)
  mirage_set_warnings(${name})
endfunction()

mirage_benchmark(ray_cast_bench ray_cast_bench.cc DEPS mirage::geometry)
mirage_benchmark(hallucination_bench hallucination_bench.cc DEPS mirage::hallucination)
mirage_benchmark(nn_bench nn_bench.cc DEPS mirage::nn)
mirage_benchmark(navigation_bench navigation_bench.cc DEPS mirage::navigation mirage::sim)
mirage_benchmark(planning_bench planning_bench.cc DEPS mirage::planning mirage::remote mirage::proto_convert
                 mirage::sim)
if(MIRAGE_WITH_PHYSICS)
  mirage_benchmark(physics_bench physics_bench.cc DEPS mirage::physics)
endif()

# Metrics: counter increments, histogram observations, a scrape's rendering and the gRPC
# interceptor's overhead per RPC (server/metrics/).
mirage_benchmark(metrics_bench metrics_bench.cc DEPS mirage::server_metrics_grpc)
target_compile_definitions(planning_bench PRIVATE MIRAGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The ROS 2 backend: message conversion, a scan's arrival through DDS, a command's write.
if(TARGET mirage::robot_bridge_ros2)
  mirage_benchmark(ros2_bench ros2_bench.cc DEPS mirage::robot_bridge_ros2)
  target_compile_definitions(ros2_bench PRIVATE MIRAGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
