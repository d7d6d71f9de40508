// Fuzzes model file loading: the bytes as a whole model file (container header and checksums,
// then the payload) and as a payload alone (past the checksums, where a corrupt or hostile file
// that kept its checksums right would land). Properties:
//  - a refusal is DATA_LOSS (truncated, corrupt) or INVALID_ARGUMENT (foreign, inconsistent);
//  - a model that loads passes Model::Validate and gets a planner; for an open scan that planner
//    answers a finite command, or INTERNAL when the network's output is not finite (weights
//    that validate can overflow), never an inf or NaN command.
#include <cmath>
#include <cstdint>
#include <memory>
#include <string>

#include "absl/strings/string_view.h"
#include "core/data/container_file.h"
#include "core/planning/planner_factory.h"
#include "fuzz/fuzz_check.h"
#include "proto/convert/model_file.h"

namespace {

using mirage::data::FileKind;

void CheckModel(absl::StatusOr<mirage::nn::Model> model) {
  if (!model.ok()) {
    CheckFileRefusal(model.status());
    return;
  }
  const absl::Status valid = model->Validate();
  FUZZ_CHECK(valid.ok(), "a loaded model fails Validate: %s", valid.ToString().c_str());
  auto shared = std::make_shared<const mirage::nn::Model>(*std::move(model));
  absl::StatusOr<std::unique_ptr<mirage::planning::Planner>> planner =
      mirage::planning::MakeModelPlanner(shared, mirage::planning::PlannerConfig{});
  if (!planner.ok()) {
    CheckFileRefusal(planner.status());
    return;
  }
  mirage::planning::PlanInput input;
  input.scan.layout = mirage::geometry::LidarSpec::Ust10lx(30.0);
  input.scan.ranges.assign(static_cast<size_t>(input.scan.layout.beams), 5.0f);
  input.goal = {3.0, 0.0};
  absl::StatusOr<mirage::planning::PlanOutput> out = (*planner)->Plan(input);
  if (!out.ok()) {
    // Weights that validate can still overflow: the planner must refuse, not command inf.
    FUZZ_CHECK(out.status().code() == absl::StatusCode::kInternal, "a loaded model: %s",
               out.status().ToString().c_str());
    return;
  }
  FUZZ_CHECK(std::isfinite(out->cmd.v) && std::isfinite(out->cmd.w), "command (%g, %g)", out->cmd.v,
             out->cmd.w);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const absl::string_view bytes(reinterpret_cast<const char*>(data), size);
  absl::StatusOr<absl::string_view> payload =
      mirage::data::DecodeContainer("fuzz.model", bytes, FileKind::kModel);
  if (payload.ok()) {
    CheckModel(mirage::proto_convert::DecodeModelPayload("fuzz.model", *payload));
  } else {
    CheckFileRefusal(payload.status());
  }
  CheckModel(mirage::proto_convert::DecodeModelPayload("fuzz.payload", bytes));
  return 0;
}
