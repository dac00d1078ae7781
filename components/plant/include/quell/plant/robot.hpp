// The robot's model (components/robot), as the simulator's room names it: the model it
// integrates, and the state, vectors and parameters it is written in.
#pragma once

#include "quell/robot/model.hpp"

namespace quell::plant {

using robot::Kinematics;
using robot::Matrix3;
using robot::RobotModel;
using robot::RobotParams;
using robot::State;
using robot::Stiffness;
using robot::Vector3;

}  // namespace quell::plant
