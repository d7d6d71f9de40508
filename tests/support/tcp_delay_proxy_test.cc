#include "tests/support/tcp_delay_proxy.h"

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

// The proxy's own tests, against an echo server on a real socket. Time bounds: a lower bound is
// exact (the proxy never releases a chunk early); an upper bound is generous (2 s of slack), as
// the tests run beside other load.
namespace mirage::testing {
namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;
constexpr milliseconds kSlack(2000);

sockaddr_in Loopback(int port) {
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<uint16_t>(port));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  return addr;
}

void NoDelay(int fd) {
  const int one = 1;
  setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof(one));
}

double Ms(Clock::duration d) { return std::chrono::duration<double, std::milli>(d).count(); }

// Echoes every connection's bytes back, a thread each, until the peer closes or it is destroyed.
class EchoServer {
 public:
  EchoServer() {
    listen_fd_ = socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in addr = Loopback(0);
    socklen_t len = sizeof(addr);
    if (bind(listen_fd_, reinterpret_cast<sockaddr*>(&addr), len) == 0 &&
        listen(listen_fd_, 16) == 0 &&
        getsockname(listen_fd_, reinterpret_cast<sockaddr*>(&addr), &len) == 0) {
      port_ = ntohs(addr.sin_port);
    }
    acceptor_ = std::thread([this] { AcceptLoop(); });
  }
  EchoServer(const EchoServer&) = delete;
  EchoServer& operator=(const EchoServer&) = delete;
  ~EchoServer() {
    stop_ = true;
    acceptor_.join();
    for (std::thread& t : echoes_) t.join();
    close(listen_fd_);
  }
  int port() const { return port_; }

 private:
  void AcceptLoop() {
    while (!stop_) {
      pollfd p{listen_fd_, POLLIN, 0};
      if (poll(&p, 1, 20) <= 0) continue;
      const int fd = accept(listen_fd_, nullptr, nullptr);
      if (fd < 0) continue;
      NoDelay(fd);
      echoes_.emplace_back([this, fd] { Echo(fd); });
    }
  }
  void Echo(int fd) {
    char buffer[4096];
    while (!stop_) {
      pollfd p{fd, POLLIN, 0};
      if (poll(&p, 1, 20) <= 0) continue;
      const ssize_t n = read(fd, buffer, sizeof(buffer));
      if (n <= 0) break;
      if (send(fd, buffer, static_cast<size_t>(n), MSG_NOSIGNAL) != n) break;
    }
    close(fd);
  }

  int listen_fd_ = -1;
  int port_ = 0;
  std::atomic<bool> stop_{false};
  std::thread acceptor_;
  std::vector<std::thread> echoes_;  // the acceptor's until destruction
};

int Connect(int port) {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  const sockaddr_in addr = Loopback(port);
  if (connect(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof(addr)) != 0) {
    close(fd);
    return -1;
  }
  NoDelay(fd);
  return fd;
}

bool Send(int fd, const std::string& bytes) {
  return send(fd, bytes.data(), bytes.size(), MSG_NOSIGNAL) == static_cast<ssize_t>(bytes.size());
}

struct ReadResult {
  std::string bytes;
  bool closed = false;  // an orderly end of stream
  int error = 0;        // errno of a failed read (ECONNRESET for a reset)
};

// Reads until 'want' bytes have come, the stream ends or fails, or 'timeout' passes.
ReadResult ReadFor(int fd, size_t want, Clock::duration timeout) {
  ReadResult r;
  const Clock::time_point end = Clock::now() + timeout;
  char buffer[4096];
  while (r.bytes.size() < want) {
    const auto left = std::chrono::duration_cast<milliseconds>(end - Clock::now()).count();
    if (left <= 0) break;
    pollfd p{fd, POLLIN, 0};
    if (poll(&p, 1, static_cast<int>(left)) <= 0) continue;
    const ssize_t n = read(fd, buffer, std::min(sizeof(buffer), want - r.bytes.size()));
    if (n == 0) r.closed = true;
    if (n < 0) r.error = errno;
    if (n <= 0) break;
    r.bytes.append(buffer, static_cast<size_t>(n));
  }
  return r;
}

