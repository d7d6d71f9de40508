// mirage-fuzz-seeds: writes the fuzzers' seed corpora from real traffic and real files.
//   plan_request/         every 10th PlanRequest the robot bridge's control loop sends while
//                         the simulated robot drives a BARN world, for each shipped policy
//                         (through an in-process link to the same planners a server serves)
//   hallucinate_request/  Hallucinate requests for that drive's trajectory (poses, commands,
//                         both techniques, samples, geometry)
//   model_file/           small models of both techniques, as files and as bare payloads
//   data_file/            an exploration run and sample sets of both techniques built from it
//                         (the learning pipeline's own steps), as payloads and as files
//   config/               the shipped config files, each behind its schema's selector byte
// Usage: mirage-fuzz-seeds OUT_DIR WORLD_FILE WALLS_FILE
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "core/common/atomic_file.h"
#include "core/data/container_file.h"
#include "core/data/exploration.h"
#include "core/data/run_file.h"
#include "core/data/sample_file.h"
#include "core/hallucination/sample_builder.h"
#include "fuzz/fuzz_models.h"
#include "proto/convert/model_file.h"
#include "proto/convert/plan_request.h"
#include "robot_bridge/control_loop.h"
#include "robot_bridge/planner_link.h"
#include "robot_bridge/sim_robot.h"
#include "server/policy_registry.h"
#include "spdlog/spdlog.h"

