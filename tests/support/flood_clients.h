#ifndef MIRAGE_TESTS_SUPPORT_FLOOD_CLIENTS_H_
#define MIRAGE_TESTS_SUPPORT_FLOOD_CLIENTS_H_

// The gRPC-library clients of tests/server/connection_flood_end_to_end_test.cc: a flood of
// connections holding PlanStream sessions, reflection streams and big Plan calls open (Flood),
// and the well-behaved robot-like client that must keep being served meanwhile
// (SteadyClient), with their status counts. The raw HTTP/2 flood is half_sent_calls.h.
#include <grpcpp/generic/generic_stub.h>
#include <grpcpp/grpcpp.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "mirage/v1/planner_service.grpc.pb.h"
#include "tests/support/open_plan_request.h"

namespace mirage::testing::flood {

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;
using std::chrono::seconds;

constexpr int64_t kMiB = int64_t{1} << 20;

double InMiB(int64_t bytes) { return static_cast<double>(bytes) / static_cast<double>(kMiB); }
double InKiB(int64_t bytes) { return static_cast<double>(bytes) / 1024.0; }

std::chrono::system_clock::time_point In(milliseconds d) {
  return std::chrono::system_clock::now() + d;
}

// A channel of its own, so a connection of its own (gRPC shares connections between channels
// with equal arguments).
std::shared_ptr<grpc::Channel> Connection(const std::string& target, int id) {
  grpc::ChannelArguments args;
  args.SetInt("mirage.test.connection", id);
  return grpc::CreateCustomChannel(target, grpc::InsecureChannelCredentials(), args);
}

// Counts finished calls by status code.
class Outcomes {
 public:
  void Add(const grpc::Status& s) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++by_code_[s.error_code()];
    if (!s.ok() && examples_.size() < 8) {
      examples_[s.error_code()] = s.error_message();
    }
  }
  int total() const {
    std::lock_guard<std::mutex> lock(mutex_);
    int n = 0;
    for (const auto& [code, count] : by_code_) n += count;
    return n;
  }
  int count(grpc::StatusCode code) const {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = by_code_.find(code);
    return it == by_code_.end() ? 0 : it->second;
  }
  std::string Summary() const {
    std::lock_guard<std::mutex> lock(mutex_);
    std::string s;
    for (const auto& [code, n] : by_code_) {
      s += "code " + std::to_string(code) + ": " + std::to_string(n);
      auto e = examples_.find(code);
      if (e != examples_.end()) s += " (\"" + e->second + "\")";
      s += "; ";
    }
    return s;
  }

 private:
  mutable std::mutex mutex_;
  std::map<grpc::StatusCode, int> by_code_;
  std::map<grpc::StatusCode, std::string> examples_;
};

// One stream the flood holds open: it sends 'request' (when given) and then only waits, until
// the flood ends (cancelled) or the server ends it.
template <typename Request, typename Response>
class HeldStream : public grpc::ClientBidiReactor<Request, Response> {
 public:
  explicit HeldStream(Outcomes* outcomes) : outcomes_(outcomes) {
    context_.set_deadline(In(seconds(120)));
  }
  grpc::ClientContext* context() { return &context_; }
  // After the stub has bound the call to this reactor.
  void Start(const Request* request) {
    if (request != nullptr) this->StartWrite(request);
    this->StartRead(&response_);
    this->StartCall();
  }
  void OnReadDone(bool ok) override {
    if (ok) answered_ = true;
  }
  void OnDone(const grpc::Status& s) override {
    outcomes_->Add(s);
    std::lock_guard<std::mutex> lock(mutex_);
    done_ = true;
    done_cv_.notify_all();
  }
  bool answered() const { return answered_.load(); }
  bool done() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return done_;
  }
  void Cancel() { context_.TryCancel(); }
  void WaitDone() {
    std::unique_lock<std::mutex> lock(mutex_);
    done_cv_.wait(lock, [this] { return done_; });
  }

 private:
  Outcomes* outcomes_;
  grpc::ClientContext context_;
  Response response_;
  std::atomic<bool> answered_{false};
  mutable std::mutex mutex_;
  std::condition_variable done_cv_;
  bool done_ = false;
};

// One unary call of the flood with a big request (generic: the same serialized bytes for all).
class BigCall : public grpc::ClientUnaryReactor {
 public:
  BigCall(grpc::GenericStub* stub, const grpc::ByteBuffer* request, Outcomes* outcomes)
      : outcomes_(outcomes) {
    context_.set_deadline(In(seconds(60)));
    stub->PrepareUnaryCall(&context_, "/mirage.v1.Planner/Plan", {}, request, &response_, this);
    StartCall();
  }
  void OnDone(const grpc::Status& s) override {
    outcomes_->Add(s);
    done_ = true;
  }
  bool done() const { return done_.load(); }
  void Cancel() { context_.TryCancel(); }

