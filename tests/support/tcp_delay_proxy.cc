#include "tests/support/tcp_delay_proxy.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <utility>

namespace mirage::testing {
namespace {

using std::chrono::microseconds;

constexpr int kPollMs = 20;  // how often a blocked thread looks at its stop flag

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

microseconds Since(TcpDelayProxy::Clock::time_point t, TcpDelayProxy::Clock::time_point now) {
  return std::chrono::duration_cast<microseconds>(now - t);
}

}  // namespace

void TcpDelayProxy::DelayStats::Add(microseconds d) {
  if (count == 0 || d < min) min = d;
  if (count == 0 || d > max) max = d;
  total += d;
  ++count;
}

TcpDelayProxy::TcpDelayProxy(int target_port, std::chrono::milliseconds delay, Direction direction)
    : TcpDelayProxy(target_port, [&] {
        Options o;
        o.delay = delay;
        o.direction = direction;
        return o;
      }()) {}

TcpDelayProxy::TcpDelayProxy(int target_port, Options options)
    : target_port_(target_port), options_(std::move(options)), delay_us_(options_.delay.count()) {}

TcpDelayProxy::~TcpDelayProxy() { Stop(); }

bool TcpDelayProxy::Start() {
  listen_fd_ = socket(AF_INET, SOCK_STREAM, 0);
  if (listen_fd_ < 0) return false;
  sockaddr_in addr = Loopback(0);
  socklen_t len = sizeof(addr);
  if (bind(listen_fd_, reinterpret_cast<sockaddr*>(&addr), len) != 0 ||
      listen(listen_fd_, 16) != 0 ||
      getsockname(listen_fd_, reinterpret_cast<sockaddr*>(&addr), &len) != 0) {
    return false;
  }
  port_ = ntohs(addr.sin_port);
  const Clock::time_point start = Clock::now();
  for (microseconds at : options_.stall_at) {
    AddWindow(start + at, options_.stall_duration, options_.direction);
  }
  acceptor_ = std::thread([this] { AcceptLoop(); });
  return true;
}

void TcpDelayProxy::Stop() {
  if (stopping_.exchange(true)) return;
  if (acceptor_.joinable()) acceptor_.join();
  if (listen_fd_ >= 0) close(listen_fd_);
  listen_fd_ = -1;
  std::lock_guard<std::mutex> lock(connections_mutex_);
  for (auto& c : connections_) {
    if (c->closed) continue;
    shutdown(c->client_fd, SHUT_RDWR);
    shutdown(c->server_fd, SHUT_RDWR);
    for (Flow* f : {&c->up, &c->down}) {
      {
        std::lock_guard<std::mutex> flow_lock(f->mutex);
        f->stop = true;
      }
      f->changed.notify_all();
      if (f->reader.joinable()) f->reader.join();
      if (f->writer.joinable()) f->writer.join();
    }
    close(c->client_fd);
    close(c->server_fd);
  }
  connections_.clear();
}

void TcpDelayProxy::Stall(microseconds duration, Direction direction) {
  AddWindow(Clock::now(), duration, direction);
}

int TcpDelayProxy::ResetAll() {
  int reset = 0;
  {
    std::lock_guard<std::mutex> lock(connections_mutex_);
    for (auto& c : connections_) {
      if (c->closed) continue;
      if (c->ended < 2) ++reset;
      ResetConnection(c.get());
    }
  }
  std::lock_guard<std::mutex> lock(stats_mutex_);
  counters_.resets += reset;
  return reset;
}

void TcpDelayProxy::SetBlackhole(bool on) {
  blackhole_ = on;
  std::lock_guard<std::mutex> lock(connections_mutex_);
  for (auto& c : connections_) {
    if (c->closed) continue;
    Wake(&c->up);
    Wake(&c->down);
  }
}

TcpDelayProxy::Counters TcpDelayProxy::counters() const {
  Counters counters;
  {
    std::lock_guard<std::mutex> lock(stats_mutex_);
    counters = counters_;
  }
  const Clock::time_point now = Clock::now();
  std::lock_guard<std::mutex> lock(windows_mutex_);
  for (const Window& w : windows_) {
    if (w.begin > now) continue;
    if (w.flows[0]) ++counters.to_server.stalls;
    if (w.flows[1]) ++counters.to_client.stalls;
  }
  return counters;
}

void TcpDelayProxy::AcceptLoop() {
  while (!stopping_) {
    ReapResets();
    pollfd p{listen_fd_, POLLIN, 0};
    if (poll(&p, 1, kPollMs) <= 0) continue;
    const int client = accept(listen_fd_, nullptr, nullptr);
    if (client < 0) continue;
    const int server = socket(AF_INET, SOCK_STREAM, 0);
    const sockaddr_in addr = Loopback(target_port_);
    if (server < 0 ||
        connect(server, reinterpret_cast<const sockaddr*>(&addr), sizeof(addr)) != 0) {
      close(client);
      if (server >= 0) close(server);
      continue;
    }
    NoDelay(client);
    NoDelay(server);
    auto c = std::make_unique<Connection>();
    c->client_fd = client;
    c->server_fd = server;
    std::lock_guard<std::mutex> lock(connections_mutex_);
    const uint64_t number = connections_.size();
    Begin(&c->up, c.get(), client, server, 0, number);
    Begin(&c->down, c.get(), server, client, 1, number);
    connections_.push_back(std::move(c));
    std::lock_guard<std::mutex> stats_lock(stats_mutex_);
    ++counters_.connections;
  }
}

void TcpDelayProxy::Begin(Flow* f, Connection* c, int from, int to, int index, uint64_t number) {
  f->connection = c;
  f->from = from;
  f->to = to;
  f->index = index;
  f->impaired = index == 0 ? options_.direction != Direction::kToClient
                           : options_.direction != Direction::kToServer;
  std::seed_seq seq{static_cast<uint32_t>(options_.seed),
                    static_cast<uint32_t>(options_.seed >> 32), static_cast<uint32_t>(number),
                    static_cast<uint32_t>(index)};
  f->rng.seed(seq);
  f->reader = std::thread([this, f] { Read(f); });
  f->writer = std::thread([this, f] { Write(f); });
}

void TcpDelayProxy::Read(Flow* f) {
  char buffer[65536];
  for (;;) {
    {
      std::unique_lock<std::mutex> lock(f->mutex);
      f->changed.wait(lock, [&] { return f->stop.load() || !blackhole_.load(); });
    }
    if (f->stop) return;
    pollfd p{f->from, POLLIN, 0};
    if (poll(&p, 1, kPollMs) <= 0) continue;  // a timeout or EINTR: look at the flags again
    const ssize_t n = read(f->from, buffer, sizeof(buffer));
    if (n < 0) {
      if (errno == EINTR || errno == EAGAIN) continue;
      int none = kNoReset;  // the peer reset: pass it on
      if (!f->stop) f->connection->reset.compare_exchange_strong(none, kForwarded);
      return;
    }
    const Clock::time_point now = Clock::now();
    microseconds delay(f->impaired ? delay_us_.load() : 0);
    if (n > 0 && f->impaired) {
      // Always three draws a chunk, so that the k-th chunk gets the k-th draws.
      const double unit = options_.jitter_kind == JitterKind::kNormal
                              ? std::normal_distribution<double>(0.0, 1.0)(f->rng)
                              : std::uniform_real_distribution<double>(-1.0, 1.0)(f->rng);
      std::uniform_real_distribution<double> uniform(0.0, 1.0);
      const bool stall = uniform(f->rng) < options_.stall_probability;
      const bool reset = uniform(f->rng) < options_.reset_probability;
      delay +=
          microseconds(static_cast<int64_t>(unit * static_cast<double>(options_.jitter.count())));
      delay = std::max(delay, microseconds(0));
      if (stall) delay += options_.stall_duration;
      if (reset) {
        int none = kNoReset;
        f->connection->reset.compare_exchange_strong(none, kDrawn);
        return;  // the chunk is lost with the connection
      }
      if (stall) {
        std::lock_guard<std::mutex> lock(stats_mutex_);
        ++(f->index == 0 ? counters_.to_server : counters_.to_client).stalls;
      }
    }
    const Clock::time_point due = std::max(now + delay, f->last_due);  // never overtakes
    f->last_due = due;
    if (n > 0) {
      std::lock_guard<std::mutex> lock(stats_mutex_);
      (f->index == 0 ? counters_.to_server : counters_.to_client).planned.Add(Since(now, due));
    }
    {
      std::lock_guard<std::mutex> lock(f->mutex);
      f->queue.push_back({now, due, n > 0 ? std::string(buffer, static_cast<size_t>(n)) : ""});
    }
    f->changed.notify_all();
    if (n == 0) return;
  }
}

void TcpDelayProxy::Write(Flow* f) {
  std::unique_lock<std::mutex> lock(f->mutex);
  for (;;) {
    f->changed.wait(lock,
                    [&] { return f->stop.load() || (!f->queue.empty() && !blackhole_.load()); });
    if (f->stop) return;
    const Clock::time_point release = Release(f->index, f->queue.front().due);
    if (Clock::now() < release) {
      f->changed.wait_until(lock, release);
      continue;  // the time, a blackhole, or a stop: decide again
    }
    Chunk chunk = std::move(f->queue.front());
    f->queue.pop_front();
    lock.unlock();
    if (chunk.bytes.empty()) {
      shutdown(f->to, SHUT_WR);
      ++f->connection->ended;
      return;
    }
    {
      std::lock_guard<std::mutex> stats_lock(stats_mutex_);
      FlowCounters& counters = f->index == 0 ? counters_.to_server : counters_.to_client;
      ++counters.chunks;
      counters.bytes += static_cast<int64_t>(chunk.bytes.size());
      counters.held.Add(Since(chunk.arrival, Clock::now()));
    }
    if (!SendAll(f, chunk.bytes)) {
      int none = kNoReset;  // the destination is gone: the source sees it reset
      if (!f->stop) f->connection->reset.compare_exchange_strong(none, kForwarded);
      return;
    }
    lock.lock();
  }
}

bool TcpDelayProxy::SendAll(Flow* f, const std::string& bytes) {
  size_t sent = 0;
  while (sent < bytes.size()) {
    if (f->stop) return false;
    const ssize_t n =
        send(f->to, bytes.data() + sent, bytes.size() - sent, MSG_NOSIGNAL | MSG_DONTWAIT);
    if (n > 0) {
      sent += static_cast<size_t>(n);
    } else if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR)) {
      pollfd p{f->to, POLLOUT, 0};
      poll(&p, 1, kPollMs);
    } else {
      return false;
    }
  }
  return true;
}

