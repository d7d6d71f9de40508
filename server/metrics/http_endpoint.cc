#include "server/metrics/http_endpoint.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <ctime>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"

namespace mirage::server::metrics {
namespace {

using Clock = std::chrono::steady_clock;

// Once the response is sent, unread request bytes are drained this long at most so that closing
// does not reset the connection under the client's feet (a lingering close).
constexpr std::chrono::milliseconds kDrainTime{500};
// The longest poll() sleeps, so that Stop() is seen even if its wake-up byte were lost.
constexpr int kPollMs = 100;

std::string HttpDate() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[64];
  const size_t n = std::strftime(buf, sizeof(buf), "%a, %d %b %Y %H:%M:%S GMT", &tm);
  return std::string(buf, n);
}

std::string Response(int code, absl::string_view reason, absl::string_view content_type,
                     absl::string_view body, bool head_only, absl::string_view extra_headers = "") {
  std::string out = absl::StrCat(
      "HTTP/1.1 ", code, " ", reason, "\r\nDate: ", HttpDate(), "\r\nContent-Type: ", content_type,
      "\r\nContent-Length: ", body.size(), "\r\n", extra_headers, "Connection: close\r\n\r\n");
  if (!head_only) out.append(body.data(), body.size());
  return out;
}

std::string Error(int code, absl::string_view reason, absl::string_view extra_headers = "") {
  return Response(code, reason, "text/plain; charset=utf-8", absl::StrCat(code, " ", reason, "\n"),
                  false, extra_headers);
}

bool IsTokenChar(char c) {
  return absl::ascii_isalnum(static_cast<unsigned char>(c)) ||
         std::strchr("!#$%&'*+-.^_`|~", c) != nullptr;
}

bool IsToken(absl::string_view s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), IsTokenChar);
}

// Visible ASCII, space, tab and bytes >= 0x80 (obs-text); no other control characters.
bool IsFieldText(absl::string_view s) {
  return std::all_of(s.begin(), s.end(), [](char c) {
    const auto u = static_cast<unsigned char>(c);
    return u >= 0x20 ? u != 0x7f : u == '\t';
  });
}

// Where the request head ends (just past its blank line), or npos while incomplete.
size_t HeadEnd(absl::string_view buffer) {
  const size_t crlf = buffer.find("\r\n\r\n");
  const size_t lf = buffer.find("\n\n");
  if (crlf == absl::string_view::npos && lf == absl::string_view::npos)
    return absl::string_view::npos;
  if (lf == absl::string_view::npos || (crlf != absl::string_view::npos && crlf < lf)) {
    return crlf + 4;
  }
  return lf + 2;
}

void CloseFd(int fd) {
  if (fd >= 0) ::close(fd);
}

struct Connection {
  enum class State { kReading, kWriting, kDraining };
  int fd = -1;
  State state = State::kReading;
  std::string in;
  std::string out;
  size_t sent = 0;
  Clock::time_point deadline;
};

}  // namespace

std::string HttpRespond(absl::string_view request_head, const MetricsRegistry* registry,
                        const std::function<bool()>& healthy) {
  std::vector<absl::string_view> lines = absl::StrSplit(request_head, '\n');
  for (absl::string_view& line : lines) absl::ConsumeSuffix(&line, "\r");
  while (!lines.empty() && lines.back().empty()) lines.pop_back();
  if (lines.empty()) return Error(400, "Bad Request");

  const std::vector<absl::string_view> parts = absl::StrSplit(lines[0], ' ');
  if (parts.size() != 3 || !IsToken(parts[0]) || parts[1].empty() || !IsFieldText(parts[1])) {
    return Error(400, "Bad Request");
  }
  const absl::string_view method = parts[0];
  absl::string_view target = parts[1];
  const absl::string_view version = parts[2];
  if (version != "HTTP/1.1" && version != "HTTP/1.0") {
    const bool well_formed = version.size() == 8 && absl::StartsWith(version, "HTTP/") &&
                             absl::ascii_isdigit(static_cast<unsigned char>(version[5])) &&
                             version[6] == '.' &&
                             absl::ascii_isdigit(static_cast<unsigned char>(version[7]));
    return well_formed ? Error(505, "HTTP Version Not Supported") : Error(400, "Bad Request");
  }
  bool has_host = false;
  for (size_t i = 1; i < lines.size(); ++i) {
    const size_t colon = lines[i].find(':');
    if (colon == absl::string_view::npos || !IsToken(lines[i].substr(0, colon)) ||
        !IsFieldText(lines[i])) {
      return Error(400, "Bad Request");
    }
    if (absl::EqualsIgnoreCase(lines[i].substr(0, colon), "host")) has_host = true;
  }
  if (version == "HTTP/1.1" && !has_host) return Error(400, "Bad Request");

  // Origin form "/path?query", or absolute form "http://host/path" (RFC 9112 3.2.2).
  if (absl::ConsumePrefix(&target, "http://") || absl::ConsumePrefix(&target, "https://")) {
    const size_t slash = target.find('/');
    target = slash == absl::string_view::npos ? "/" : target.substr(slash);
  }
  if (target[0] != '/') return Error(400, "Bad Request");
  const absl::string_view path = target.substr(0, target.find_first_of("?#"));

  const bool is_metrics = path == "/metrics";
  const bool is_healthz = path == "/healthz";
  if (!is_metrics && !is_healthz) return Error(404, "Not Found");
  const bool head_only = method == "HEAD";
  if (method != "GET" && !head_only) {
    return Error(405, "Method Not Allowed", "Allow: GET, HEAD\r\n");
  }
  if (is_healthz) {
    const bool ok = !healthy || healthy();
    return Response(ok ? 200 : 503, ok ? "OK" : "Service Unavailable", "text/plain; charset=utf-8",
                    ok ? "ok\n" : "unavailable\n", head_only);
  }
  const std::string body = registry != nullptr ? registry->Render() : std::string();
  return Response(200, "OK", kTextFormatContentType, body, head_only);
}

