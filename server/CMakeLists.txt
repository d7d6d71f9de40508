# The planning service: a thin gRPC adapter over core::Planner.
mirage_library(server_lib
  SOURCES
    admin_service.cc
    hallucinate_rpc.cc
    model_reloader.cc
    planner_service.cc
    policy_registry.cc
    server.cc
    server_config.cc
    transport.cc
  DEPS mirage::grpc_api mirage::grpc_status mirage::proto_convert mirage::planning mirage::logging
       mirage::server_metrics_grpc gRPC::grpc++_reflection absl::synchronization absl::time)

# Prometheus metrics: registry, the server's families and the /metrics HTTP endpoint (no gRPC),
# and the gRPC server interceptor that records every RPC into them.
mirage_library(server_metrics
  SOURCES
    metrics/http_endpoint.cc
    metrics/metrics_registry.cc
    metrics/server_metrics.cc
  DEPS mirage::common absl::flat_hash_map absl::flat_hash_set absl::hash absl::status
       absl::statusor absl::strings absl::span absl::synchronization Threads::Threads)
mirage_library(server_metrics_grpc
  SOURCES metrics/metrics_interceptor.cc
  DEPS mirage::server_metrics mirage::grpc_api)

add_executable(mirage-server server_main.cc)
target_link_libraries(mirage-server PRIVATE mirage::server_lib CLI11::CLI11)
mirage_set_warnings(mirage-server)