std::string Record(int i) {
  char text[16];
  std::snprintf(text, sizeof(text), "%07d\n", i);
  return text;
}

bool WaitFor(const std::function<bool()>& done, Clock::duration timeout) {
  const Clock::time_point end = Clock::now() + timeout;
  while (!done()) {
    if (Clock::now() > end) return false;
    std::this_thread::sleep_for(milliseconds(5));
  }
  return true;
}

class Client {
 public:
  explicit Client(int port) : fd_(Connect(port)) {}
  Client(const Client&) = delete;
  Client& operator=(const Client&) = delete;
  ~Client() {
    if (fd_ >= 0) close(fd_);
  }
  int fd() const { return fd_; }
  // Sends 'bytes' and waits for their echo; the time it took, or -1 ms if it did not come.
  Clock::duration RoundTrip(const std::string& bytes) {
    const Clock::time_point start = Clock::now();
    if (!Send(fd_, bytes)) return milliseconds(-1);
    if (ReadFor(fd_, bytes.size(), kSlack * 2).bytes != bytes) return milliseconds(-1);
    return Clock::now() - start;
  }

 private:
  int fd_;
};

// Sends 'count' numbered records 'gap' apart and receives their echoes on another thread; each
// record's one-way-and-back delay, in the order received. Fails the test if a record is missing
// or out of order.
std::vector<Clock::duration> NumberedRecords(int fd, int count, milliseconds gap) {
  std::vector<Clock::time_point> sent(count);
  std::vector<Clock::duration> delays;
  std::mutex mutex;
  std::thread receiver([&] {
    std::string pending;
    int next = 0;
    while (next < count) {
      ReadResult r = ReadFor(fd, 1, kSlack * 2);
      if (r.bytes.empty()) break;
      const Clock::time_point now = Clock::now();
      pending += r.bytes;
      while (pending.size() >= 8) {
        EXPECT_EQ(pending.substr(0, 8), Record(next)) << "the byte stream is out of order";
        pending.erase(0, 8);
        std::lock_guard<std::mutex> lock(mutex);
        delays.push_back(now - sent[next]);
        ++next;
      }
    }
  });
  for (int i = 0; i < count; ++i) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      sent[i] = Clock::now();
    }
    EXPECT_TRUE(Send(fd, Record(i)));
    std::this_thread::sleep_for(gap);
  }
  receiver.join();
  EXPECT_EQ(delays.size(), static_cast<size_t>(count));
  return delays;
}

TEST(TcpDelayProxyTest, AFixedDelayIsAppliedEachWay) {
  EchoServer echo;
  TcpDelayProxy proxy(echo.port(), milliseconds(60));
  ASSERT_TRUE(proxy.Start());
  Client client(proxy.port());
  const Clock::duration took = client.RoundTrip("ping");
  std::printf("[measured] 60 ms each way: round trip %.1f ms\n", Ms(took));
  EXPECT_GE(took, milliseconds(120));
  EXPECT_LE(took, milliseconds(120) + kSlack);
  const TcpDelayProxy::Counters c = proxy.counters();
  EXPECT_EQ(c.connections, 1);
  EXPECT_EQ(c.to_server.bytes, 4);
  EXPECT_EQ(c.to_client.bytes, 4);
  EXPECT_EQ(c.to_server.planned.min, milliseconds(60));
  EXPECT_EQ(c.to_client.planned.max, milliseconds(60));
  EXPECT_GE(c.to_client.held.min, milliseconds(60));
}

TEST(TcpDelayProxyTest, OneDirectionOnlyDelaysThatDirection) {
  EchoServer echo;
  TcpDelayProxy proxy(echo.port(), milliseconds(80), TcpDelayProxy::Direction::kToClient);
  ASSERT_TRUE(proxy.Start());
  Client client(proxy.port());
  const Clock::duration took = client.RoundTrip("ping");
  EXPECT_GE(took, milliseconds(80));
  EXPECT_LE(took, milliseconds(80) + kSlack);
  const TcpDelayProxy::Counters c = proxy.counters();
  EXPECT_EQ(c.to_server.planned.max, milliseconds(0));
  EXPECT_EQ(c.to_client.planned.min, milliseconds(80));
}

