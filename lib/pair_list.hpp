// A flat list of pair images for force loops: (i, j, lattice offset) for every pair
// within rc + skin, with the Verlet rule that says when it must be rebuilt.
//
// Built for athermal quasistatic shear, where the box changes by one affine step and
// then stays fixed for hundreds of force evaluations:
//  - the lattice offset H n of each pair is precomputed for the current box, so the
//    force loop is d = x_j - x_i + offset, no matrix products;
//  - an affine shear step moves the reference positions with the particles, so it does
//    not count as displacement; only non-affine motion and the accumulated strain since
//    the build use up the skin;
//  - pairs are sorted by (i, j, shift), so the order of the force sum, and therefore
//    every bit of the result, does not depend on when the list was last rebuilt (this
//    is what makes a resumed run identical to an uninterrupted one).
#pragma once
#include "box.hpp"
#include "vec.hpp"

#include <vector>

namespace sj {

struct ListedPair {
  int i, j;
  double ox, oy, oz;  // lattice offset: d = x_j - x_i + (ox, oy, oz)
};

class PairList {
 public:
  PairList(double rc, double skin) : rc_(rc), skin_(skin) {}
  void build(const Box& box, const Positions& x);
  // The box was sheared affinely (x += dgamma z for every particle and the tilt followed).
  // Refreshes the offsets for the new box and moves the reference positions along.
  // Returns false when the image basis changed (a box flip): the list must be rebuilt.
  bool shear(const Box& box, double dgamma);
  // True when some pair may have come within rc that is not listed.
  bool needs_rebuild(const double* x) const;

  const std::vector<ListedPair>& pairs() const { return pairs_; }
  double cutoff() const { return rc_; }
  double skin() const { return skin_; }
  long builds() const { return builds_; }

 private:
  struct Shift {
    int8_t x, y, z;
  };
  double rc_, skin_;
  long builds_ = 0;
  Box box_;
  std::vector<ListedPair> pairs_;
  std::vector<Shift> shifts_;
  std::vector<double> ref_;  // positions at the build, moved along by affine steps
  double strain_since_build_ = 0;
};

}  // namespace sj
