#pragma once
// Vector types used throughout the engine.
#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products

namespace jamfarm {
using Vec3 = Eigen::Vector3d;
using Vec2 = Eigen::Vector2d;
}  // namespace jamfarm