bool HttpEndpoint::ParseAddress(const std::string& address, HttpEndpointOptions* options) {
  const size_t colon = address.rfind(':');
  if (colon == std::string::npos) return false;
  std::string host = address.substr(0, colon);
  const std::string port = address.substr(colon + 1);
  if (host.size() >= 2 && host.front() == '[' && host.back() == ']') {
    host = host.substr(1, host.size() - 2);
  } else if (host.find(':') != std::string::npos) {
    return false;  // an IPv6 address needs brackets
  }
  int value = 0;
  if (port.empty() || port.size() > 5 ||
      !std::all_of(port.begin(), port.end(), [](char c) { return c >= '0' && c <= '9'; }) ||
      !absl::SimpleAtoi(port, &value) || value > 65535) {
    return false;
  }
  options->host = host.empty() ? "0.0.0.0" : host;
  options->port = value;
  return true;
}

absl::StatusOr<std::unique_ptr<HttpEndpoint>> HttpEndpoint::Start(
    const HttpEndpointOptions& options, const MetricsRegistry* registry) {
  const std::string where = absl::StrCat(options.host, ":", options.port);
  if (options.port < 0 || options.port > 65535 || options.max_connections < 1 ||
      options.max_request_bytes < 64 || options.connection_timeout.count() <= 0) {
    return absl::InvalidArgumentError(absl::StrCat("metrics endpoint ", where, ": bad options"));
  }
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  hints.ai_flags = AI_PASSIVE | AI_NUMERICSERV;
  addrinfo* found = nullptr;
  const std::string port_text = std::to_string(options.port);
  const int gai = ::getaddrinfo(options.host.c_str(), port_text.c_str(), &hints, &found);
  if (gai != 0) {
    return absl::UnavailableError(
        absl::StrCat("metrics endpoint ", where, ": cannot resolve: ", gai_strerror(gai)));
  }
  int listen_fd = -1;
  std::string error = "no address";
  for (addrinfo* a = found; a != nullptr && listen_fd < 0; a = a->ai_next) {
    const int fd = ::socket(a->ai_family, a->ai_socktype | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
    if (fd < 0) {
      error = std::strerror(errno);
      continue;
    }
    const int one = 1;
    ::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof(one));
    if (::bind(fd, a->ai_addr, a->ai_addrlen) != 0 || ::listen(fd, 64) != 0) {
      error = std::strerror(errno);
      CloseFd(fd);
      continue;
    }
    listen_fd = fd;
  }
  ::freeaddrinfo(found);
  if (listen_fd < 0) {
    return absl::UnavailableError(
        absl::StrCat("metrics endpoint ", where, ": cannot listen: ", error));
  }
  sockaddr_storage bound{};
  socklen_t bound_len = sizeof(bound);
  int port = options.port;
  if (::getsockname(listen_fd, reinterpret_cast<sockaddr*>(&bound), &bound_len) == 0) {
    if (bound.ss_family == AF_INET) {
      port = ntohs(reinterpret_cast<const sockaddr_in*>(&bound)->sin_port);
    } else if (bound.ss_family == AF_INET6) {
      port = ntohs(reinterpret_cast<const sockaddr_in6*>(&bound)->sin6_port);
    }
  }
  int wake[2];
  if (::pipe2(wake, O_NONBLOCK | O_CLOEXEC) != 0) {
    const std::string why = std::strerror(errno);
    CloseFd(listen_fd);
    return absl::UnavailableError(absl::StrCat("metrics endpoint ", where, ": pipe: ", why));
  }
  return std::unique_ptr<HttpEndpoint>(
      new HttpEndpoint(options, registry, listen_fd, port, wake[0], wake[1]));
}

