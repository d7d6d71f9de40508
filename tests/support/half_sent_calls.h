#ifndef MIRAGE_TESTS_SUPPORT_HALF_SENT_CALLS_H_
#define MIRAGE_TESTS_SUPPORT_HALF_SENT_CALLS_H_

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace mirage::testing {

// Plan calls whose request never completes, over raw HTTP/2 (no gRPC library): what a hostile
// client can do and gRPC's own client never does. Each stream declares a request of
// 'declared_bytes', sends 'sent_bytes' of it (as far as the server's flow control lets it) and
// then holds: the server keeps what it received until the call ends. The server's frames are
// read and answered (SETTINGS, PING), and its resets and GOAWAYs counted.
class HalfSentCalls {
 public:
  struct Shape {
    int connections = 0;
    int streams = 0;  // per connection
    int declared_bytes = 1 << 20;
    int sent_bytes = 128 << 10;  // per stream
  };

  HalfSentCalls(int port, const Shape& shape) : port_(port), shape_(shape) {}
  HalfSentCalls(const HalfSentCalls&) = delete;
  HalfSentCalls& operator=(const HalfSentCalls&) = delete;
  ~HalfSentCalls() { Close(); }

  // Opens every connection and stream; the request bytes the server accepted, in all.
  int64_t Open() {
    int64_t sent = 0;
    for (int c = 0; c < shape_.connections; ++c) {
      auto conn = std::make_unique<Conn>();
      if (!Connect(conn.get())) {
        ++refused_;
        continue;
      }
      for (int k = 0; k < shape_.streams && conn->open; ++k) sent += OpenStream(conn.get(), k);
      conns_.push_back(std::move(conn));
    }
    return sent;
  }
  // Reads what the server sent meanwhile (its resets, GOAWAYs, closes).
  void Drain() {
    for (auto& c : conns_) Read(c.get(), 0);
  }
  void Close() {
    for (auto& c : conns_) {
      if (c->fd >= 0) close(c->fd);
      c->fd = -1;
    }
    conns_.clear();
  }
  int refused() const { return refused_; }  // connections that got no HTTP/2 SETTINGS
  int resets() const { return resets_; }    // streams the server reset (RST_STREAM)
  int goaways() const { return goaways_; }
  int closed() const { return closed_; }  // connections the server closed

 private:
  struct Conn {
    int fd = -1;
    bool open = false;
    int64_t conn_window = 65535;     // what we may still send, connection-wide
    int64_t initial_window = 65535;  // a new stream's
    std::map<uint32_t, int64_t> stream_window;
    std::string in;  // bytes read, not yet parsed
  };

  static std::string Frame(uint8_t type, uint8_t flags, uint32_t stream, const std::string& p) {
    std::string f(9, '\0');
    const size_t n = p.size();
    f[0] = static_cast<char>((n >> 16) & 0xff);
    f[1] = static_cast<char>((n >> 8) & 0xff);
    f[2] = static_cast<char>(n & 0xff);
    f[3] = static_cast<char>(type);
    f[4] = static_cast<char>(flags);
    for (int i = 0; i < 4; ++i) f[5 + i] = static_cast<char>((stream >> (24 - 8 * i)) & 0xff);
    return f + p;
  }
  // HPACK: a literal header field without indexing, new name, no Huffman (short strings).
  static std::string Header(const std::string& name, const std::string& value) {
    return std::string(1, '\0') + static_cast<char>(name.size()) + name +
           static_cast<char>(value.size()) + value;
  }
  static bool WriteAll(int fd, const std::string& bytes) {
    size_t done = 0;
    while (done < bytes.size()) {
      const ssize_t n = send(fd, bytes.data() + done, bytes.size() - done, MSG_NOSIGNAL);
      if (n > 0) {
        done += static_cast<size_t>(n);
        continue;
      }
      if (n < 0 && errno == EAGAIN) {
        pollfd p{fd, POLLOUT, 0};
        if (poll(&p, 1, 1000) > 0) continue;
      }
      return false;
    }
    return true;
  }

  bool Connect(Conn* c) {
    c->fd = socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_port = htons(static_cast<uint16_t>(port_));
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (c->fd < 0 || connect(c->fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) != 0) {
      return false;
    }
    fcntl(c->fd, F_SETFL, fcntl(c->fd, F_GETFL) | O_NONBLOCK);
    if (!WriteAll(c->fd, "PRI * HTTP/2.0\r\n\r\nSM\r\n\r\n" + Frame(4, 0, 0, ""))) return false;
    // The server's SETTINGS come first; answered in Read.
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(2);
    while (!c->open && std::chrono::steady_clock::now() < until && c->fd >= 0) Read(c, 100);
    return c->open;
  }

  // One stream: HEADERS, then DATA up to sent_bytes as the windows allow; the bytes sent.
  int64_t OpenStream(Conn* c, int k) {
    const uint32_t id = 2 * static_cast<uint32_t>(k) + 1;
    const std::string headers =
        Header(":method", "POST") + Header(":scheme", "http") +
        Header(":path", "/mirage.v1.Planner/Plan") + Header(":authority", "127.0.0.1") +
        Header("content-type", "application/grpc") + Header("te", "trailers");
    if (!WriteAll(c->fd, Frame(1, 0x4, id, headers))) return 0;
    c->stream_window[id] = c->initial_window;
    // The gRPC message prefix: not compressed, then the declared length (big-endian).
    std::string prefix(5, '\0');
    for (int i = 0; i < 4; ++i) {
      prefix[1 + i] = static_cast<char>((shape_.declared_bytes >> (24 - 8 * i)) & 0xff);
    }
    int64_t sent = 0;
    bool first = true;
    while (sent < shape_.sent_bytes && c->fd >= 0) {
      Read(c, 0);
      int64_t room = std::min({c->conn_window, c->stream_window[id], int64_t{16384},
                               int64_t{shape_.sent_bytes} - sent});
      if (room <= (first ? 5 : 0)) {
        Read(c, 20);  // wait a little for a WINDOW_UPDATE; none: this stream holds what it has
        room = std::min({c->conn_window, c->stream_window[id], int64_t{16384},
                         int64_t{shape_.sent_bytes} - sent});
        if (room <= (first ? 5 : 0)) break;
      }
      std::string payload = first ? prefix : "";
      payload.append(static_cast<size_t>(room) - payload.size(), 'x');
      if (!WriteAll(c->fd, Frame(0, 0, id, payload))) break;
      c->conn_window -= room;
      c->stream_window[id] -= room;
      sent += room;
      first = false;
    }
    return sent;
  }

  // Reads and handles the server's frames, waiting up to 'wait_ms' for the first bytes.
  void Read(Conn* c, int wait_ms) {
    if (c->fd < 0) return;
    pollfd p{c->fd, POLLIN, 0};
    if (poll(&p, 1, wait_ms) <= 0) return;
    char buf[16384];
    for (;;) {
      const ssize_t n = recv(c->fd, buf, sizeof(buf), 0);
      if (n > 0) {
        c->in.append(buf, static_cast<size_t>(n));
        continue;
      }
      if (n == 0 || errno != EAGAIN) {  // closed by the server
        ++closed_;
        close(c->fd);
        c->fd = -1;
        c->open = false;
      }
      break;
    }
    while (c->in.size() >= 9) {
      const auto* h = reinterpret_cast<const unsigned char*>(c->in.data());
      const size_t len = (size_t{h[0]} << 16) | (size_t{h[1]} << 8) | h[2];
      if (c->in.size() < 9 + len) break;
      const uint8_t type = h[3];
      const uint8_t flags = h[4];
      const uint32_t stream =
          ((uint32_t{h[5]} << 24) | (uint32_t{h[6]} << 16) | (uint32_t{h[7]} << 8) | h[8]) &
          0x7fffffffu;
      const std::string payload = c->in.substr(9, len);
      c->in.erase(0, 9 + len);
      const auto* q = reinterpret_cast<const unsigned char*>(payload.data());
      if (type == 4 && (flags & 1) == 0) {  // SETTINGS
        for (size_t i = 0; i + 6 <= len; i += 6) {
          const uint32_t v = (uint32_t{q[i + 2]} << 24) | (uint32_t{q[i + 3]} << 16) |
                             (uint32_t{q[i + 4]} << 8) | q[i + 5];
          if (((q[i] << 8) | q[i + 1]) == 4) {  // SETTINGS_INITIAL_WINDOW_SIZE
            for (auto& [id, w] : c->stream_window) w += int64_t{v} - c->initial_window;
            c->initial_window = v;
          }
        }
        if (c->fd >= 0) WriteAll(c->fd, Frame(4, 1, 0, ""));
        c->open = c->fd >= 0;
      } else if (type == 8 && len == 4) {  // WINDOW_UPDATE
        const int64_t inc =
            ((uint32_t{q[0]} << 24) | (uint32_t{q[1]} << 16) | (uint32_t{q[2]} << 8) | q[3]) &
            0x7fffffff;
        if (stream == 0) {
          c->conn_window += inc;
        } else {
          c->stream_window[stream] += inc;
        }
      } else if (type == 6 && (flags & 1) == 0 && c->fd >= 0) {  // PING: answer it
        WriteAll(c->fd, Frame(6, 1, 0, payload));
      } else if (type == 3) {
        ++resets_;
      } else if (type == 7) {
        ++goaways_;
      }
    }
  }

  int port_;
  Shape shape_;
  std::vector<std::unique_ptr<Conn>> conns_;
  int refused_ = 0;
  int resets_ = 0;
  int goaways_ = 0;
  int closed_ = 0;
};

}  // namespace mirage::testing

#endif  // MIRAGE_TESTS_SUPPORT_HALF_SENT_CALLS_H_
