#include "pair_list.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "errors.hpp"
#include "neighbors.hpp"
#include "simd.hpp"

namespace sj {

void PairList::build(const Box& box, const Positions& x) {
  std::vector<PairImage> found = neighbor_pairs(box, x, rc_ + skin_);
  for (const PairImage& p : found)
    if (std::abs(p.shift[0]) > 127 || std::abs(p.shift[1]) > 127 || std::abs(p.shift[2]) > 127)
      throw InternalError("pair image shift beyond 127 box lengths");
  std::sort(found.begin(), found.end(), [](const PairImage& a, const PairImage& b) {
    if (a.i != b.i) return a.i < b.i;
    if (a.j != b.j) return a.j < b.j;
    return std::lexicographical_compare(a.shift.data(), a.shift.data() + 3, b.shift.data(), b.shift.data() + 3);
  });
  box_ = box;
  inner_.clear(), outer_.clear(), shifts_.clear();
  for (const PairImage& p : found) {
    if (p.shift == Int3::Zero()) {
      inner_.push_back({p.i, p.j});
    } else {
      const Vec3 o = box.image(p.shift);
      outer_.push_back({o[0], o[1], o[2], 0.0, p.i, p.j});
      shifts_.push_back({(int8_t)p.shift[0], (int8_t)p.shift[1], (int8_t)p.shift[2]});
    }
  }
  ref_.resize(3 * x.size());
  for (size_t i = 0; i < x.size(); ++i)
    for (int a = 0; a < 3; ++a) ref_[3 * i + (size_t)a] = x[i][a];
  strain_since_build_ = 0;
  ++builds_;
}

bool PairList::shear(const Box& box, double dgamma) {
  // Same lattice basis unless the tilt was reduced (flip) or the shape changed.
  if (box.lx() != box_.lx() || box.ly() != box_.ly() || box.lz() != box_.lz() || box.xy() != box_.xy() ||
      box.yz() != box_.yz() || std::abs(box.xz() - box_.xz() - dgamma * box.lz()) > 0.25 * box.lx())
    return false;
  box_ = box;
  for (size_t k = 0; k < outer_.size(); ++k) {
    const Shift& s = shifts_[k];
    const Vec3 o = box.image(Int3(s.x, s.y, s.z));
    outer_[k].ox = o[0], outer_[k].oy = o[1], outer_[k].oz = o[2];
  }
  for (size_t i = 0; i < ref_.size(); i += 3) ref_[i] += dgamma * ref_[i + 2];
  strain_since_build_ += std::abs(dgamma);
  return true;
}

// Vector lanes (max is exact in any order).
SJ_VECTOR_CLONES double max_displacement2(const double* x, const double* ref, size_t n) {
  double umax2 = 0;
#pragma omp simd reduction(max : umax2)
  for (size_t i = 0; i < n; ++i) {
    const double dx = x[3 * i] - ref[3 * i], dy = x[3 * i + 1] - ref[3 * i + 1], dz = x[3 * i + 2] - ref[3 * i + 2];
    umax2 = std::max(umax2, dx * dx + dy * dy + dz * dz);
  }
  return umax2;
}

bool PairList::needs_rebuild(const double* x) const {
  // A pair outside rc + skin at the build comes within rc only after its two spheres
  // moved non-affinely by skin in total, or the shear since the build changed its
  // separation (at most strain * (rc + skin), from d_x += dgamma d_z).
  const double budget = skin_ - strain_since_build_ * (rc_ + skin_);
  if (budget <= 0) return true;
  return 4 * max_displacement2(x, ref_.data(), ref_.size() / 3) >= budget * budget;
}

}  // namespace sj
