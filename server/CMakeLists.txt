# Structured logging (spdlog) for the server and the robot bridge.
mirage_library(logging SOURCES logging.cc DEPS spdlog::spdlog absl::strings absl::status)

# The planning service: a thin gRPC adapter over core::Planner.
mirage_library(server_lib
  SOURCES
    admin_service.cc
    hallucinate_rpc.cc
    model_reloader.cc
    planner_service.cc
    policy_registry.cc
    server_config.cc
    transport.cc
    status_map.cc
  DEPS mirage::grpc_api mirage::proto_convert mirage::planning mirage::logging)

add_executable(mirage-server server_main.cc)
target_link_libraries(mirage-server PRIVATE mirage::server_lib gRPC::grpc++_reflection CLI11::CLI11)
mirage_set_warnings(mirage-server)
