// Small fixed-size linear algebra, in float64 throughout: near-contact structure lives
// at r/sigma - 1 ~ 1e-7, so positions are never stored in single precision.
#pragma once
#include <Eigen/Dense>
#include <vector>

namespace sj {
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Int3 = Eigen::Vector3i;
using Positions = std::vector<Vec3>;
}  // namespace sj
