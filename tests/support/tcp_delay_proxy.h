#ifndef MIRAGE_TESTS_SUPPORT_TCP_DELAY_PROXY_H_
#define MIRAGE_TESTS_SUPPORT_TCP_DELAY_PROXY_H_

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace mirage::testing {

// A real TCP proxy for fault tests: listens on 127.0.0.1 (port 0) and forwards each connection
// to 127.0.0.1:target_port, holding every chunk it reads for 'delay' before passing it on, in
// one or both directions: a server that is slow as seen from the network. Each direction of a
// connection has a reader and a writer thread, so a delay does not slow the reading. Stop() (or
// the destructor) closes the listener and every connection.
class TcpDelayProxy {
 public:
  enum class Direction { kBoth, kToServer, kToClient };
  using Clock = std::chrono::steady_clock;

  TcpDelayProxy(int target_port, std::chrono::milliseconds delay,
                Direction direction = Direction::kBoth)
      : target_port_(target_port), delay_us_(delay.count() * 1000), direction_(direction) {}
  TcpDelayProxy(const TcpDelayProxy&) = delete;
  TcpDelayProxy& operator=(const TcpDelayProxy&) = delete;
  ~TcpDelayProxy() { Stop(); }

  // Listens and starts accepting; false if it cannot listen.
  bool Start() {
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
    acceptor_ = std::thread([this] { AcceptLoop(); });
    return true;
  }

  void Stop() {
    if (stopping_.exchange(true)) return;
    if (acceptor_.joinable()) acceptor_.join();
    if (listen_fd_ >= 0) close(listen_fd_);
    for (auto& c : connections_) {
      shutdown(c->client_fd, SHUT_RDWR);
      shutdown(c->server_fd, SHUT_RDWR);
      for (Flow* f : {&c->up, &c->down}) {
        {
          std::lock_guard<std::mutex> lock(f->mutex);
          f->stop = true;
        }
        f->changed.notify_all();
        f->reader.join();
        f->writer.join();
      }
      close(c->client_fd);
      close(c->server_fd);
    }
    connections_.clear();
  }

  void set_delay(std::chrono::milliseconds delay) { delay_us_ = delay.count() * 1000; }
  int port() const { return port_; }
  std::string target() const { return "127.0.0.1:" + std::to_string(port_); }

 private:
  struct Chunk {
    Clock::time_point due;
    std::string bytes;  // empty: end of stream
  };
  // One direction of a connection.
  struct Flow {
    int from = -1;
    int to = -1;
    bool delayed = false;
    std::mutex mutex;
    std::condition_variable changed;
    std::deque<Chunk> queue;
    bool stop = false;
    std::thread reader;
    std::thread writer;
  };
  struct Connection {
    int client_fd = -1;
    int server_fd = -1;
    Flow up;    // client -> server
    Flow down;  // server -> client
  };

  static sockaddr_in Loopback(int port) {
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_port = htons(static_cast<uint16_t>(port));
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    return addr;
  }

  void AcceptLoop() {
    while (!stopping_) {
      pollfd p{listen_fd_, POLLIN, 0};
      if (poll(&p, 1, 20) <= 0) continue;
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
      auto c = std::make_unique<Connection>();
      c->client_fd = client;
      c->server_fd = server;
      Begin(&c->up, client, server, direction_ != Direction::kToClient);
      Begin(&c->down, server, client, direction_ != Direction::kToServer);
      connections_.push_back(std::move(c));
    }
  }

  void Begin(Flow* f, int from, int to, bool delayed) {
    f->from = from;
    f->to = to;
    f->delayed = delayed;
    f->reader = std::thread([this, f] { Read(f); });
    f->writer = std::thread([f] { Write(f); });
  }

  void Read(Flow* f) {
    char buffer[65536];
    for (;;) {
      const ssize_t n = read(f->from, buffer, sizeof(buffer));
      const auto delay = std::chrono::microseconds(f->delayed ? delay_us_.load() : 0);
      std::lock_guard<std::mutex> lock(f->mutex);
      f->queue.push_back({Clock::now() + delay, n > 0 ? std::string(buffer, n) : std::string()});
      f->changed.notify_all();
      if (n <= 0) return;
    }
  }

  static void Write(Flow* f) {
    std::unique_lock<std::mutex> lock(f->mutex);
    for (;;) {
      f->changed.wait(lock, [f] { return f->stop || !f->queue.empty(); });
      if (f->stop) return;
      const Clock::time_point due = f->queue.front().due;
      if (f->changed.wait_until(lock, due, [f] { return f->stop; })) return;
      Chunk chunk = std::move(f->queue.front());
      f->queue.pop_front();
      lock.unlock();
      if (chunk.bytes.empty()) {
        shutdown(f->to, SHUT_WR);
        return;
      }
      size_t sent = 0;
      while (sent < chunk.bytes.size()) {
        const ssize_t n =
            send(f->to, chunk.bytes.data() + sent, chunk.bytes.size() - sent, MSG_NOSIGNAL);
        if (n <= 0) {
          shutdown(f->from, SHUT_RDWR);  // the reader stops too
          return;
        }
        sent += static_cast<size_t>(n);
      }
      lock.lock();
    }
  }

  const int target_port_;
  std::atomic<int64_t> delay_us_;
  const Direction direction_;
  int listen_fd_ = -1;
  int port_ = 0;
  std::atomic<bool> stopping_{false};
  std::thread acceptor_;
  std::vector<std::unique_ptr<Connection>> connections_;  // the acceptor's until Stop()
};

}  // namespace mirage::testing

#endif  // MIRAGE_TESTS_SUPPORT_TCP_DELAY_PROXY_H_
