#ifndef MIRAGE_SERVER_MODEL_RELOADER_H_
#define MIRAGE_SERVER_MODEL_RELOADER_H_

#include <grpcpp/health_check_service_interface.h>

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "absl/base/thread_annotations.h"
#include "absl/status/statusor.h"
#include "absl/synchronization/mutex.h"
#include "server/planner_service.h"
#include "server/policy_registry.h"

namespace mirage::server {

// Replaces the policies a PlannerService answers for, while it serves (SIGHUP, or
// mirage.v1.Admin/ReloadModels). While loading, health reports NOT_SERVING for the server, the
// Planner service and every policy, and the old policies keep answering; on success the new
// registry is swapped in (calls in flight finish on the old one), policies that went away stay
// NOT_SERVING and the rest report SERVING; on failure the old registry stays and health returns
// to SERVING. Reloads are serialised.
class ModelReloader {
 public:
  using Loader = std::function<absl::StatusOr<std::shared_ptr<const PolicyRegistry>>()>;
  // Told of every reload's outcome (e.g. for metrics); 'registry' is the one serving after it.
  using Observer = std::function<void(bool ok, const PolicyRegistry& registry)>;

  struct Result {
    std::shared_ptr<const PolicyRegistry> registry;  // serving now
    double load_seconds = 0.0;
    uint64_t generation = 0;
  };

  // The service's current registry is generation 1.
  ModelReloader(Loader loader, PlannerService* service, Observer observer = nullptr);

  // The health service to report to (it exists only once the gRPC server is built); before
  // this, or with null, nothing is reported. Call before the first Reload.
  void AttachHealth(grpc::HealthCheckServiceInterface* health) { health_ = health; }

  // Loads and swaps. FailedPrecondition (with what failed) when the load fails; the old
  // policies are then still serving.
  absl::StatusOr<Result> Reload() ABSL_LOCKS_EXCLUDED(reload_mutex_);

  // Reports SERVING for the server, the Planner service and every current policy.
  void ReportServing();

  uint64_t generation() const { return generation_.load(); }

 private:
  void SetAll(const PolicyRegistry& registry, bool serving);

  Loader loader_;
  PlannerService* service_;
  grpc::HealthCheckServiceInterface* health_ = nullptr;
  Observer observer_;
  // Held through a whole Reload (load, swap, health): one reload at a time. It guards no field:
  // the service swaps its registry under its own lock, and generation_ is atomic.
  absl::Mutex reload_mutex_;
  std::atomic<uint64_t> generation_{1};
};

}  // namespace mirage::server

#endif  // MIRAGE_SERVER_MODEL_RELOADER_H_