TEST(TcpDelayProxyTest, JitterSpreadsTheDelaysButKeepsTheByteOrder) {
  EchoServer echo;
  TcpDelayProxy::Options options;
  options.delay = milliseconds(20);
  options.jitter = milliseconds(15);
  options.seed = 7;
  options.direction = TcpDelayProxy::Direction::kToServer;
  TcpDelayProxy proxy(echo.port(), options);
  ASSERT_TRUE(proxy.Start());
  Client client(proxy.port());
  const std::vector<Clock::duration> delays = NumberedRecords(client.fd(), 100, milliseconds(2));
  ASSERT_FALSE(delays.empty());
  const auto [low, high] = std::minmax_element(delays.begin(), delays.end());
  const TcpDelayProxy::Counters c = proxy.counters();
  std::printf(
      "[measured] 20 ms +- 15 ms (normal), %lld chunks: planned %.1f / %.1f / %.1f ms "
      "(min/mean/max), records took %.1f .. %.1f ms\n",
      static_cast<long long>(c.to_server.chunks), Ms(c.to_server.planned.min),
      Ms(c.to_server.planned.mean()), Ms(c.to_server.planned.max), Ms(*low), Ms(*high));
  EXPECT_GE(*high - *low, milliseconds(10));
  EXPECT_LE(*high, milliseconds(20 + 5 * 15) + kSlack);
  EXPECT_GE(c.to_server.planned.max - c.to_server.planned.min, milliseconds(10));
  EXPECT_GE(c.to_server.planned.min, milliseconds(0));
  EXPECT_EQ(c.to_server.bytes, 800);
  EXPECT_EQ(c.to_client.bytes, 800);
}

TEST(TcpDelayProxyTest, UniformJitterStaysWithinItsBounds) {
  EchoServer echo;
  TcpDelayProxy::Options options;
  options.delay = milliseconds(30);
  options.jitter = milliseconds(20);
  options.jitter_kind = TcpDelayProxy::JitterKind::kUniform;
  options.direction = TcpDelayProxy::Direction::kToServer;
  TcpDelayProxy proxy(echo.port(), options);
  ASSERT_TRUE(proxy.Start());
  Client client(proxy.port());
  NumberedRecords(client.fd(), 50, milliseconds(2));
  const TcpDelayProxy::Counters c = proxy.counters();
  // Ordering only moves a chunk to its predecessor's release, which is within the bounds too.
  EXPECT_GE(c.to_server.planned.min, milliseconds(10));
  EXPECT_LE(c.to_server.planned.max, milliseconds(50));
  EXPECT_GE(c.to_server.planned.max - c.to_server.planned.min, milliseconds(10));
  EXPECT_GE(c.to_server.held.min, milliseconds(10));
}

TEST(TcpDelayProxyTest, TheSeedRepeatsTheDraws) {
  EchoServer echo;
  std::vector<std::chrono::microseconds> first;
  for (uint64_t seed : {11, 11, 12}) {
    TcpDelayProxy::Options options;
    options.delay = milliseconds(20);
    options.jitter = milliseconds(10);
    options.seed = seed;
    TcpDelayProxy proxy(echo.port(), options);
    ASSERT_TRUE(proxy.Start());
    Client client(proxy.port());
    ASSERT_GT(client.RoundTrip("one chunk"), milliseconds(0));
    const TcpDelayProxy::Counters c = proxy.counters();
    ASSERT_EQ(c.to_server.chunks, 1);
    first.push_back(c.to_server.planned.min);
  }
  EXPECT_EQ(first[0], first[1]);
  EXPECT_NE(first[0], first[2]);
}

