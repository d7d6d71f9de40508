#include "core/sim/physics_robot.h"

#include <mujoco/mujoco.h>

#include <cmath>
#include <cstring>
#include <utility>

#include "absl/strings/str_cat.h"

namespace mirage::sim {
namespace {

constexpr const char* kWheelNames[4] = {"fl", "fr", "rl", "rr"};  // left: 0, 2; right: 1, 3
constexpr const char* kModelFile = "jackal.xml";

}  // namespace

struct PhysicsRobot::MuJoCo {
  ~MuJoCo() {
    if (d != nullptr) mj_deleteData(d);
    if (m != nullptr) mj_deleteModel(m);
  }
  mjModel* m = nullptr;
  mjData* d = nullptr;
  int base_qpos = 0, base_qvel = 0;
  int wheel_dof[4] = {0, 0, 0, 0};
  int actuator[4] = {0, 0, 0, 0};
  int first_obstacle = 0, obstacles = 0;           // obstacle geoms are consecutive
  std::vector<std::pair<int, std::string>> parts;  // robot geom id -> part name
};

absl::StatusOr<std::unique_ptr<PhysicsRobot>> PhysicsRobot::Create(
    const JackalConfig& config, const std::vector<geometry::Circle>& obstacles,
    const geometry::Pose2& start, uint64_t seed) {
  if (absl::Status s = config.Validate(); !s.ok()) return s;
  if (!(std::isfinite(start.x) && std::isfinite(start.y) && std::isfinite(start.yaw))) {
    return absl::InvalidArgumentError("PhysicsRobot: the start pose must be finite");
  }
  for (const geometry::Circle& o : obstacles) {
    if (!(std::isfinite(o.centre.x) && std::isfinite(o.centre.y) && o.radius > 0.0 &&
          std::isfinite(o.radius))) {
      return absl::InvalidArgumentError("PhysicsRobot: obstacles need finite centres and radii");
    }
  }
  // The model from memory: MuJoCo 2.2 parses MJCF from files only, so through its virtual file
  // system (a struct of about 2 MB: on the heap).
  const std::string xml = JackalMjcf(config, obstacles);
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  if (mj_makeEmptyFileVFS(vfs.get(), kModelFile, static_cast<int>(xml.size())) != 0) {
    return absl::InternalError("PhysicsRobot: MuJoCo's virtual file system refused the model");
  }
  const int file = mj_findFileVFS(vfs.get(), kModelFile);
  std::memcpy(vfs->filedata[file], xml.data(), xml.size());
  char error[1024] = "";
  auto mj = std::make_unique<MuJoCo>();
  mj->m = mj_loadXML(kModelFile, vfs.get(), error, sizeof(error));
  mj_deleteVFS(vfs.get());
  if (mj->m == nullptr) {
    return absl::InternalError(absl::StrCat("PhysicsRobot: MuJoCo refused the model: ", error));
  }
  mj->d = mj_makeData(mj->m);
  if (mj->d == nullptr) return absl::InternalError("PhysicsRobot: MuJoCo could not allocate");
  const mjModel* m = mj->m;
  const int base = mj_name2id(m, mjOBJ_JOINT, "base");
  mj->base_qpos = m->jnt_qposadr[base];
  mj->base_qvel = m->jnt_dofadr[base];
  for (int i = 0; i < 4; ++i) {
    const std::string wheel = absl::StrCat("wheel_", kWheelNames[i]);
    mj->wheel_dof[i] = m->jnt_dofadr[mj_name2id(m, mjOBJ_JOINT, wheel.c_str())];
    mj->actuator[i] = mj_name2id(m, mjOBJ_ACTUATOR, absl::StrCat("drive_", kWheelNames[i]).c_str());
    mj->parts.emplace_back(mj_name2id(m, mjOBJ_GEOM, wheel.c_str()), wheel);
  }
  mj->parts.emplace_back(mj_name2id(m, mjOBJ_GEOM, "chassis"), "chassis");
  if (config.fenders) mj->parts.emplace_back(mj_name2id(m, mjOBJ_GEOM, "fenders"), "fenders");
  mj->obstacles = static_cast<int>(obstacles.size());
  mj->first_obstacle = obstacles.empty() ? 0 : mj_name2id(m, mjOBJ_GEOM, "obstacle_0");
  // The start pose: the free joint's position and heading (a rotation about z).
  mjtNum* q = mj->d->qpos + mj->base_qpos;
  q[0] = start.x;
  q[1] = start.y;
  q[3] = std::cos(0.5 * start.yaw);
  q[4] = 0.0;
  q[5] = 0.0;
  q[6] = std::sin(0.5 * start.yaw);
  mj_forward(mj->m, mj->d);
  std::unique_ptr<PhysicsRobot> robot(new PhysicsRobot(config, std::move(mj), seed));
  robot->odom_pose_ = start;
  return robot;
}

PhysicsRobot::PhysicsRobot(const JackalConfig& config, std::unique_ptr<MuJoCo> mj, uint64_t seed)
    : config_(config), mj_(std::move(mj)), rng_(seed) {}

PhysicsRobot::~PhysicsRobot() = default;

double PhysicsRobot::t() const { return mj_->d->time; }

geometry::Pose2 PhysicsRobot::pose() const {
  const mjtNum* q = mj_->d->qpos + mj_->base_qpos;
  const double w = q[3], x = q[4], y = q[5], z = q[6];
  return {q[0], q[1], std::atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))};
}