void TcpDelayProxy::Wake(Flow* f) {
  { std::lock_guard<std::mutex> lock(f->mutex); }  // a waiter is either waiting or sees the flag
  f->changed.notify_all();
}

void TcpDelayProxy::ResetConnection(Connection* c) {
  for (Flow* f : {&c->up, &c->down}) {
    {
      std::lock_guard<std::mutex> lock(f->mutex);
      f->stop = true;
    }
    f->changed.notify_all();
  }
  for (Flow* f : {&c->up, &c->down}) {
    if (f->reader.joinable()) f->reader.join();
    if (f->writer.joinable()) f->writer.join();
  }
  const linger rst{1, 0};  // close() sends an RST
  for (int fd : {c->client_fd, c->server_fd}) {
    setsockopt(fd, SOL_SOCKET, SO_LINGER, &rst, sizeof(rst));
    close(fd);
  }
  c->client_fd = -1;
  c->server_fd = -1;
  c->closed = true;
}

void TcpDelayProxy::ReapResets() {
  int64_t drawn = 0;
  int64_t forwarded = 0;
  {
    std::lock_guard<std::mutex> lock(connections_mutex_);
    for (auto& c : connections_) {
      if (c->closed || c->reset == kNoReset) continue;
      (c->reset == kDrawn ? drawn : forwarded) += 1;
      ResetConnection(c.get());
    }
  }
  if (drawn + forwarded == 0) return;
  std::lock_guard<std::mutex> lock(stats_mutex_);
  counters_.resets += drawn;
  counters_.resets_forwarded += forwarded;
}

TcpDelayProxy::Clock::time_point TcpDelayProxy::Release(int index, Clock::time_point due) const {
  std::lock_guard<std::mutex> lock(windows_mutex_);
  for (bool moved = true; moved;) {
    moved = false;
    for (const Window& w : windows_) {
      if (w.flows[index] && due >= w.begin && due < w.end) {
        due = w.end;
        moved = true;
      }
    }
  }
  return due;
}

void TcpDelayProxy::AddWindow(Clock::time_point begin, microseconds length, Direction direction) {
  std::lock_guard<std::mutex> lock(windows_mutex_);
  windows_.push_back({begin,
                      begin + length,
                      {direction != Direction::kToClient, direction != Direction::kToServer}});
}

}  // namespace mirage::testing