TEST(TcpDelayProxyTest, AStallHoldsDeliveryForItsDurationThenDeliversEverything) {
  EchoServer echo;
  TcpDelayProxy proxy(echo.port(), TcpDelayProxy::Options{});
  ASSERT_TRUE(proxy.Start());
  Client client(proxy.port());
  ASSERT_GT(client.RoundTrip("up"), milliseconds(0));
  const Clock::time_point start = Clock::now();
  proxy.Stall(milliseconds(300), TcpDelayProxy::Direction::kToServer);
  std::string all;
  for (int i = 0; i < 10; ++i) {
    all += Record(i);
    ASSERT_TRUE(Send(client.fd(), Record(i)));
    std::this_thread::sleep_for(milliseconds(5));
  }
  const ReadResult first = ReadFor(client.fd(), 1, milliseconds(300) + kSlack);
  const Clock::duration first_at = Clock::now() - start;
  const ReadResult rest = ReadFor(client.fd(), all.size() - 1, kSlack);
  std::printf("[measured] a 300 ms stall: the first byte back after %.1f ms\n", Ms(first_at));
  EXPECT_GE(first_at, milliseconds(300));
  EXPECT_LE(first_at, milliseconds(300) + kSlack);
  EXPECT_EQ(first.bytes + rest.bytes, all);
  const TcpDelayProxy::Counters c = proxy.counters();
  EXPECT_EQ(c.to_server.stalls, 1);
  EXPECT_EQ(c.to_client.stalls, 0);
  EXPECT_GE(c.to_server.held.max, milliseconds(250));  // the first record waited it out
}

TEST(TcpDelayProxyTest, ARandomStallHoldsTheChunkAndWhatFollows) {
  EchoServer echo;
  TcpDelayProxy::Options options;
  options.stall_probability = 1.0;
  options.stall_duration = milliseconds(150);
  options.direction = TcpDelayProxy::Direction::kToServer;
  TcpDelayProxy proxy(echo.port(), options);
  ASSERT_TRUE(proxy.Start());
  Client client(proxy.port());
  const Clock::duration took = client.RoundTrip("lost once");
  EXPECT_GE(took, milliseconds(150));
  EXPECT_LE(took, milliseconds(150) + kSlack);
  const TcpDelayProxy::Counters c = proxy.counters();
  EXPECT_EQ(c.to_server.stalls, c.to_server.chunks);
  EXPECT_GE(c.to_server.planned.min, milliseconds(150));
  EXPECT_EQ(c.to_client.stalls, 0);
}

TEST(TcpDelayProxyTest, AScheduledStallBeginsAtItsTime) {
  EchoServer echo;
  TcpDelayProxy::Options options;
  options.stall_at = {milliseconds(200)};
  options.stall_duration = milliseconds(300);
  TcpDelayProxy proxy(echo.port(), options);
  const Clock::time_point start = Clock::now();
  ASSERT_TRUE(proxy.Start());
  Client client(proxy.port());
  ASSERT_GT(client.RoundTrip("before"), milliseconds(0));
  EXPECT_EQ(proxy.counters().to_server.stalls, 0);
  std::this_thread::sleep_until(start + milliseconds(250));
  ASSERT_GT(client.RoundTrip("during"), milliseconds(0));
  const Clock::duration back_at = Clock::now() - start;
  EXPECT_GE(back_at, milliseconds(500));  // the window [200, 500) ms after Start()
  EXPECT_LE(back_at, milliseconds(500) + kSlack);
  EXPECT_EQ(proxy.counters().to_server.stalls, 1);
  EXPECT_EQ(proxy.counters().to_client.stalls, 1);
}

TEST(TcpDelayProxyTest, ResetAllResetsTheConnectionAndNewOnesStillWork) {
  EchoServer echo;
  TcpDelayProxy proxy(echo.port(), milliseconds(5));
  ASSERT_TRUE(proxy.Start());
  Client client(proxy.port());
  ASSERT_GT(client.RoundTrip("hello"), milliseconds(0));
  EXPECT_EQ(proxy.ResetAll(), 1);
  const ReadResult r = ReadFor(client.fd(), 1, kSlack);
  EXPECT_TRUE(r.bytes.empty());
  EXPECT_EQ(r.error, ECONNRESET) << "closed: " << r.closed;
  EXPECT_EQ(proxy.counters().resets, 1);
  EXPECT_EQ(proxy.ResetAll(), 0);
  Client again(proxy.port());
  EXPECT_GT(again.RoundTrip("again"), milliseconds(0));
  EXPECT_EQ(proxy.counters().connections, 2);
}

