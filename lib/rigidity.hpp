// Is a hard-sphere packing jammed? The rigidity test of issue 16: grow every diameter by
// 1 + eps, let the spheres push each other apart under the paper's harmonic pair law
// (CG to |F|_2 <= ftol), and look at what pressure is left. A rigid (jammed) packing
// cannot get rid of the overlaps it was given: its pressure stays finite, of order eps
// (P ~ eps in units of the spring constant over sigma^3). A packing that only looks
// jammed to the hard-sphere dynamics (kinetic arrest: the collision rate diverged at a
// finite compression rate, yet a collective motion exists) relaxes to no overlap at all,
// and its pressure falls to exactly zero (the harmonic law has no force beyond contact).
//
// Verdict: "jammed" when the relaxed pressure is above kRigidPressure * eps, "unjammed"
// when it is below (in practice exactly 0 or at the minimiser's residual), "undecided"
// when the minimiser did not converge. eps must be larger than the packing's gaps (1e-12
// at P = 1e12) and small against the distance to other minima; the result says which eps
// it used, and the verdict at a few eps is in bench/RESULTS.md.
#pragma once
#include <string>
#include <vector>

#include "box.hpp"
#include "vec.hpp"

namespace sj {

constexpr double kRigidPressure = 1e-3;

struct RigidityOptions {
  double eps = 1e-4;    // relative growth of the diameters
  double ftol = 1e-13;  // |F|_2 at which the minimiser stops (far below eps-scale forces)
  long max_iterations = 200000;
};

struct RigidityResult {
  double eps = 0;
  double pressure = 0;  // P of the relaxed grown packing (eps = spring constant 1)
  double energy_per_sphere = 0;
  double residual = 0;  // |F|_2 at the end
  long iterations = 0, evaluations = 0;
  long force_bearing = 0;      // overlapping pairs left (contacts that carry force)
  double z_force_bearing = 0;  // 2 force_bearing / (spheres with at least one such contact)
  bool converged = false;
  std::string verdict;  // "jammed", "unjammed" or "undecided"
  double wall_s = 0;
};

RigidityResult rigidity_test(const Box& box, const Positions& position, const std::vector<double>& diameter,
                             const RigidityOptions& options = {});

}  // namespace sj