namespace mirage {
namespace {

namespace fs = std::filesystem;

void Write(const fs::path& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

// The bridge's link, answered in process by the server's planners, keeping what it was sent.
class RecordingLink final : public robot_bridge::PlannerLink {
 public:
  explicit RecordingLink(const server::PolicyRegistry* registry) : registry_(registry) {}
  absl::StatusOr<v1::PlanResponse> Plan(const v1::PlanRequest& request,
                                        std::chrono::steady_clock::time_point) override {
    sent.push_back(request);
    const planning::Planner* planner = registry_->Find(request.policy());
    if (planner == nullptr) return absl::NotFoundError(request.policy());
    absl::StatusOr<planning::PlanInput> input = proto_convert::ToPlanInput(request);
    if (!input.ok()) return input.status();
    absl::StatusOr<planning::PlanOutput> out = planner->Plan(*input);
    if (!out.ok()) return out.status();
    v1::PlanResponse response;
    proto_convert::ToPlanResponse(*out, planner->info().version, &response);
    return response;
  }
  int WaitForConnected(std::chrono::steady_clock::time_point) override { return 1; }
  std::string last_server() const override { return "in-process"; }
  robot_bridge::PlannerLinkStats stats() const override { return {}; }

  std::vector<v1::PlanRequest> sent;

 private:
  const server::PolicyRegistry* registry_;
};

nn::Model SmallModel(data::Technique technique, uint64_t seed) {
  nn::Model m;
  m.name = technique == data::Technique::kMinimal ? "hlsd-small" : "lfh-small";
  m.encoding.lidar = geometry::LidarSpec::Ust10lx(2.5);
  m.encoding.lidar.beams = 24;
  m.encoding.lidar.angle_increment = 2.0 * 2.35619449 / 23.0;
  nn::Architecture arch;
  arch.inputs = m.encoding.size();
  arch.layers = {{8, nn::Activation::kLeakyRelu}, {2, nn::Activation::kIdentity}};
  m.mlp = nn::Mlp(arch);
  m.mlp.Initialize(seed);
  m.input_mean = Eigen::VectorXf::Zero(arch.inputs);
  m.input_std = Eigen::VectorXf::Ones(arch.inputs);
  m.output_mean = Eigen::VectorXf::Zero(2);
  m.output_std = Eigen::VectorXf::Ones(2);
  m.provenance.technique = technique;
  m.provenance.dataset = "d0.4";
  return m;
}

int Run(const fs::path& out, const std::string& world, const std::string& walls) {
  spdlog::set_level(spdlog::level::warn);  // the control loop logs every goal and mode change
  for (const char* d :
       {"plan_request", "hallucinate_request", "model_file", "data_file", "config"}) {
    fs::create_directories(out / d);
  }
  auto registry = server::PolicyRegistry::Load(fuzz::ModelsDir(), planning::PlannerConfig{});
  if (!registry.ok()) return std::fprintf(stderr, "%s\n", registry.status().ToString().c_str()), 1;

  // PlanRequests from the bridge's own control loop, and the drive's trajectory.
  v1::Trajectory trajectory;
  for (const std::string policy : {"lfh-1.0", "hlsd-1.0", "hlsd-1.0-safety", "dwa"}) {
    auto robot = robot_bridge::SimRobot::FromWorldFile(world, walls, {});
    if (!robot.ok()) return std::fprintf(stderr, "%s\n", robot.status().ToString().c_str()), 1;
    RecordingLink link(registry->get());
    robot_bridge::ControlLoopConfig config;
    config.policy = policy;
    robot_bridge::ControlLoop loop(config, robot->get(), &link);
    for (int cycle = 0; cycle < 200 && !(*robot)->Finished(); ++cycle) {
      loop.RunCycle();
      if (policy == "lfh-1.0" && cycle < 120) {
        auto odom = (*robot)->LatestOdometry();
        if (odom.has_value()) {
          v1::Pose2D* p = trajectory.add_poses();
          p->set_x(odom->pose.x);
          p->set_y(odom->pose.y);
          p->set_yaw(odom->pose.yaw);
        }
      }
      (void)(*robot)->WaitUntil((*robot)->Now() + config.period());
    }
    for (size_t i = 0; i < link.sent.size(); i += 10) {
      Write(out / "plan_request" / absl::StrCat(policy, "-", i, ".pb"),
            link.sent[i].SerializeAsString());
    }
  }
  trajectory.set_dt(0.05);
  int n = 0;
  for (v1::Technique technique : {v1::TECHNIQUE_MOST_CONSTRAINED, v1::TECHNIQUE_MINIMAL}) {
    for (bool geometry : {false, true}) {
      v1::HallucinateRequest r;
      r.set_technique(technique);
      *r.mutable_trajectory() = trajectory;
      r.set_max_configurations(2);
      r.set_include_geometry(geometry);
      if (technique == v1::TECHNIQUE_MINIMAL) r.set_samples(2);
      r.set_seed(7);
      Write(out / "hallucinate_request" / absl::StrCat("poses-", n++, ".pb"),
            r.SerializeAsString());
    }
  }
  v1::HallucinateRequest commands;
  commands.set_technique(v1::TECHNIQUE_MINIMAL);
  for (int i = 0; i < 200; ++i) {  // 10 s: longer than one plan horizon
    v1::Twist2D* c = commands.mutable_trajectory()->add_commands();
    c->set_v(0.5);
    c->set_w(i < 100 ? 0.6 : -0.6);
  }
  commands.mutable_trajectory()->set_dt(0.05);
  commands.set_max_configurations(2);
  commands.mutable_lidar()->set_beams(64);
  commands.mutable_lidar()->set_angle_min(-2.0f);
  commands.mutable_lidar()->set_angle_increment(4.0f / 63.0f);
  commands.mutable_lidar()->set_range_max(3.0f);
  Write(out / "hallucinate_request" / "commands-64-beams.pb", commands.SerializeAsString());

  // Models.
  for (data::Technique t : {data::Technique::kMostConstrained, data::Technique::kMinimal}) {
    const nn::Model m = SmallModel(t, 3);
    Write(out / "model_file" / (m.name + ".payload"), proto_convert::EncodeModelPayload(m));
    Write(out / "model_file" / (m.name + ".model"),
          data::EncodeContainer(data::FileKind::kModel, proto_convert::EncodeModelPayload(m)));
  }

  // Data sets: a short exploration and samples built from it by the pipeline's own step.
  data::ExplorationConfig exploration = data::ExplorationPresetD10();
  exploration.duration_s = 20.0;  // longer than one plan horizon (8 s)
  absl::StatusOr<data::RecordedRun> run = data::Explore(exploration, 11);
  if (!run.ok()) return std::fprintf(stderr, "%s\n", run.status().ToString().c_str()), 1;
  const std::string run_payload = data::EncodeRunPayload(*run);
  Write(out / "data_file" / "run.payload", std::string(1, '\0') + run_payload);
  Write(out / "data_file" / "run.file",
        "\x02" + data::EncodeContainer(data::FileKind::kRecordedRun, run_payload));
  for (data::Technique t : {data::Technique::kMostConstrained, data::Technique::kMinimal}) {
    hallucination::HallucinationConfig h;
    h.technique = t;
    h.lidar.beams = 32;
    h.lidar.angle_increment = 2.0 * 2.35619449 / 31.0;
    h.sample_stride = 100;
    absl::StatusOr<data::SampleSet> set = hallucination::BuildSamples(*run, h, 5, 1);
    if (!set.ok()) return std::fprintf(stderr, "%s\n", set.status().ToString().c_str()), 1;
    const std::string payload = data::EncodeSamplePayload(*set);
    const std::string name = t == data::Technique::kMinimal ? "minimal" : "most-constrained";
    Write(out / "data_file" / (name + ".payload"), std::string(1, '\1') + payload);
    Write(out / "data_file" / (name + ".file"),
          "\x02" + data::EncodeContainer(data::FileKind::kTrainingSamples, payload));
  }

  // Configs: selector byte (config_fuzzer.cc) + the shipped file.
  const std::pair<char, const char*> configs[] = {{'\0', "server"},
                                                  {'\1', "bridge"},
                                                  {'\2', "pipeline"},
                                                  {'\3', "planner"},
                                                  {'\4', "navigation"}};
  for (const auto& [selector, name] : configs) {
    absl::StatusOr<std::string> text =
        common::ReadFile(absl::StrCat(MIRAGE_SOURCE_DIR, "/config/", name, ".textproto"));
    if (!text.ok()) return std::fprintf(stderr, "%s\n", text.status().ToString().c_str()), 1;
    Write(out / "config" / (std::string(name) + ".textproto"), std::string(1, selector) + *text);
  }
  std::printf("seeds in %s\n", out.c_str());
  return 0;
}

}  // namespace
}  // namespace mirage

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: %s OUT_DIR WORLD_FILE WALLS_FILE\n", argv[0]);
    return 2;
  }
  return mirage::Run(argv[1], argv[2], argv[3]);
}