 private:
  Outcomes* outcomes_;
  grpc::ClientContext context_;
  grpc::ByteBuffer response_;
  std::atomic<bool> done_{false};
};

using SessionStream = HeldStream<v1::PlanRequest, v1::PlanResponse>;
using RawStream = HeldStream<grpc::ByteBuffer, grpc::ByteBuffer>;

// A client of gRPC's own library with 'connections' connections, each with 'sessions'
// PlanStream sessions (one cycle answered, then held open), 'reflection' server-reflection
// streams held open (a synchronous method: each holds a server thread while open) and, in
// SendBig, 'big' Plan calls in flight with a request of big_bytes.
class Flood {
 public:
  struct Shape {
    int connections = 0;
    int sessions = 0;    // per connection
    int reflection = 0;  // per connection
    int big = 0;         // per connection: Plan calls in flight, each with a big request
    int big_bytes = 1 << 20;
  };

  Flood(const std::string& target, const Shape& shape, int first_id)
      : shape_(shape), request_(OpenPlanRequest("hlsd-1.0")) {
    for (int c = 0; c < shape.connections; ++c) {
      channels_.push_back(Connection(target, first_id + c));
    }
    // A well-formed Plan request of about big_bytes for a policy nobody serves: the server must
    // receive all of it before it can parse it and refuse it (NOT_FOUND). Serialized once:
    // every call sends the same slices.
    if (shape.big > 0) {
      v1::PlanRequest big;
      big.set_policy("flood");
      big.mutable_scan()->mutable_ranges()->Resize(shape.big_bytes / 4, 1.0f);
      grpc::Slice slice(big.SerializeAsString());
      big_request_ = grpc::ByteBuffer(&slice, 1);
    }
  }
  ~Flood() { Close(); }

  // Opens every stream; returns once each has been answered, has ended, or 'patience' passed.
  void Open(milliseconds patience) {
    for (const auto& channel : channels_) {
      // A channel without calls is polled by nobody: connect it here.
      if (shape_.sessions == 0 && shape_.reflection == 0) channel->WaitForConnected(In(patience));
      auto stub = v1::Planner::NewStub(channel);
      grpc::GenericStub generic(channel);
      for (int s = 0; s < shape_.sessions; ++s) {
        sessions_.push_back(std::make_unique<SessionStream>(&session_outcomes_));
        stub->async()->PlanStream(sessions_.back()->context(), sessions_.back().get());
        sessions_.back()->Start(&request_);
      }
      for (int r = 0; r < shape_.reflection; ++r) {
        reflection_.push_back(std::make_unique<RawStream>(&reflection_outcomes_));
        generic.PrepareBidiStreamingCall(
            reflection_.back()->context(),
            "/grpc.reflection.v1alpha.ServerReflection/ServerReflectionInfo", {},
            reflection_.back().get());
        reflection_.back()->Start(nullptr);
      }
      stubs_.push_back(std::move(stub));
      generic_.push_back(std::make_unique<grpc::GenericStub>(channel));
      big_.emplace_back();
    }
    const auto until = Clock::now() + patience;
    while (Clock::now() < until && answered_sessions() + ended_sessions() < sessions_.size()) {
      std::this_thread::sleep_for(milliseconds(20));
    }
  }

  // For 'duration': keeps 'big' Plan calls with a big request in flight on every connection
  // (each one ended is replaced by a new one).
  void SendBig(milliseconds duration) {
    const auto until = Clock::now() + duration;
    while (Clock::now() < until) {
      for (size_t c = 0; c < big_.size(); ++c) {
        auto& streams = big_[c];
        streams.erase(
            std::remove_if(streams.begin(), streams.end(), [](const auto& s) { return s->done(); }),
            streams.end());
        while (static_cast<int>(streams.size()) < shape_.big) {
          streams.push_back(
              std::make_unique<BigCall>(generic_[c].get(), &big_request_, &big_outcomes_));
          ++big_started_;
        }
      }
      std::this_thread::sleep_for(milliseconds(5));
    }
    CloseBig();
  }

  // Cancels every stream still open (the client goes away) and waits for each to end.
  void Close() {
    CloseBig();
    for (auto& s : sessions_) s->Cancel();
    for (auto& s : reflection_) s->Cancel();
    for (auto& s : sessions_) s->WaitDone();
    for (auto& s : reflection_) s->WaitDone();
    sessions_.clear();
    reflection_.clear();
    stubs_.clear();
    generic_.clear();
    channels_.clear();
  }

  void CloseBig() {
    for (auto& calls : big_) {
      for (auto& c : calls) c->Cancel();
    }
    for (auto& calls : big_) {
      for (auto& c : calls) {
        while (!c->done()) std::this_thread::sleep_for(milliseconds(1));
      }
    }
    big_.clear();
  }

