// Anderson acceleration of a fixed-point iteration z <- T(z) (lib/force_witness's
// Douglas-Rachford rounds): the next iterate from a least-squares combination of the last few.
#pragma once
#include <Eigen/Dense>
#include <vector>

namespace sj {

// Anderson acceleration (type II) of a fixed-point iteration z <- z + g(z), here the
// Douglas-Rachford map (g: the round's step P_K(2 y - z) - y): from the last `memory` differences
// of z and g, the combination of past iterates whose linearised residual is least,
//   gamma = argmin |g_k - dG gamma|,  z_{k+1} = z_k + g_k - (dZ + dG) gamma
// (Walker and Ni 2011; on Douglas-Rachford and ADMM: Fu, Zhang and Boyd 2020, and SCS 2+).
// Safeguarded as there: for a firmly non-expansive map (Douglas-Rachford's) the plain step's |g|
// never rises; an evaluation whose |g| exceeds that of the last accepted iterate rejects the
// extrapolation, and the next iterate is the plain step from that accepted one instead (one
// evaluation lost), the memory cleared. The caller judges every iterate as it would the plain
// ones (lib/force_witness: the balanced y = P_S'(z) in the cones), so acceleration changes the
// path, not what is accepted.
class AndersonAcceleration {
 public:
  using Vector = Eigen::VectorXd;
  explicit AndersonAcceleration(int memory_steps) : memory(memory_steps) {}
  const int memory;  // 0: plain steps, z += g
  // z: the iterate just evaluated, g = T(z) - z its step; z becomes the next iterate to evaluate.
  // `rejected` counts the extrapolations rejected.
  void next(Vector& z, const Vector& g, int& rejected) {
    if (memory <= 0) {
      z += g;
      return;
    }
    const double norm = g.norm();
    if (trial_ && norm > accepted_norm_) {  // the extrapolation made things worse
      ++rejected;
      z = fallback_;
      dz_.clear(), dg_.clear(), has_last_ = trial_ = false;
      return;
    }
    if (has_last_) {
      if ((int)dz_.size() == memory) dz_.erase(dz_.begin()), dg_.erase(dg_.begin());
      dz_.push_back(z - last_z_), dg_.push_back(g - last_g_);
    }
    last_z_ = z, last_g_ = g, has_last_ = true, accepted_norm_ = norm;
    fallback_ = z + g;
    trial_ = !dz_.empty();
    if (!trial_) {
      z = fallback_;
      return;
    }
    const int m = (int)dg_.size();
    Eigen::MatrixXd gram(m, m);
    Eigen::VectorXd rhs(m);
    for (int i = 0; i < m; ++i) {
      rhs[i] = dg_[(size_t)i].dot(g);
      for (int j = 0; j <= i; ++j) gram(i, j) = gram(j, i) = dg_[(size_t)i].dot(dg_[(size_t)j]);
    }
    // A small ridge keeps the least squares defined where differences are (nearly) parallel
    // (an infeasible problem's steps tend to one gap vector).
    gram.diagonal().array() += 1e-10 * gram.diagonal().maxCoeff() + 1e-300;
    const Eigen::VectorXd gamma = gram.ldlt().solve(rhs);
    if (!gamma.allFinite()) {
      z = fallback_, trial_ = false;
      return;
    }
    z = fallback_;
    for (int i = 0; i < m; ++i) z -= gamma[i] * (dz_[(size_t)i] + dg_[(size_t)i]);
  }

 private:
  std::vector<Vector> dz_, dg_;
  Vector last_z_, last_g_, fallback_;
  bool has_last_ = false, trial_ = false;
  double accepted_norm_ = 0;
};

}  // namespace sj
