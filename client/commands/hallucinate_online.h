#ifndef MIRAGE_CLIENT_COMMANDS_HALLUCINATE_ONLINE_H_
#define MIRAGE_CLIENT_COMMANDS_HALLUCINATE_ONLINE_H_

#include <cstdint>
#include <string>

#include "client/service/channel.h"

namespace mirage::client {

// `mirage hallucinate --server`: what a server hallucinates for one record of a recorded run,
// drawn like `mirage render` draws the offline hallucination.
struct HallucinateOnlineOptions {
  ChannelOptions server;           // host:port and TLS
  std::string run;                 // recorded-run file
  size_t record = 0;               // record index of the configuration c_t
  std::string technique = "both";  // most-constrained, minimal or both
  int scans = 3;                   // minimal: sampled scans to ask for and draw
  uint64_t seed = 1;
  double timeout_s = 30.0;
  std::string out;  // .png or .svg
};

// Sends the run's poses and velocities from 'record' on (at most the request limit) as the
// trajectory, asks for the configuration at its first pose with its geometry, once per
// technique, and renders the answers side by side. The process exit code (0, 1, or 2 for bad
// input).
int RunHallucinateOnline(const HallucinateOnlineOptions& options);

}  // namespace mirage::client

#endif  // MIRAGE_CLIENT_COMMANDS_HALLUCINATE_ONLINE_H_
