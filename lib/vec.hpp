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

// Positions (or forces, velocities) read as 3N flat doubles, x0 y0 z0 x1 ...: what the force
// loops, the minimisers and the integrator take. Eigen's fixed-size Vector3d is three doubles
// with no padding, so the vector's storage is that array.
static_assert(sizeof(Vec3) == 3 * sizeof(double) && alignof(Vec3) == alignof(double),
              "Vec3 must be three unpadded doubles to be read as a flat array");
inline double* flat(Positions& x) { return x.empty() ? nullptr : x[0].data(); }
inline const double* flat(const Positions& x) { return x.empty() ? nullptr : x[0].data(); }
}  // namespace sj