  size_t answered_sessions() const {
    return std::count_if(sessions_.begin(), sessions_.end(),
                         [](const auto& s) { return s->answered(); });
  }
  size_t ended_sessions() const {
    return std::count_if(sessions_.begin(), sessions_.end(),
                         [](const auto& s) { return s->done(); });
  }
  size_t ended_reflection() const {
    return std::count_if(reflection_.begin(), reflection_.end(),
                         [](const auto& s) { return s->done(); });
  }
  int connected() const {
    int n = 0;
    for (const auto& c : channels_) n += c->GetState(false) == GRPC_CHANNEL_READY ? 1 : 0;
    return n;
  }
  const Outcomes& session_outcomes() const { return session_outcomes_; }
  const Outcomes& reflection_outcomes() const { return reflection_outcomes_; }
  const Outcomes& big_outcomes() const { return big_outcomes_; }
  int big_started() const { return big_started_; }

 private:
  Shape shape_;
  v1::PlanRequest request_;
  std::vector<std::shared_ptr<grpc::Channel>> channels_;
  std::vector<std::unique_ptr<v1::Planner::Stub>> stubs_;
  Outcomes session_outcomes_;
  Outcomes reflection_outcomes_;
  Outcomes big_outcomes_;
  grpc::ByteBuffer big_request_;
  std::vector<std::unique_ptr<grpc::GenericStub>> generic_;
  std::vector<std::vector<std::unique_ptr<BigCall>>> big_;
  int big_started_ = 0;
  std::vector<std::unique_ptr<SessionStream>> sessions_;
  std::vector<std::unique_ptr<RawStream>> reflection_;
};

// A well-behaved client on a connection of its own, opened before the flood, calling Plan the
// way a robot's control loop does: one cycle after another, each with a deadline. Inside a
// cycle, an attempt that fails with a retryable status (UNAVAILABLE: a GOAWAY; RESOURCE_EXHAUSTED:
// a stream the server's memory reclaimer cut) is tried again at once; the cycle fails only if
// no answer comes within its deadline.
class SteadyClient {
 public:
  SteadyClient(const std::string& target, int id, milliseconds deadline)
      : channel_(ReconnectingChannel(target, id)),
        stub_(v1::Planner::NewStub(channel_)),
        deadline_(deadline) {}
  bool Connect() { return channel_->WaitForConnected(In(seconds(5))); }
  void Start() {
    thread_ = std::thread([this] {
      const v1::PlanRequest request = OpenPlanRequest("hlsd-1.0");
      while (!stop_) {
        const auto start = Clock::now();
        const auto cycle_deadline = std::chrono::system_clock::now() + deadline_;
        grpc::Status s;
        for (;;) {
          grpc::ClientContext context;
          context.set_deadline(cycle_deadline);
          context.set_wait_for_ready(true);  // through a reconnection after a GOAWAY
          v1::PlanResponse response;
          s = stub_->Plan(&context, request, &response);
          const bool retry = s.error_code() == grpc::StatusCode::UNAVAILABLE ||
                             s.error_code() == grpc::StatusCode::RESOURCE_EXHAUSTED;
          if (!retry || std::chrono::system_clock::now() >= cycle_deadline) break;
          attempts_failed_.Add(s);
        }
        const auto took = std::chrono::duration_cast<milliseconds>(Clock::now() - start);
        cycles_.Add(s);
        if (s.ok()) slowest_ms_ = std::max<int64_t>(slowest_ms_, took.count());
        std::this_thread::sleep_for(milliseconds(20));
      }
    });
  }
  void Stop() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
  }
  const Outcomes& cycles() const { return cycles_; }
  const Outcomes& attempts_failed() const { return attempts_failed_; }
  int64_t slowest_ms() const { return slowest_ms_; }

 private:
  // Reconnects within 50-200 ms after its connection is closed or refused (gRPC's default
  // backoff starts at 1 s, longer than a cycle).
  static std::shared_ptr<grpc::Channel> ReconnectingChannel(const std::string& target, int id) {
    grpc::ChannelArguments args;
    args.SetInt("mirage.test.connection", id);
    args.SetInt(GRPC_ARG_INITIAL_RECONNECT_BACKOFF_MS, 50);
    args.SetInt(GRPC_ARG_MIN_RECONNECT_BACKOFF_MS, 50);
    args.SetInt(GRPC_ARG_MAX_RECONNECT_BACKOFF_MS, 200);
    return grpc::CreateCustomChannel(target, grpc::InsecureChannelCredentials(), args);
  }

  std::shared_ptr<grpc::Channel> channel_;
  std::unique_ptr<v1::Planner::Stub> stub_;
  milliseconds deadline_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
  Outcomes cycles_;
  Outcomes attempts_failed_;
  std::atomic<int64_t> slowest_ms_{0};
};

}  // namespace mirage::testing::flood

#endif  // MIRAGE_TESTS_SUPPORT_FLOOD_CLIENTS_H_
