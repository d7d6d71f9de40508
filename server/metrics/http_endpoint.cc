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
  std::lock_guard<std::mutex> lock(stop_mutex_);
  if (!stopping_.exchange(true)) {
    const char byte = 0;
    [[maybe_unused]] const ssize_t n = ::write(wake_write_, &byte, 1);
  }
  if (thread_.joinable() && thread_.get_id() != std::this_thread::get_id()) thread_.join();
}

void HttpEndpoint::Run() {
  std::vector<Connection> connections;
  std::vector<pollfd> fds;
  Clock::time_point accept_paused_until;
  auto close_connection = [](Connection& c) {
    CloseFd(c.fd);
    c.fd = -1;
  };
  // Sends what is pending; once all of it is out, half-closes and starts draining.
  auto flush = [&](Connection& c) {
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
        close_connection(c);
        return;
      }
    }
    ::shutdown(c.fd, SHUT_WR);
    c.state = Connection::State::kDraining;
    c.deadline = std::min(c.deadline, Clock::now() + kDrainTime);
  };
  auto respond = [&](Connection& c, std::string response) {
    c.out = std::move(response);
    c.sent = 0;
    c.state = Connection::State::kWriting;
    flush(c);
  };
  // Reads what is there (64 KiB at most per call, so that a client that floods cannot starve
  // the others); answers once the request head is complete.
  auto read_some = [&](Connection& c) {
    char buf[4096];
    for (int round = 0; round < 16 && c.fd >= 0 && c.state != Connection::State::kWriting;
         ++round) {
      const ssize_t n = ::recv(c.fd, buf, sizeof(buf), MSG_DONTWAIT);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) return;
      if (n <= 0) {  // end of stream or an error
        if (c.state == Connection::State::kReading && !c.in.empty() && n == 0) {
          respond(c, Error(400, "Bad Request"));  // half a request, then the client stopped
        }
        if (c.fd >= 0 && c.state != Connection::State::kWriting) close_connection(c);
        return;
      }
      if (c.state == Connection::State::kDraining) continue;  // discard
      c.in.append(buf, static_cast<size_t>(n));
      const size_t end = HeadEnd(c.in);
      if (end != std::string::npos && end <= options_.max_request_bytes) {
        respond(c,
                HttpRespond(absl::string_view(c.in).substr(0, end), registry_, options_.healthy));
      } else if (c.in.size() > options_.max_request_bytes) {
        respond(c, Error(431, "Request Header Fields Too Large"));
      }
    }
  };

  while (!stopping_.load()) {
    const Clock::time_point now = Clock::now();
    fds.clear();
    fds.push_back({wake_read_, POLLIN, 0});
    const bool accepting = static_cast<int>(connections.size()) < options_.max_connections &&
                           now >= accept_paused_until;
    fds.push_back({accepting ? listen_fd_ : -1, POLLIN, 0});
    int timeout_ms = kPollMs;
    for (const Connection& c : connections) {
      const short events = c.state == Connection::State::kWriting ? POLLOUT : POLLIN;
      fds.push_back({c.fd, events, 0});
      const auto left = std::chrono::ceil<std::chrono::milliseconds>(c.deadline - now).count();
      timeout_ms = std::clamp(static_cast<int>(std::min<int64_t>(left, kPollMs)), 0, timeout_ms);
    }
    if (!accepting && now < accept_paused_until) timeout_ms = std::min(timeout_ms, 10);
    const int ready = ::poll(fds.data(), fds.size(), timeout_ms);
    if (stopping_.load()) break;
    if (ready < 0 && errno != EINTR && errno != ENOMEM) break;  // EFAULT, EINVAL: a bug

    for (size_t i = 0; ready > 0 && i < connections.size(); ++i) {
      Connection& c = connections[i];
      const short revents = fds[i + 2].revents;
      if (revents == 0 || c.fd < 0) continue;
      if (c.state == Connection::State::kWriting) {
        if (revents & (POLLERR | POLLNVAL)) {
          close_connection(c);
        } else {
          flush(c);
        }
      } else {
        read_some(c);
      }
    }
    if (ready > 0 && (fds[0].revents & POLLIN)) {
      char drain[16];
      while (::read(wake_read_, drain, sizeof(drain)) > 0) {
      }
    }
    if (ready > 0 && accepting && (fds[1].revents & POLLIN)) {
      while (static_cast<int>(connections.size()) < options_.max_connections) {
        const int fd = ::accept4(listen_fd_, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
        if (fd < 0) {
          if (errno == EMFILE || errno == ENFILE || errno == ENOBUFS || errno == ENOMEM) {
            accept_paused_until = Clock::now() + std::chrono::milliseconds(100);
          }
          break;  // EAGAIN, ECONNABORTED, EINTR: try again at the next poll
        }
        Connection c;
        c.fd = fd;
        c.deadline = Clock::now() + options_.connection_timeout;
        connections.push_back(std::move(c));
        read_some(connections.back());  // the request is often there already
      }
    }
    const Clock::time_point after = Clock::now();
    for (Connection& c : connections) {
      if (c.fd < 0 || after < c.deadline) continue;
      if (c.state == Connection::State::kReading) {
        const std::string timeout = Error(408, "Request Timeout");
        [[maybe_unused]] const ssize_t n =
            ::send(c.fd, timeout.data(), timeout.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
      }
      close_connection(c);
    }
    connections.erase(std::remove_if(connections.begin(), connections.end(),
                                     [](const Connection& c) { return c.fd < 0; }),
                      connections.end());
  }
  for (Connection& c : connections) close_connection(c);
}

}  // namespace mirage::server::metrics
