#ifndef MIRAGE_TESTS_SUPPORT_TCP_DELAY_PROXY_H_
#define MIRAGE_TESTS_SUPPORT_TCP_DELAY_PROXY_H_

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <random>
#include <string>
#include <thread>
#include <vector>

namespace mirage::testing {

// A real TCP proxy for fault tests: listens on 127.0.0.1 (port 0) and forwards each connection
// to 127.0.0.1:target_port. Each direction of a connection has a reader and a writer thread, so
// a held chunk does not slow the reading. Stop() (or the destructor) closes the listener and
// every connection. The kernel here has no netem qdisc, so this is how end-to-end tests put a
// WAN between a client and a server - a WAN as a TCP endpoint sees it, above TCP:
//
// What it emulates:
//  - latency: every chunk read is held for Options::delay before it is written on (set_delay
//    changes it for chunks read from then on);
//  - jitter: each chunk's delay is delay + a draw (normal with standard deviation `jitter`, or
//    uniform in [-jitter, +jitter]), cut at zero, like netem's "delay D J"; but the chunks of
//    one direction of one connection never overtake each other (TCP delivers a byte stream in
//    order): a chunk is released at max(its own time, the previous chunk's release). The draws
//    come from a generator per direction of each connection, seeded from Options::seed, the
//    connection's number (in accept order) and the direction: the k-th chunk of a flow always
//    gets the k-th draw (how the bytes fall into chunks depends on the reads' timing);
//  - a lost segment as TCP sees it, a retransmission stall: with stall_probability per chunk
//    (a chunk so drawn is held stall_duration longer, and everything behind it waits for it),
//    at Options::stall_at times after Start(), or on Stall(): the direction delivers nothing
//    for the duration, then everything queued, in order;
//  - resets: ResetAll(), or reset_probability per chunk, closes both sides of a connection
//    abruptly (SO_LINGER 0, so each peer gets an RST), as a NAT timeout or a broken middlebox
//    does; an RST (or a write error) from one peer is passed on to the other as an RST;
//  - a dead path: SetBlackhole(true) stops all delivery, both directions, on every
//    connection, closing nothing, and stops reading too (so the senders' socket buffers fill,
//    as with a path that acknowledges nothing); SetBlackhole(false) resumes, delivering what
//    was held, in order, and new connections are still accepted meanwhile.
//
// What it cannot emulate (a test that uses it must say so): per-packet loss below TCP (the
// kernels' real retransmissions, SACK, congestion-window collapse), reordering on the wire
// (TCP hides it as a stall, which is what is emulated), bandwidth limits and queueing, MTU and
// fragmentation, the kernel's own RTO computation and exponential backoff (a stall is a fixed
// duration; data held by a blackhole goes out at once on resume, not at the next backed-off
// retransmission), TCP keepalive or user-timeout behaviour of a dead path, and SYN loss: a
// connection is accepted at once and the connect to the target is not delayed.
//
// Delay, jitter, random stalls and random resets apply to the directions Options::direction
// names; ResetAll, Stall and SetBlackhole to those they are given.
class TcpDelayProxy {
 public:
  enum class Direction { kBoth, kToServer, kToClient };
  enum class JitterKind { kNormal, kUniform };
  using Clock = std::chrono::steady_clock;

  struct Options {
    std::chrono::microseconds delay{0};   // base one-way delay
    std::chrono::microseconds jitter{0};  // normal: standard deviation; uniform: half-width
    JitterKind jitter_kind = JitterKind::kNormal;
    double stall_probability = 0.0;  // per chunk
    std::chrono::microseconds stall_duration = std::chrono::milliseconds(200);
    std::vector<std::chrono::microseconds> stall_at;  // after Start(), each stall_duration long
    double reset_probability = 0.0;                   // per chunk
    uint64_t seed = 1;
    Direction direction = Direction::kBoth;
  };