robot::Twist PhysicsRobot::velocity() const {
  // A free joint's linear velocity is in the world frame, its angular velocity in the body's.
  const mjtNum* v = mj_->d->qvel + mj_->base_qvel;
  const double yaw = pose().yaw;
  return {v[0] * std::cos(yaw) + v[1] * std::sin(yaw), v[5]};
}

void PhysicsRobot::SetWheelSpeeds() {
  // jackal_control's diff_drive_controller: the track it computes with is the wheel separation
  // times the multiplier; both wheels of a side get that side's speed.
  const double track = config_.wheel_separation * config_.wheel_separation_multiplier;
  const double left = (drive_.v - 0.5 * track * drive_.w) / config_.wheel_radius;
  const double right = (drive_.v + 0.5 * track * drive_.w) / config_.wheel_radius;
  for (int i = 0; i < 4; ++i) mj_->d->ctrl[mj_->actuator[i]] = i % 2 == 0 ? left : right;
}

robot::Twist PhysicsRobot::encoder_velocity() const {
  const mjtNum* qvel = mj_->d->qvel;
  const double left = 0.5 * (qvel[mj_->wheel_dof[0]] + qvel[mj_->wheel_dof[2]]);
  const double right = 0.5 * (qvel[mj_->wheel_dof[1]] + qvel[mj_->wheel_dof[3]]);
  const double r = config_.wheel_radius;
  return {0.5 * r * (left + right), r * (right - left) / config_.wheel_separation};
}

void PhysicsRobot::IntegrateOdometry(double gyro_noise) {
  // The gyro: the chassis's yaw rate (body frame), with its bias and noise.
  const double gyro = mj_->d->qvel[mj_->base_qvel + 5] + config_.gyro_bias + gyro_noise;
  odom_velocity_ = {encoder_velocity().v, gyro};
  odom_pose_ = robot::Integrate(odom_pose_, odom_velocity_, config_.timestep);
}

std::vector<PhysicsContact> PhysicsRobot::Contacts() const {
  std::vector<PhysicsContact> out;
  const mjData* d = mj_->d;
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& c = d->contact[i];
    if (c.dist > 0.0) continue;  // within a margin only: not touching
    for (const auto& [geom, part] : mj_->parts) {
      const int other = c.geom1 == geom ? c.geom2 : c.geom2 == geom ? c.geom1 : -1;
      const int obstacle = other - mj_->first_obstacle;
      if (other >= 0 && obstacle >= 0 && obstacle < mj_->obstacles) {
        out.push_back({part, obstacle, d->time, pose()});
      }
    }
  }
  return out;
}

void PhysicsRobot::Step(const robot::Twist& command, double dt) {
  // Whole physics steps up to the target time, counted so that rounding never accumulates: a
  // run of 5 ms slices at a 2 ms step alternates 3 and 2 steps.
  target_t_ += dt;
  const int64_t target_steps = std::llround(target_t_ / config_.timestep);
  drive_ = config_.limits.Step(drive_, command, dt);
  SetWheelSpeeds();
  const double noise = config_.gyro_noise_std > 0.0 ? config_.gyro_noise_std * rng_.Normal() : 0.0;
  for (; steps_ < target_steps; ++steps_) {
    mj_step(mj_->m, mj_->d);
    IntegrateOdometry(noise);
    if (contact_.part.empty() && mj_->d->ncon > 0) {
      const std::vector<PhysicsContact> now = Contacts();
      if (!now.empty()) contact_ = now.front();
    }
  }
}

}  // namespace mirage::sim
