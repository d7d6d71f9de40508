#ifndef MIRAGE_CORE_SIM_PHYSICS_MODEL_H_
#define MIRAGE_CORE_SIM_PHYSICS_MODEL_H_

#include "core/sim/jackal_model.h"
#include "core/sim/robot_model.h"

namespace mirage::sim {

// The MuJoCo Jackal (PhysicsRobot) as a run's robot: EpisodeConfig::robot_model for the
// physics simulator. Its true pose scores the run and places the LiDAR; it reports its
// encoder-and-gyro odometry; a collision is any contact of its chassis, wheels (or fenders)
// with an obstacle. 'config' must be valid (JackalConfig::Validate): the model MuJoCo is then
// given is one it accepts, and a refusal is a defect, reported on stderr before aborting.
RobotModelFactory PhysicsModelFactory(const JackalConfig& config);

}  // namespace mirage::sim

#endif  // MIRAGE_CORE_SIM_PHYSICS_MODEL_H_
