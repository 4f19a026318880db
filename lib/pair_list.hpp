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
#include <vector>

#include "box.hpp"
#include "vec.hpp"

namespace sj {

// The largest squared displacement |x_i - ref_i|^2 of n spheres (3 numbers each): what a
// Verlet list's skin is checked against (here and in lib/dem).
double max_displacement2(const double* x, const double* ref, size_t n);

// Pairs whose image is the one in the same cell (most of them) need no offset: keeping
// them apart makes the list 8 bytes a pair instead of 40, which keeps the force loop's
// working set in cache.
struct InnerPair {
  int i, j;  // d = x_j - x_i
};
struct OuterPair {
  // Offset first and padded to four doubles: the force loop loads it as one vector.
  double ox, oy, oz, zero;  // lattice offset: d = x_j - x_i + (ox, oy, oz); zero = 0
  int i, j;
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

  const std::vector<InnerPair>& inner() const { return inner_; }
  const std::vector<OuterPair>& outer() const { return outer_; }
  size_t size() const { return inner_.size() + outer_.size(); }
  // f(i, j, ox, oy, oz) for every listed pair: inner pairs first, then outer, each in
  // (i, j, shift) order.
  template <class F>
  void for_each(F&& f) const {
    for (const InnerPair& p : inner_) f(p.i, p.j, 0.0, 0.0, 0.0);
    for (const OuterPair& p : outer_) f(p.i, p.j, p.ox, p.oy, p.oz);
  }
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
  std::vector<InnerPair> inner_;
  std::vector<OuterPair> outer_;
  std::vector<Shift> shifts_;  // of the outer pairs
  std::vector<double> ref_;    // positions at the build, moved along by affine steps
  double strain_since_build_ = 0;
};

}  // namespace sj
