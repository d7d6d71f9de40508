#include "server/metrics/http_endpoint.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <random>
#include <string>
#include <thread>

#include "absl/strings/str_cat.h"

namespace mirage::server::metrics {
namespace {

using ::testing::EndsWith;
using ::testing::HasSubstr;
using ::testing::StartsWith;
using Clock = std::chrono::steady_clock;

// A connected client socket (closed on destruction).
class Client {
 public:
  explicit Client(int port) {
    fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_port = htons(static_cast<uint16_t>(port));
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    connected_ = ::connect(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) == 0;
  }
  ~Client() { ::close(fd_); }
  bool connected() const { return connected_; }
  void HalfClose() { ::shutdown(fd_, SHUT_WR); }

  bool Send(absl::string_view data) {
    while (!data.empty()) {
      const ssize_t n = ::send(fd_, data.data(), data.size(), MSG_NOSIGNAL);
      if (n <= 0) return false;
      data.remove_prefix(static_cast<size_t>(n));
    }
    return true;
  }
  // Everything until the server closes, or what came within 'timeout'.
  std::string ReadAll(std::chrono::milliseconds timeout = std::chrono::milliseconds(3000)) {
    std::string out;
    const Clock::time_point end = Clock::now() + timeout;
    for (;;) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(end - Clock::now());
      if (left.count() <= 0) break;
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, static_cast<int>(left.count())) <= 0) break;
      char buf[4096];
      const ssize_t n = ::recv(fd_, buf, sizeof(buf), 0);
      if (n <= 0) break;
      out.append(buf, static_cast<size_t>(n));
    }
    return out;
  }

 private:
  int fd_ = -1;
  bool connected_ = false;
};

std::string Exchange(int port, absl::string_view request) {
  Client c(port);
  EXPECT_TRUE(c.connected());
  c.Send(request);
  return c.ReadAll();
}

std::string Body(const std::string& response) {
  const size_t end = response.find("\r\n\r\n");
  return end == std::string::npos ? "" : response.substr(end + 4);
}

class HttpEndpointTest : public ::testing::Test {
 protected:
  void SetUp() override {
    registry_.AddCounter("demo_total", "A demo counter.", {"k"}).WithLabels({"v"}).Increment(42);
    Start(HttpEndpointOptions{});
  }
  void Start(HttpEndpointOptions options) {
    endpoint_.reset();
    options.host = "127.0.0.1";
    options.port = 0;
    absl::StatusOr<std::unique_ptr<HttpEndpoint>> e = HttpEndpoint::Start(options, &registry_);
    ASSERT_TRUE(e.ok()) << e.status();
    endpoint_ = std::move(*e);
    ASSERT_GT(endpoint_->port(), 0);
  }
  std::string Get(absl::string_view path) {
    return Exchange(endpoint_->port(),
                    absl::StrCat("GET ", path, " HTTP/1.1\r\nHost: x\r\nUser-Agent: t\r\n\r\n"));
  }

  MetricsRegistry registry_;
  std::unique_ptr<HttpEndpoint> endpoint_;
};

TEST_F(HttpEndpointTest, MetricsAnswersTheExposition) {
  const std::string r = Get("/metrics");
  EXPECT_THAT(r, StartsWith("HTTP/1.1 200 OK\r\n"));
  EXPECT_THAT(r, HasSubstr("\r\nContent-Type: text/plain; version=0.0.4; charset=utf-8\r\n"));
  EXPECT_THAT(r, HasSubstr("\r\nConnection: close\r\n"));
  const std::string body = Body(r);
  EXPECT_EQ(body, registry_.Render());
  EXPECT_THAT(r, HasSubstr(absl::StrCat("\r\nContent-Length: ", body.size(), "\r\n")));
  EXPECT_THAT(body, HasSubstr("demo_total{k=\"v\"} 42\n"));
  // A query string and HTTP/1.0 without Host are fine too.
  EXPECT_THAT(Exchange(endpoint_->port(), "GET /metrics?x=1 HTTP/1.0\r\n\r\n"),
              StartsWith("HTTP/1.1 200 OK\r\n"));
}

TEST_F(HttpEndpointTest, HeadHasNoBody) {
  const std::string r = Exchange(endpoint_->port(), "HEAD /metrics HTTP/1.1\r\nHost: x\r\n\r\n");
  EXPECT_THAT(r, StartsWith("HTTP/1.1 200 OK\r\n"));
  EXPECT_THAT(r, EndsWith("\r\n\r\n"));
}

