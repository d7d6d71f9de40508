#include "client/commands/bench_load.h"

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <utility>
#include <vector>

namespace mirage::client {
namespace {

using Clock = std::chrono::steady_clock;

// Shared by the workers: tickets for requests, and the count of workers still running.
class Run {
 public:
  Run(const LoadSpec& spec, int workers)
      : spec_(spec),
        end_(Clock::now() + std::chrono::microseconds(static_cast<int64_t>(spec.duration_s * 1e6))),
        running_(workers) {}

  // One more request; false when the run is over.
  bool Ticket() {
    if (spec_.count > 0) return issued_.fetch_add(1) < spec_.count;
    return Clock::now() < end_;
  }

  void WorkerDone() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (--running_ == 0) done_.notify_all();
  }

  void Wait() {
    std::unique_lock<std::mutex> lock(mutex_);
    done_.wait(lock, [this] { return running_ == 0; });
  }

  const LoadSpec& spec() const { return spec_; }

 private:
  const LoadSpec spec_;
  const Clock::time_point end_;
  std::atomic<int64_t> issued_{0};
  std::mutex mutex_;
  std::condition_variable done_;
  int running_;
};

double MicrosSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
}

// The unary RPCs a worker can send: the stub, messages and callback call of each, and whether
// an OK answer counts as a success.
struct PlanRpc {
  using Stub = v1::Planner::Stub;
  using Request = v1::PlanRequest;
  using Response = v1::PlanResponse;
  template <typename Done>
  static void Call(Stub* stub, grpc::ClientContext* context, const Request* request,
                   Response* response, Done&& done) {
    stub->async()->Plan(context, request, response, std::forward<Done>(done));
  }
  static bool Serving(const Response&) { return true; }
};

struct CheckRpc {
  using Stub = grpc::health::v1::Health::Stub;
  using Request = grpc::health::v1::HealthCheckRequest;
  using Response = grpc::health::v1::HealthCheckResponse;
  template <typename Done>
  static void Call(Stub* stub, grpc::ClientContext* context, const Request* request,
                   Response* response, Done&& done) {
    stub->async()->Check(context, request, response, std::forward<Done>(done));
  }
  static bool Serving(const Response& r) {
    return r.status() == grpc::health::v1::HealthCheckResponse::SERVING;
  }
};

// Unary calls one after another; each completion issues the next.
template <typename Rpc>
class UnaryWorker {
 public:
  using Stub = typename Rpc::Stub;
  using Request = typename Rpc::Request;
  using Response = typename Rpc::Response;

  UnaryWorker(Run* run, Stub* stub, const Request& request, LoadResult* out)
      : run_(run), stub_(stub), request_(request), out_(out) {}

  void Next() {
    if (!run_->Ticket()) {
      run_->WorkerDone();
      return;
    }
    context_ = std::make_unique<grpc::ClientContext>();
    context_->set_deadline(
        std::chrono::system_clock::now() +
        std::chrono::microseconds(static_cast<int64_t>(run_->spec().timeout_s * 1e6)));
    response_.Clear();
    t0_ = Clock::now();
    Rpc::Call(stub_, context_.get(), &request_, &response_, [this](grpc::Status s) {
      if (s.ok() && !Rpc::Serving(response_)) {
        ++out_->not_serving;
      } else {
        ++out_->codes[s.error_code()];
        if (s.ok()) out_->latency_us.push_back(MicrosSince(t0_));
      }
      Next();
    });
  }

 private:
  Run* run_;
  Stub* stub_;
  const Request& request_;
  LoadResult* out_;
  std::unique_ptr<grpc::ClientContext> context_;
  Response response_;
  Clock::time_point t0_;
};

// One PlanStream session: write a request, read its response, write the next with the state.
// It deletes itself when the session ends; a failed session is counted and replaced by a new
// one (a reactor serves one call only).
class StreamWorker final : public grpc::ClientBidiReactor<v1::PlanRequest, v1::PlanResponse> {
 public:
  // Starts a session when the run has a ticket for it, else reports the worker done.
  static void Open(Run* run, v1::Planner::Stub* stub, const v1::PlanRequest* first,
                   LoadResult* out) {
    if (!run->Ticket()) {
      run->WorkerDone();
      return;
    }
    auto* w = new StreamWorker(run, stub, first, out);
    stub->async()->PlanStream(&w->context_, w);
    w->Send();
    w->StartCall();
  }