  // Min, mean and max of a set of delays.
  struct DelayStats {
    int64_t count = 0;
    std::chrono::microseconds min{0};
    std::chrono::microseconds max{0};
    std::chrono::microseconds total{0};
    std::chrono::microseconds mean() const {
      return count == 0 ? std::chrono::microseconds(0) : total / count;
    }
    void Add(std::chrono::microseconds d);
  };
  // One direction, summed over all connections.
  struct FlowCounters {
    int64_t chunks = 0;  // chunks handed to the destination socket
    int64_t bytes = 0;
    int64_t stalls = 0;  // random stalls drawn, plus stall windows (stall_at, Stall()) begun
    DelayStats planned;  // release - arrival, as scheduled (jitter, ordering, random stalls)
    DelayStats held;     // release - arrival, as it happened (also stall windows, blackhole)
  };
  struct Counters {
    FlowCounters to_server;
    FlowCounters to_client;
    int64_t connections = 0;       // accepted and connected to the target
    int64_t resets = 0;            // by ResetAll or reset_probability
    int64_t resets_forwarded = 0;  // an RST or write error from one peer, passed on
  };

  // The original form: a fixed delay, nothing else.
  TcpDelayProxy(int target_port, std::chrono::milliseconds delay,
                Direction direction = Direction::kBoth);
  TcpDelayProxy(int target_port, Options options);
  TcpDelayProxy(const TcpDelayProxy&) = delete;
  TcpDelayProxy& operator=(const TcpDelayProxy&) = delete;
  ~TcpDelayProxy();

  // Listens and starts accepting; false if it cannot listen.
  bool Start();
  void Stop();

  // The base delay for chunks read from now on.
  void set_delay(std::chrono::milliseconds delay) { delay_us_ = delay.count() * 1000; }
  int port() const { return port_; }
  std::string target() const { return "127.0.0.1:" + std::to_string(port_); }

  // Nothing is delivered in 'direction' from now for 'duration', then everything held is.
  void Stall(std::chrono::microseconds duration, Direction direction = Direction::kBoth);
  // Resets every open connection (an RST to both peers); returns how many.
  int ResetAll();
  void SetBlackhole(bool on);
  bool blackhole() const { return blackhole_; }
  Counters counters() const;

 private:
  struct Connection;
  struct Chunk {
    Clock::time_point arrival;
    Clock::time_point due;  // planned release
    std::string bytes;      // empty: end of stream
  };
  // One direction of a connection.
  struct Flow {
    Connection* connection = nullptr;
    int from = -1;
    int to = -1;
    int index = 0;  // 0: to the server, 1: to the client
    bool impaired = false;
    std::mt19937_64 rng;
    Clock::time_point last_due;  // the reader's
    std::mutex mutex;
    std::condition_variable changed;
    std::deque<Chunk> queue;
    std::atomic<bool> stop{false};
    std::thread reader;
    std::thread writer;
  };
  enum ResetReason { kNoReset = 0, kDrawn = 1, kForwarded = 2 };
  struct Connection {
    int client_fd = -1;
    int server_fd = -1;
    bool closed = false;  // reset: threads joined, sockets closed
    std::atomic<int> reset{kNoReset};
    std::atomic<int> ended{0};  // directions that passed on their end of stream
    Flow up;                    // client -> server
    Flow down;                  // server -> client
  };
  struct Window {
    Clock::time_point begin;
    Clock::time_point end;
    bool flows[2];
  };

  void AcceptLoop();
  void Begin(Flow* f, Connection* c, int from, int to, int index, uint64_t number);
  void Read(Flow* f);
  void Write(Flow* f);
  bool SendAll(Flow* f, const std::string& bytes);
  void Wake(Flow* f);
  void ResetConnection(Connection* c);
  void ReapResets();
  Clock::time_point Release(int index, Clock::time_point due) const;
  void AddWindow(Clock::time_point begin, std::chrono::microseconds length, Direction direction);

  const int target_port_;
  const Options options_;
  std::atomic<int64_t> delay_us_;
  std::atomic<bool> blackhole_{false};
  int listen_fd_ = -1;
  int port_ = 0;
  std::atomic<bool> stopping_{false};
  std::thread acceptor_;

  mutable std::mutex connections_mutex_;  // before any Flow::mutex
  std::vector<std::unique_ptr<Connection>> connections_;
  mutable std::mutex windows_mutex_;  // after a Flow::mutex
  std::vector<Window> windows_;
  mutable std::mutex stats_mutex_;  // innermost
  Counters counters_;
};

}  // namespace mirage::testing

#endif  // MIRAGE_TESTS_SUPPORT_TCP_DELAY_PROXY_H_
