#include "server/model_reloader.h"

#include <malloc.h>

#include <chrono>

#include "absl/strings/str_cat.h"
#include "logging/logging.h"

namespace mirage::server {

namespace {
constexpr const char* kPlannerServiceName = "mirage.v1.Planner";
}  // namespace

ModelReloader::ModelReloader(Loader loader, PlannerService* service, Observer observer)
    : loader_(std::move(loader)), service_(service), observer_(std::move(observer)) {}

void ModelReloader::SetAll(const PolicyRegistry& registry, bool serving) {
  if (health_ == nullptr) return;
  health_->SetServingStatus("", serving);
  health_->SetServingStatus(kPlannerServiceName, serving);
  for (const std::string& name : registry.Names()) health_->SetServingStatus(name, serving);
}

void ModelReloader::ReportServing() { SetAll(*service_->registry(), true); }

absl::StatusOr<ModelReloader::Result> ModelReloader::Reload() {
  absl::MutexLock lock(&reload_mutex_);
  std::shared_ptr<const PolicyRegistry> old = service_->registry();
  logging::Info("reloading models", {{"generation", generation_.load()}});
  SetAll(*old, false);
  const auto t0 = std::chrono::steady_clock::now();
  absl::StatusOr<std::shared_ptr<const PolicyRegistry>> loaded = loader_();
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!loaded.ok()) {
    SetAll(*old, true);
    logging::Warn("reload failed; the previous models keep serving",
                  {{"error", std::string(loaded.status().message())}, {"seconds", seconds}});
    if (observer_) observer_(false, *old);
    malloc_trim(0);  // what the failed load allocated
    return absl::FailedPreconditionError(absl::StrCat(
        "reload failed, the previous models keep serving: ", loaded.status().message()));
  }
  service_->SetRegistry(*loaded);
  if (health_ != nullptr) {
    for (const std::string& name : old->Names()) {
      if ((*loaded)->Find(name) == nullptr) health_->SetServingStatus(name, false);
    }
  }
  SetAll(**loaded, true);
  const uint64_t generation = ++generation_;
  logging::Info("reloaded models", {{"generation", generation},
                                    {"policies", static_cast<int64_t>((*loaded)->Names().size())},
                                    {"seconds", seconds}});
  if (observer_) observer_(true, **loaded);
  // The previous models (several MB of weights and predictors) are freed here unless a call in
  // flight still holds them; hand the memory back to the system now rather than when glibc
  // decides, so that reloads do not ratchet the server's resident size up (bench/soak.sh).
  old.reset();
  malloc_trim(0);
  return Result{*loaded, seconds, generation};
}

}  // namespace mirage::server
