# Structured logging (spdlog): one library below the server and the robot bridge.
mirage_library(logging SOURCES logging.cc DEPS mirage::common spdlog::spdlog absl::strings absl::status)
