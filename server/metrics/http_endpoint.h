#ifndef MIRAGE_SERVER_METRICS_HTTP_ENDPOINT_H_
#define MIRAGE_SERVER_METRICS_HTTP_ENDPOINT_H_

#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <thread>

#include "absl/base/thread_annotations.h"
#include "absl/status/statusor.h"
#include "absl/synchronization/mutex.h"
#include "server/metrics/metrics_registry.h"

namespace mirage::server::metrics {

struct HttpEndpointOptions {
  std::string host = "127.0.0.1";  // numeric address or name; "0.0.0.0" or "::" for all
  int port = 0;                    // 0: any free port (see HttpEndpoint::port())
  // A connection gets this long, from accept to the last byte of the response, then is closed
  // (408 when its request had not arrived): a slow or silent client holds one slot, no longer.
  std::chrono::milliseconds connection_timeout{5000};
  size_t max_request_bytes = 8192;  // request line + headers; more: 431 and close
  int max_connections = 16;         // served at once; more wait in the listen backlog
  // GET /healthz: 200 "ok" when this returns true (or is unset), else 503.
  std::function<bool()> healthy;
};

// A minimal HTTP/1.1 server for Prometheus scrapes, on a thread of its own: GET (or HEAD)
// /metrics answers the registry's text exposition; /healthz as above; other paths 404, other
// methods 405, malformed requests 400. Every response closes its connection. One thread
// multiplexes the connections with poll(), so a stalled client never delays another one; it
// never blocks on a socket, and writes with MSG_NOSIGNAL (no SIGPIPE).
class HttpEndpoint {
 public:
  // Binds and starts serving 'registry' (which must outlive this). Unavailable naming the
  // address when it cannot be resolved or bound.
  static absl::StatusOr<std::unique_ptr<HttpEndpoint>> Start(const HttpEndpointOptions& options,
                                                             const MetricsRegistry* registry);
  ~HttpEndpoint();  // Stop()
  HttpEndpoint(const HttpEndpoint&) = delete;
  HttpEndpoint& operator=(const HttpEndpoint&) = delete;

  // The bound port (the chosen one when the options said 0).
  int port() const { return port_; }
  // Closes every connection and stops accepting; returns within a few milliseconds. Idempotent
  // and thread-safe.
  void Stop() ABSL_LOCKS_EXCLUDED(stop_mutex_);

  // Parses "host:port" or "[v6]:port" (port 0..65535) into 'options'; false when malformed.
  static bool ParseAddress(const std::string& address, HttpEndpointOptions* options);

 private:
  HttpEndpoint(const HttpEndpointOptions& options, const MetricsRegistry* registry, int listen_fd,
               int port, int wake_read, int wake_write);
  void Run();  // the thread: serves connections until Stop()

  const HttpEndpointOptions options_;
  const MetricsRegistry* registry_;
  const int listen_fd_;
  const int port_;
  const int wake_read_;  // a pipe: Stop() writes a byte to wake poll()
  const int wake_write_;
  std::atomic<bool> stopping_{false};
  absl::Mutex stop_mutex_;                           // serialises Stop() callers around the join
  std::thread thread_ ABSL_GUARDED_BY(stop_mutex_);  // started by the constructor
};

// The response to one complete request head (request line and headers, up to the blank line):
// status line, headers and body, ready to send. Exposed for tests; 'registry' may be null (an
// empty body).
std::string HttpRespond(absl::string_view request_head, const MetricsRegistry* registry,
                        const std::function<bool()>& healthy);

}  // namespace mirage::server::metrics

#endif  // MIRAGE_SERVER_METRICS_HTTP_ENDPOINT_H_
