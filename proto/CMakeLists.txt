# Generated protobuf code and the proto <-> core conversions (the only place that knows both).

add_library(mirage_proto STATIC mirage/config/v1/pipeline.proto mirage/config/v1/navigation.proto
            mirage/config/v1/planner.proto mirage/config/v1/server.proto
            mirage/config/v1/bridge.proto mirage/config/v1/physics.proto
            mirage/model/v1/model.proto mirage/v1/planner_service.proto
            mirage/v1/admin_service.proto)
add_library(mirage::proto ALIAS mirage_proto)
protobuf_generate(TARGET mirage_proto LANGUAGE cpp
                  IMPORT_DIRS ${CMAKE_CURRENT_SOURCE_DIR}
                  PROTOC_OUT_DIR ${CMAKE_CURRENT_BINARY_DIR})
target_include_directories(mirage_proto PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(mirage_proto PUBLIC protobuf::libprotobuf)

mirage_library(proto_convert
  SOURCES
    convert/config_text.cc
    convert/hallucinate_request.cc
    convert/lookahead.cc
    convert/model_file.cc
    convert/physics_config.cc
    convert/pipeline_config.cc
    convert/plan_request.cc
    convert/planner_config.cc
  DEPS mirage::proto mirage::hallucination mirage::nn mirage::planning mirage::remote mirage::sim)

# The one mapping between core statuses and gRPC's (server, client and bridge).
mirage_library(grpc_status SOURCES convert/grpc_status.cc
  DEPS gRPC::grpc++ absl::status absl::strings)

# Which simulated robot a run drives (kinematic or MuJoCo, its outline, the physics config), for
# mirage eval, mirage-bridge --robot sim and mirage-ros-sim.
mirage_library(sim_model SOURCES convert/sim_model.cc
  DEPS mirage::proto_convert mirage::sim CLI11::CLI11)
if(MIRAGE_WITH_PHYSICS)
  target_link_libraries(mirage_sim_model PUBLIC mirage::physics)
  target_compile_definitions(mirage_sim_model PRIVATE MIRAGE_WITH_PHYSICS=1)
endif()

# The planning service's gRPC stubs (mirage.v1.Planner). Only server/, client/ and the robot
# bridge link them; core never does.

add_library(mirage_grpc_api STATIC mirage/v1/planner_service.proto mirage/v1/admin_service.proto)
add_library(mirage::grpc_api ALIAS mirage_grpc_api)
protobuf_generate(TARGET mirage_grpc_api LANGUAGE grpc
                  GENERATE_EXTENSIONS .grpc.pb.h .grpc.pb.cc
                  PLUGIN "protoc-gen-grpc=$<TARGET_FILE:gRPC::grpc_cpp_plugin>"
                  IMPORT_DIRS ${CMAKE_CURRENT_SOURCE_DIR}
                  PROTOC_OUT_DIR ${CMAKE_CURRENT_BINARY_DIR})
target_include_directories(mirage_grpc_api PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(mirage_grpc_api PUBLIC mirage::proto gRPC::grpc++)

# The standard health service's protocol (grpc.health.v1), for clients that check a server's
# health. proto/grpc/health/v1/health.proto is gRPC's file as Debian's grpc-proto ships it
# (Apache 2.0), kept in the tree so that it is generated like our own protos.
add_library(mirage_grpc_health STATIC grpc/health/v1/health.proto)
add_library(mirage::grpc_health ALIAS mirage_grpc_health)
protobuf_generate(TARGET mirage_grpc_health LANGUAGE cpp IMPORT_DIRS ${CMAKE_CURRENT_SOURCE_DIR}
                  PROTOC_OUT_DIR ${CMAKE_CURRENT_BINARY_DIR})
protobuf_generate(TARGET mirage_grpc_health LANGUAGE grpc
                  GENERATE_EXTENSIONS .grpc.pb.h .grpc.pb.cc
                  PLUGIN "protoc-gen-grpc=$<TARGET_FILE:gRPC::grpc_cpp_plugin>"
                  IMPORT_DIRS ${CMAKE_CURRENT_SOURCE_DIR}
                  PROTOC_OUT_DIR ${CMAKE_CURRENT_BINARY_DIR})
target_include_directories(mirage_grpc_health PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(mirage_grpc_health PUBLIC protobuf::libprotobuf gRPC::grpc++)