HttpEndpoint::HttpEndpoint(const HttpEndpointOptions& options, const MetricsRegistry* registry,
                           int listen_fd, int port, int wake_read, int wake_write)
    : options_(options),
      registry_(registry),
      listen_fd_(listen_fd),
      port_(port),
      wake_read_(wake_read),
      wake_write_(wake_write) {
  thread_ = std::thread([this] { Run(); });
}

HttpEndpoint::~HttpEndpoint() {
  Stop();
  CloseFd(listen_fd_);
  CloseFd(wake_read_);
  CloseFd(wake_write_);
}

void HttpEndpoint::Stop() {
  absl::MutexLock lock(&stop_mutex_);
  if (!stopping_.exchange(true)) {
    const char byte = 0;
    [[maybe_unused]] const ssize_t n = ::write(wake_write_, &byte, 1);
  }
  if (thread_.joinable() && thread_.get_id() != std::this_thread::get_id()) thread_.join();
}

namespace {

// The connections of an endpoint's thread and the steps of serving them: accept, read a
// request, route it to its response, write that, and close what is done or past its deadline.
class ConnectionLoop {
 public:
  ConnectionLoop(const HttpEndpointOptions& options, const MetricsRegistry* registry, int listen_fd,
                 int wake_read)
      : options_(options), registry_(registry), listen_fd_(listen_fd), wake_read_(wake_read) {}
  ~ConnectionLoop() {
    for (Connection& c : connections_) Close(c);
  }
  ConnectionLoop(const ConnectionLoop&) = delete;
  ConnectionLoop& operator=(const ConnectionLoop&) = delete;

  // Serves until 'stopping' is set (or poll() fails with an errno that only a bug gives).
  void Run(const std::atomic<bool>& stopping);

 private:
  // The poll() set: [0] the wake pipe, [1] the listening socket (-1 while not accepting), then
  // one per connection. Returns the timeout in ms: the nearest deadline, kPollMs at most.
  int PreparePoll(Clock::time_point now, bool accepting);
  // Reads or writes each connection poll() found ready.
  void ServeReady();
  void DrainWakePipe() const;
  // Takes pending connections while there is room; pauses accepting for 100 ms when out of
  // descriptors or memory.
  void Accept();
  // Reads what is there (64 KiB at most per call, so that a client that floods cannot starve
  // the others); answers once the request head is complete.
  void ReadRequest(Connection& c);
  // Once 'c' holds a whole request head, starts its answer; 431 once it holds too much.
  void Route(Connection& c);
  // Closes connections past their deadline (408 first when the request had not arrived) and
  // drops every closed one.
  void Expire();

  static void Respond(Connection& c, std::string response);
  // Sends what is pending; once all of it is out, half-closes and starts draining.
  static void Write(Connection& c);
  static void Close(Connection& c);