TEST(TcpDelayProxyTest, ARandomResetResetsTheConnection) {
  EchoServer echo;
  TcpDelayProxy::Options options;
  options.reset_probability = 1.0;
  options.direction = TcpDelayProxy::Direction::kToServer;
  TcpDelayProxy proxy(echo.port(), options);
  ASSERT_TRUE(proxy.Start());
  Client client(proxy.port());
  ASSERT_TRUE(Send(client.fd(), "doomed"));
  const ReadResult r = ReadFor(client.fd(), 1, kSlack);
  EXPECT_TRUE(r.bytes.empty());
  EXPECT_EQ(r.error, ECONNRESET) << "closed: " << r.closed;
  EXPECT_TRUE(WaitFor([&] { return proxy.counters().resets == 1; }, kSlack));
  EXPECT_EQ(proxy.counters().to_server.chunks, 0);
}

TEST(TcpDelayProxyTest, ABlackholeStopsDeliveryWithoutClosingAndResumes) {
  EchoServer echo;
  TcpDelayProxy proxy(echo.port(), milliseconds(5));
  ASSERT_TRUE(proxy.Start());
  Client client(proxy.port());
  ASSERT_GT(client.RoundTrip("alive"), milliseconds(0));
  proxy.SetBlackhole(true);
  EXPECT_TRUE(proxy.blackhole());
  ASSERT_TRUE(Send(client.fd(), "into the void"));
  const ReadResult dead = ReadFor(client.fd(), 1, milliseconds(400));
  EXPECT_TRUE(dead.bytes.empty());
  EXPECT_FALSE(dead.closed);
  EXPECT_EQ(dead.error, 0);
  proxy.SetBlackhole(false);
  EXPECT_EQ(ReadFor(client.fd(), 13, kSlack).bytes, "into the void");
  EXPECT_GT(client.RoundTrip("alive again"), milliseconds(0));
  EXPECT_GE(proxy.counters().to_server.held.max, milliseconds(300));
}

TEST(TcpDelayProxyTest, TheCountersAddUp) {
  EchoServer echo;
  TcpDelayProxy proxy(echo.port(), milliseconds(10));
  ASSERT_TRUE(proxy.Start());
  int64_t total = 0;
  for (int connection = 0; connection < 2; ++connection) {
    Client client(proxy.port());
    for (int i = 1; i <= 5; ++i) {
      const std::string message(static_cast<size_t>(100 * i + connection), 'x');
      ASSERT_GT(client.RoundTrip(message), milliseconds(0));
      total += static_cast<int64_t>(message.size());
    }
  }
  const TcpDelayProxy::Counters c = proxy.counters();
  EXPECT_EQ(c.connections, 2);
  EXPECT_EQ(c.resets + c.resets_forwarded, 0);
  for (const TcpDelayProxy::FlowCounters* f : {&c.to_server, &c.to_client}) {
    EXPECT_EQ(f->bytes, total);
    EXPECT_GE(f->chunks, 10);  // a round trip per message: a chunk at least each
    EXPECT_EQ(f->planned.count, f->chunks);
    EXPECT_EQ(f->held.count, f->chunks);
    EXPECT_EQ(f->stalls, 0);
    EXPECT_EQ(f->planned.min, milliseconds(10));
    EXPECT_EQ(f->planned.max, milliseconds(10));
    EXPECT_GE(f->held.min, f->planned.min);
    EXPECT_GE(f->held.mean(), f->planned.mean());
    EXPECT_LE(f->held.min, f->held.mean());
    EXPECT_LE(f->held.mean(), f->held.max);
  }
}

}  // namespace
}  // namespace mirage::testing
