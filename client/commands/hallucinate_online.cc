#include "client/commands/hallucinate_online.h"

#include <algorithm>
#include <cstdio>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "client/commands/common_options.h"
#include "client/render/scene_renderer.h"
#include "client/service/planner_client.h"
#include "core/data/run_file.h"
#include "proto/convert/hallucinate_request.h"

namespace mirage::client {
namespace {

constexpr char kCommand[] = "hallucinate";

// The trajectory from 'record' on: poses in the run's odometry frame and the measured
// velocities, one every 1 / rate seconds.
absl::StatusOr<v1::Trajectory> TrajectoryFrom(const data::RecordedRun& run, size_t record) {
  if (record >= run.records.size()) {
    return absl::InvalidArgumentError(
        absl::StrFormat("--record %d is past the run's %d records", record, run.records.size()));
  }
  double dt = run.rate_hz > 0.0 ? 1.0 / run.rate_hz : 0.0;
  if (dt <= 0.0 && run.records.size() > 1) dt = run.records[1].t - run.records[0].t;
  const size_t end = std::min(run.records.size(),
                              record + static_cast<size_t>(proto_convert::kMaxTrajectoryPoses));
  v1::Trajectory t;
  t.set_dt(dt);
  for (size_t k = record; k < end; ++k) {
    const data::RunRecord& r = run.records[k];
    v1::Pose2D* p = t.add_poses();
    p->set_x(r.pose.x);
    p->set_y(r.pose.y);
    p->set_yaw(r.pose.yaw);
    v1::Twist2D* v = t.add_velocities();
    v->set_v(r.velocity.v);
    v->set_w(r.velocity.w);
  }
  return t;
}

// The panel for the first configuration of a response.
absl::StatusOr<render::HallucinationPanel> PanelFor(const v1::HallucinateResponse& response,
                                                    data::Technique technique,
                                                    const HallucinateOnlineOptions& o,
                                                    const data::RecordedRun& run) {
  absl::StatusOr<proto_convert::HallucinateResult> result =
      proto_convert::FromHallucinateResponse(response);
  if (!result.ok()) return result.status();
  if (result->configurations.empty()) {
    return absl::InternalError(absl::StrCat(o.server.target, " answered no configuration"));
  }
  hallucination::ConfigurationHallucination& c = result->configurations.front();
  render::HallucinationPanel panel;
  panel.technique = technique;
  panel.lidar = result->lidar;
  panel.footprint = result->footprint;
  panel.plan = std::move(c.plan);
  panel.scan = std::move(c.scan);
  panel.local_goal = c.local_goal;
  const size_t beams = static_cast<size_t>(panel.lidar.beams);
  for (size_t k = 0; k + beams <= c.samples.size(); k += beams) {
    panel.sampled_scans.emplace_back(c.samples.begin() + static_cast<std::ptrdiff_t>(k),
                                     c.samples.begin() + static_cast<std::ptrdiff_t>(k + beams));
  }
  panel.caption = absl::StrFormat("%s record %d (t = %.2f s) from %s | v %.2f m/s, w %.2f rad/s",
                                  run.dataset, o.record, run.records[o.record].t, o.server.target,
                                  panel.plan.velocity.v, panel.plan.velocity.w);
  return panel;
}

}  // namespace

int RunHallucinateOnline(const HallucinateOnlineOptions& o) {
  std::vector<data::Technique> techniques;
  if (o.technique == "both") {
    techniques = {data::Technique::kMostConstrained, data::Technique::kMinimal};
  } else {
    absl::StatusOr<data::Technique> t = ParseTechnique(o.technique);
    if (!t.ok()) return ReportError(kCommand, t.status());
    techniques = {*t};
  }
  absl::StatusOr<data::RecordedRun> run = data::ReadRunFile(o.run);
  if (!run.ok()) return ReportError(kCommand, run.status());
  absl::StatusOr<v1::Trajectory> trajectory = TrajectoryFrom(*run, o.record);
  if (!trajectory.ok()) return ReportError(kCommand, trajectory.status());

  absl::StatusOr<PlannerClient> client = PlannerClient::Connect(o.server);
  if (!client.ok()) return ReportError(kCommand, client.status());
  std::vector<render::HallucinationPanel> panels;
  for (data::Technique technique : techniques) {
    const bool minimal = technique == data::Technique::kMinimal;
    v1::HallucinateRequest request;
    request.set_technique(minimal ? v1::TECHNIQUE_MINIMAL : v1::TECHNIQUE_MOST_CONSTRAINED);
    *request.mutable_trajectory() = *trajectory;
    request.set_samples(minimal ? o.scans : 0);
    request.set_seed(o.seed);
    request.set_max_configurations(1);  // the configuration at the first pose: the record
    request.set_include_geometry(true);
    absl::StatusOr<v1::HallucinateResponse> response = client->Hallucinate(request, o.timeout_s);
    if (!response.ok()) return ReportError(kCommand, response.status());
    absl::StatusOr<render::HallucinationPanel> panel = PanelFor(*response, technique, o, *run);
    if (!panel.ok()) return ReportError(kCommand, panel.status());
    panels.push_back(*std::move(panel));
  }
  render::RenderOptions options;
  options.title = absl::StrFormat("Hallucinated obstacles from %s for %s, record %d",
                                  o.server.target, o.run, o.record);
  if (absl::Status s = render::RenderHallucination(o.out, panels, options); !s.ok()) {
    return ReportError(kCommand, s);
  }
  absl::PrintF("wrote %s (%d panel%s) from %s\n", o.out, panels.size(),
               panels.size() == 1 ? "" : "s", o.server.target);
  return 0;
}

}  // namespace mirage::client
