// Steinhardt bond-orientational order: the global Q_l over all bonds,
//   Q_l = sqrt(4 pi / (2l + 1) sum_m |<Y_lm(r_ij)>_bonds|^2),
// with bonds = pairs closer than a cutoff (the nearest-neighbour shell). Q6 tells a
// disordered packing (~0.02-0.05 for N = 2000) from FCC (0.5745) or HCP (0.4848).
#pragma once
#include <vector>

#include "box.hpp"
#include "vec.hpp"

namespace sj {

struct BondOrder {
  double q;    // the global Q_l
  long bonds;  // bonds averaged over
};

BondOrder global_bond_order(const Box& box, const Positions& pos, double cutoff, int l = 6);

// The per-particle (local) q_l of Steinhardt et al.: for each sphere, the same sum over
// its own bonds only, q_l(i) = sqrt(4 pi / (2l + 1) sum_m |<Y_lm>_{bonds of i}|^2); NaN
// for a sphere without bonds. Its average is larger than the global Q_l in a disordered
// packing (few bonds per sphere do not average out), so it is always labelled as local.
std::vector<double> local_bond_order(const Box& box, const Positions& pos, double cutoff, int l = 6);

}  // namespace sj