TEST_F(HttpEndpointTest, ErrorsByPathMethodAndSyntax) {
  EXPECT_THAT(Get("/"), StartsWith("HTTP/1.1 404 Not Found\r\n"));
  EXPECT_THAT(Get("/metricsx"), StartsWith("HTTP/1.1 404 "));
  const std::string post = Exchange(
      endpoint_->port(), "POST /metrics HTTP/1.1\r\nHost: x\r\nContent-Length: 3\r\n\r\nabc");
  EXPECT_THAT(post, StartsWith("HTTP/1.1 405 Method Not Allowed\r\n"));
  EXPECT_THAT(post, HasSubstr("\r\nAllow: GET, HEAD\r\n"));
  for (const char* bad :
       {"hello\r\n\r\n", "GET /metrics\r\n\r\n", "GET  /metrics HTTP/1.1\r\n\r\n",
        "GET metrics HTTP/1.1\r\nHost: x\r\n\r\n",
        "GET /metrics HTTP/1.1\r\n\r\n",  // 1.1 needs Host
        "GET /metrics HTTP/1.1\r\nno colon\r\n\r\n", "GET /metrics HTTP/1.1\r\nHo st: x\r\n\r\n",
        "GET /met\x01rics HTTP/1.1\r\nHost: x\r\n\r\n", "\r\n\r\n"}) {
    EXPECT_THAT(Exchange(endpoint_->port(), bad), StartsWith("HTTP/1.1 400 Bad Request\r\n"))
        << bad;
  }
  EXPECT_THAT(Exchange(endpoint_->port(), "GET /metrics HTTP/2.0\r\nHost: x\r\n\r\n"),
              StartsWith("HTTP/1.1 505 "));
  // Half a request, then the client half-closes.
  Client c(endpoint_->port());
  c.Send("GET /metr");
  c.HalfClose();
  EXPECT_THAT(c.ReadAll(), StartsWith("HTTP/1.1 400 "));
  EXPECT_THAT(Get("/metrics"), StartsWith("HTTP/1.1 200 "));
}

TEST_F(HttpEndpointTest, HealthzFollowsTheCallback) {
  EXPECT_THAT(Get("/healthz"), StartsWith("HTTP/1.1 200 OK\r\n"));
  HttpEndpointOptions options;
  options.healthy = [] { return false; };
  Start(options);
  EXPECT_THAT(Get("/healthz"), StartsWith("HTTP/1.1 503 "));
}

TEST_F(HttpEndpointTest, OversizedHeadIsRefusedAndServingGoesOn) {
  const std::string big = absl::StrCat(
      "GET /metrics HTTP/1.1\r\nHost: x\r\nX-Big: ", std::string(64 * 1024, 'a'), "\r\n\r\n");
  EXPECT_THAT(Exchange(endpoint_->port(), big),
              StartsWith("HTTP/1.1 431 Request Header Fields Too Large\r\n"));
  // No blank line at all, just a long stream.
  Client c(endpoint_->port());
  c.Send(std::string(9000, 'G'));
  EXPECT_THAT(c.ReadAll(), StartsWith("HTTP/1.1 431 "));
  EXPECT_THAT(Get("/metrics"), StartsWith("HTTP/1.1 200 "));
}

