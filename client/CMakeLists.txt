# Pictures of hallucinated samples (Cairo): used by `mirage render`.
mirage_library(render
  SOURCES
    render/canvas.cc
    render/image_file.cc
    render/learning_curve.cc
    render/legend.cc
    render/line_chart.cc
    render/panel_layout.cc
    render/panel_painter.cc
    render/plot_frame.cc
    render/scene_layers.cc
    render/scene_renderer.cc
    render/view_transform.cc
    render/world_map.cc
  DEPS mirage::hallucination mirage::sim PkgConfig::CAIRO)

# The client side of the planning service (gRPC): the CLI's online commands and the robot bridge.
mirage_library(service_client
  SOURCES
    service/channel.cc
    service/planner_client.cc
  DEPS mirage::grpc_api mirage::grpc_health mirage::grpc_status mirage::common absl::status
       absl::statusor)

# The `mirage` command line.
mirage_library(commands
  SOURCES
    commands/bench_command.cc
    commands/bench_load.cc
    commands/collect_command.cc
    commands/common_options.cc
    commands/eval_command.cc
    commands/eval_report.cc
    commands/link_options.cc
    commands/hallucinate_command.cc
    commands/hallucinate_online.cc
    commands/inspect_command.cc
    commands/plan_command.cc
    commands/plot_command.cc
    commands/health_command.cc
    commands/policies_command.cc
    commands/progress.cc
    commands/reload_command.cc
    commands/run_view.cc
    commands/server_options.cc
    commands/render_command.cc
    commands/train_command.cc
  DEPS mirage::render mirage::proto_convert mirage::sim_model mirage::eval mirage::planning
       mirage::service_client CLI11::CLI11)

add_executable(mirage mirage_main.cc)
target_link_libraries(mirage PRIVATE mirage::commands)
mirage_set_warnings(mirage)