  const HttpEndpointOptions& options_;
  const MetricsRegistry* registry_;
  const int listen_fd_;
  const int wake_read_;
  std::vector<Connection> connections_;
  std::vector<pollfd> fds_;
  Clock::time_point accept_paused_until_;
};

void ConnectionLoop::Run(const std::atomic<bool>& stopping) {
  while (!stopping.load()) {
    const Clock::time_point now = Clock::now();
    const bool accepting = static_cast<int>(connections_.size()) < options_.max_connections &&
                           now >= accept_paused_until_;
    const int timeout_ms = PreparePoll(now, accepting);
    const int ready = ::poll(fds_.data(), fds_.size(), timeout_ms);
    if (stopping.load()) break;
    if (ready < 0 && errno != EINTR && errno != ENOMEM) break;  // EFAULT, EINVAL: a bug
    if (ready > 0) {
      ServeReady();
      if (fds_[0].revents & POLLIN) DrainWakePipe();
      if (accepting && (fds_[1].revents & POLLIN)) Accept();
    }
    Expire();
  }
}

int ConnectionLoop::PreparePoll(Clock::time_point now, bool accepting) {
  fds_.clear();
  fds_.push_back({wake_read_, POLLIN, 0});
  fds_.push_back({accepting ? listen_fd_ : -1, POLLIN, 0});
  int timeout_ms = kPollMs;
  for (const Connection& c : connections_) {
    const short events = c.state == Connection::State::kWriting ? POLLOUT : POLLIN;
    fds_.push_back({c.fd, events, 0});
    const auto left = std::chrono::ceil<std::chrono::milliseconds>(c.deadline - now).count();
    timeout_ms = std::clamp(static_cast<int>(std::min<int64_t>(left, kPollMs)), 0, timeout_ms);
  }
  if (!accepting && now < accept_paused_until_) timeout_ms = std::min(timeout_ms, 10);
  return timeout_ms;
}

void ConnectionLoop::ServeReady() {
  for (size_t i = 0; i < connections_.size(); ++i) {
    Connection& c = connections_[i];
    const short revents = fds_[i + 2].revents;
    if (revents == 0 || c.fd < 0) continue;
    if (c.state == Connection::State::kWriting) {
      if (revents & (POLLERR | POLLNVAL)) {
        Close(c);
      } else {
        Write(c);
      }
    } else {
      ReadRequest(c);
    }
  }
}

void ConnectionLoop::DrainWakePipe() const {
  char drain[16];
  while (::read(wake_read_, drain, sizeof(drain)) > 0) {
  }
}

void ConnectionLoop::Accept() {
  while (static_cast<int>(connections_.size()) < options_.max_connections) {
    const int fd = ::accept4(listen_fd_, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
    if (fd < 0) {
      if (errno == EMFILE || errno == ENFILE || errno == ENOBUFS || errno == ENOMEM) {
        accept_paused_until_ = Clock::now() + std::chrono::milliseconds(100);
      }
      break;  // EAGAIN, ECONNABORTED, EINTR: try again at the next poll
    }
    Connection c;
    c.fd = fd;
    c.deadline = Clock::now() + options_.connection_timeout;
    connections_.push_back(std::move(c));
    ReadRequest(connections_.back());  // the request is often there already
  }
}

void ConnectionLoop::ReadRequest(Connection& c) {
  char buf[4096];
  for (int round = 0; round < 16 && c.fd >= 0 && c.state != Connection::State::kWriting; ++round) {
    const ssize_t n = ::recv(c.fd, buf, sizeof(buf), MSG_DONTWAIT);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) return;
    if (n <= 0) {  // end of stream or an error
      if (c.state == Connection::State::kReading && !c.in.empty() && n == 0) {
        Respond(c, Error(400, "Bad Request"));  // half a request, then the client stopped
      }
      if (c.fd >= 0 && c.state != Connection::State::kWriting) Close(c);
      return;
    }
    if (c.state == Connection::State::kDraining) continue;  // discard
    c.in.append(buf, static_cast<size_t>(n));
    Route(c);
  }
}

void ConnectionLoop::Route(Connection& c) {
  const size_t end = HeadEnd(c.in);
  if (end != std::string::npos && end <= options_.max_request_bytes) {
    Respond(c, HttpRespond(absl::string_view(c.in).substr(0, end), registry_, options_.healthy));
  } else if (c.in.size() > options_.max_request_bytes) {
    Respond(c, Error(431, "Request Header Fields Too Large"));
  }
}

void ConnectionLoop::Expire() {
  const Clock::time_point now = Clock::now();
  for (Connection& c : connections_) {
    if (c.fd < 0 || now < c.deadline) continue;
    if (c.state == Connection::State::kReading) {
      const std::string timeout = Error(408, "Request Timeout");
      [[maybe_unused]] const ssize_t n =
          ::send(c.fd, timeout.data(), timeout.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
    }
    Close(c);
  }
  connections_.erase(std::remove_if(connections_.begin(), connections_.end(),
                                    [](const Connection& c) { return c.fd < 0; }),
                     connections_.end());
}

void ConnectionLoop::Respond(Connection& c, std::string response) {
  c.out = std::move(response);
  c.sent = 0;
  c.state = Connection::State::kWriting;
  Write(c);
}

void ConnectionLoop::Write(Connection& c) {
  while (c.sent < c.out.size()) {
    const ssize_t n =
        ::send(c.fd, c.out.data() + c.sent, c.out.size() - c.sent, MSG_NOSIGNAL | MSG_DONTWAIT);
    if (n > 0) {
      c.sent += static_cast<size_t>(n);
    } else if (n < 0 && errno == EINTR) {
      continue;
    } else if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
      return;
    } else {
      Close(c);
      return;
    }
  }
  ::shutdown(c.fd, SHUT_WR);
  c.state = Connection::State::kDraining;
  c.deadline = std::min(c.deadline, Clock::now() + kDrainTime);
}

void ConnectionLoop::Close(Connection& c) {
  CloseFd(c.fd);
  c.fd = -1;
}

}  // namespace

void HttpEndpoint::Run() {
  ConnectionLoop loop(options_, registry_, listen_fd_, wake_read_);
  loop.Run(stopping_);
}

}  // namespace mirage::server::metrics