  void OnWriteDone(bool ok) override {
    if (ok) StartRead(&response_);  // else OnDone follows with the stream's status
  }

  void OnReadDone(bool ok) override {
    if (!ok) return;  // the stream ended: OnDone has its status
    out_->latency_us.push_back(MicrosSince(t0_));
    ++out_->codes[grpc::StatusCode::OK];
    if (run_->Ticket()) {
      request_.set_planner_state(response_.planner_state());
      Send();
    } else {
      finished_ = true;
      StartWritesDone();
    }
  }

  void OnDone(const grpc::Status& s) override {
    if (!s.ok()) ++out_->codes[s.error_code()];
    if (finished_) {
      run_->WorkerDone();
    } else {
      Open(run_, stub_, first_, out_);
    }
    delete this;
  }

 private:
  StreamWorker(Run* run, v1::Planner::Stub* stub, const v1::PlanRequest* first, LoadResult* out)
      : run_(run), stub_(stub), first_(first), out_(out), request_(*first) {}

  void Send() {
    t0_ = Clock::now();
    StartWrite(&request_);
  }

  Run* run_;
  v1::Planner::Stub* stub_;
  const v1::PlanRequest* first_;
  LoadResult* out_;
  grpc::ClientContext context_;
  v1::PlanRequest request_;
  v1::PlanResponse response_;
  Clock::time_point t0_;
  bool finished_ = false;
};

// Starts one worker per spec.concurrency with 'start(worker, stub, out)', waits for them all
// and merges what they saw.
template <typename Stub, typename Start>
LoadResult Drive(const LoadSpec& spec, const std::vector<Stub*>& stubs, Start start) {
  const size_t n = static_cast<size_t>(spec.concurrency);
  std::vector<LoadResult> results(n);
  Run run(spec, spec.concurrency);
  const Clock::time_point start_time = Clock::now();
  for (size_t w = 0; w < n; ++w) start(&run, stubs[w % stubs.size()], &results[w]);
  run.Wait();
  LoadResult all;
  all.total_s = std::chrono::duration<double>(Clock::now() - start_time).count();
  for (const LoadResult& r : results) {
    all.latency_us.insert(all.latency_us.end(), r.latency_us.begin(), r.latency_us.end());
    for (const auto& [c, k] : r.codes) all.codes[c] += k;
    all.not_serving += r.not_serving;
  }
  return all;
}

template <typename Rpc>
LoadResult DriveUnary(const LoadSpec& spec, const std::vector<typename Rpc::Stub*>& stubs,
                      const typename Rpc::Request& request) {
  std::vector<std::unique_ptr<UnaryWorker<Rpc>>> workers;
  workers.reserve(static_cast<size_t>(spec.concurrency));
  return Drive(spec, stubs, [&](Run* run, typename Rpc::Stub* stub, LoadResult* out) {
    workers.push_back(std::make_unique<UnaryWorker<Rpc>>(run, stub, request, out));
    workers.back()->Next();
  });
}

}  // namespace

LoadResult RunLoad(const LoadSpec& spec, const std::vector<v1::Planner::Stub*>& stubs,
                   const v1::PlanRequest& request) {
  if (!spec.stream) return DriveUnary<PlanRpc>(spec, stubs, request);
  return Drive(spec, stubs, [&request](Run* run, v1::Planner::Stub* stub, LoadResult* out) {
    StreamWorker::Open(run, stub, &request, out);
  });
}

LoadResult RunLoad(const LoadSpec& spec, const std::vector<grpc::health::v1::Health::Stub*>& stubs,
                   const grpc::health::v1::HealthCheckRequest& request) {
  return DriveUnary<CheckRpc>(spec, stubs, request);
}

}  // namespace mirage::client
