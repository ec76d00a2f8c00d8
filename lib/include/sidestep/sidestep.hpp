// Umbrella header: everything a user of sidestep needs.
#pragma once

#include "sidestep/baseline.hpp"
#include "sidestep/bump.hpp"
#include "sidestep/certificate.hpp"
#include "sidestep/ellipsoid_distance.hpp"
#include "sidestep/instantiations.hpp"
#include "sidestep/inverse_kinematics.hpp"
#include "sidestep/kinematics.hpp"
#include "sidestep/obstacles.hpp"
#include "sidestep/planner.hpp"
#include "sidestep/platform.hpp"
#include "sidestep/presets.hpp"
#include "sidestep/profile.hpp"
#include "sidestep/robot.hpp"
#include "sidestep/status.hpp"
#include "sidestep/trajectory.hpp"
#include "sidestep/types.hpp"
