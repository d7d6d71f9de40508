# The robot bridge (`mirage-bridge`): a robot's sensors and motors <-> the planning servers.
# Each part adds its library below.

# The control loop (navigation, requests, watchdog, limits) and the bridge's config file.
mirage_library(bridge_core
  SOURCES
    bridge_config.cc
    control_loop.cc
  DEPS mirage::navigation mirage::proto_convert mirage::logging mirage::service_client)