TEST_F(HttpEndpointTest, RequestsSentByteByByteAreServed) {
  Client c(endpoint_->port());
  for (char ch : std::string("GET /metrics HTTP/1.1\r\nHost: x\r\n\r\n")) {
    c.Send(absl::string_view(&ch, 1));
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  EXPECT_THAT(c.ReadAll(), StartsWith("HTTP/1.1 200 "));
}

TEST_F(HttpEndpointTest, SilentClientsDelayNobodyAndTimeOut) {
  HttpEndpointOptions options;
  options.connection_timeout = std::chrono::milliseconds(700);
  Start(options);
  Client silent(endpoint_->port());
  ASSERT_TRUE(silent.connected());
  const Clock::time_point t0 = Clock::now();
  EXPECT_THAT(Get("/metrics"), StartsWith("HTTP/1.1 200 "));
  EXPECT_LT(Clock::now() - t0, std::chrono::milliseconds(300));
  // The silent one is told 408 and closed once its time is up.
  const std::string timed_out = silent.ReadAll(std::chrono::milliseconds(3000));
  EXPECT_THAT(timed_out, StartsWith("HTTP/1.1 408 Request Timeout\r\n"));
  EXPECT_GE(Clock::now() - t0, std::chrono::milliseconds(600));
}

TEST_F(HttpEndpointTest, FullHouseWaitsAtMostTheTimeout) {
  HttpEndpointOptions options;
  options.connection_timeout = std::chrono::milliseconds(500);
  options.max_connections = 2;
  Start(options);
  Client a(endpoint_->port());
  Client b(endpoint_->port());
  std::this_thread::sleep_for(std::chrono::milliseconds(50));  // both accepted
  const Clock::time_point t0 = Clock::now();
  EXPECT_THAT(Get("/metrics"), StartsWith("HTTP/1.1 200 "));  // waits in the backlog
  const auto waited = Clock::now() - t0;
  EXPECT_GT(waited, std::chrono::milliseconds(300));
  EXPECT_LT(waited, std::chrono::milliseconds(2000));
}

TEST_F(HttpEndpointTest, StopIsPromptWithClientsConnected) {
  Client silent(endpoint_->port());
  Client half(endpoint_->port());
  half.Send("GET /metrics HTTP/1.1\r\n");
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  const Clock::time_point t0 = Clock::now();
  endpoint_->Stop();
  EXPECT_LT(Clock::now() - t0, std::chrono::milliseconds(200));
  endpoint_->Stop();                                               // idempotent
  EXPECT_EQ(silent.ReadAll(std::chrono::milliseconds(1000)), "");  // closed, nothing sent
  endpoint_.reset();
}

TEST_F(HttpEndpointTest, ClientsThatVanishOrSendGarbageNeverHurtIt) {
  std::mt19937 rng(7);
  for (int i = 0; i < 200; ++i) {
    std::string junk(static_cast<size_t>(rng() % 300), '\0');
    for (char& ch : junk) ch = static_cast<char>(rng() % 256);
    if (i % 3 == 0) junk += "\r\n\r\n";
    Client c(endpoint_->port());
    c.Send(junk);
    if (i % 2 == 0) continue;  // gone without reading
    c.HalfClose();             // the rest: done sending, waiting for the answer
    const std::string r = c.ReadAll(std::chrono::milliseconds(2000));
    if (!junk.empty()) {
      EXPECT_THAT(r, StartsWith("HTTP/1.1 4")) << i;
    }
  }
  {
    Client rude(endpoint_->port());  // asks, then never reads and resets
    rude.Send("GET /metrics HTTP/1.1\r\nHost: x\r\n\r\n");
  }
  EXPECT_THAT(Get("/metrics"), StartsWith("HTTP/1.1 200 "));
}

TEST_F(HttpEndpointTest, AFloodingClientDoesNotStarveOthers) {
  std::atomic<bool> done{false};
  std::thread flood([&] {
    Client c(endpoint_->port());
    const std::string junk(64 * 1024, 'x');
    while (!done.load() && c.Send(junk)) {
    }
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  const Clock::time_point t0 = Clock::now();
  for (int i = 0; i < 5; ++i) EXPECT_THAT(Get("/metrics"), StartsWith("HTTP/1.1 200 "));
  EXPECT_LT(Clock::now() - t0, std::chrono::milliseconds(1000));
  done = true;
  flood.join();
}

TEST(HttpEndpointStartTest, BusyPortIsUnavailable) {
  MetricsRegistry registry;
  absl::StatusOr<std::unique_ptr<HttpEndpoint>> first =
      HttpEndpoint::Start(HttpEndpointOptions{}, &registry);
  ASSERT_TRUE(first.ok()) << first.status();
  HttpEndpointOptions same;
  same.port = (*first)->port();
  absl::StatusOr<std::unique_ptr<HttpEndpoint>> second = HttpEndpoint::Start(same, &registry);
  ASSERT_FALSE(second.ok());
  EXPECT_EQ(second.status().code(), absl::StatusCode::kUnavailable);
  EXPECT_THAT(std::string(second.status().message()), HasSubstr("cannot listen"));
  HttpEndpointOptions nowhere;
  nowhere.host = "no-such-host.invalid";
  EXPECT_FALSE(HttpEndpoint::Start(nowhere, &registry).ok());
}

TEST(HttpEndpointStartTest, ParseAddress) {
  HttpEndpointOptions o;
  ASSERT_TRUE(HttpEndpoint::ParseAddress("127.0.0.1:9464", &o));
  EXPECT_EQ(o.host, "127.0.0.1");
  EXPECT_EQ(o.port, 9464);
  ASSERT_TRUE(HttpEndpoint::ParseAddress("[::1]:0", &o));
  EXPECT_EQ(o.host, "::1");
  EXPECT_EQ(o.port, 0);
  ASSERT_TRUE(HttpEndpoint::ParseAddress(":80", &o));
  EXPECT_EQ(o.host, "0.0.0.0");
  for (const char* bad : {"", "host", "host:", "host:65536", "host:-1", "host:8x", "::1:80"}) {
    EXPECT_FALSE(HttpEndpoint::ParseAddress(bad, &o)) << bad;
  }
}

TEST(HttpRespondTest, AbsoluteFormTargets) {
  EXPECT_THAT(HttpRespond("GET http://h:1/metrics HTTP/1.1\r\nHost: h\r\n\r\n", nullptr, nullptr),
              StartsWith("HTTP/1.1 200 "));
  EXPECT_THAT(HttpRespond("GET http://h:1 HTTP/1.1\r\nHost: h\r\n\r\n", nullptr, nullptr),
              StartsWith("HTTP/1.1 404 "));
  EXPECT_THAT(HttpRespond("GET /metrics HTTP/1.1\nHost: h\n\n", nullptr, nullptr),
              StartsWith("HTTP/1.1 200 "));  // bare LF line ends are tolerated
}

}  // namespace
}  // namespace mirage::server::metrics
