// Energy of soft repulsive spheres: the harmonic pair law of the paper,
//   v(r) = (eps / 2) (1 - r / sigma_ij)^2   for r < sigma_ij = (d_i + d_j) / 2,
// summed over a PairList. The force loop is written once here; the pair law is the small
// evaluator HarmonicLaw (after HOOMD's Evaluator* types), so a different law is a
// different evaluator, not an `if` in the loop.
//
// Stress convention. W = sum over pairs of (v'(r) / r) d d^T with d = r_j - r_i (+ image).
// Under the affine shear d_x += dgamma d_z, dU/dgamma = W_xz, so the shear stress
//   sigma_xz = W_xz / V = (1/V) dU/dgamma
// is positive when shearing costs energy (positive in steady shear), and the pressure is
//   P = -tr(W) / (3V)   (athermal: no kinetic part; positive for compressed repulsion).
// LAMMPS's pressure tensor has the opposite sign of W: sigma_xz = -pxz (LAMMPS).
#pragma once
#include <array>
#include <memory>
#include <vector>

#include "box.hpp"
#include "minimize.hpp"
#include "pair_list.hpp"
#include "parallel.hpp"

namespace sj {

// The pair law, the one place it is written: every loop over pairs (the vector batch of the
// force evaluation, measure(), contacts(), the preconditioner, the curvature along a
// direction) calls these, so the law's arithmetic, and its bits, are the same everywhere.
// With ov = 1 - r / sigma (computed as 1 - r * inv_sigma) for r < sigma:
struct HarmonicLaw {
  double eps = 1;
  static double overlap(double r, double inv_sigma) { return 1 - r * inv_sigma; }
  double energy(double ov) const { return 0.5 * eps * ov * ov; }                    // v(r)
  double force(double ov, double inv_sigma) const { return eps * ov * inv_sigma; }  // |v'(r)|
  // -v'(r) / r: the force on j is this times d = x_j - x_i
  double stiffness(double ov, double inv_sigma, double r) const { return eps * ov * inv_sigma / r; }
  double curvature(double inv_sigma) const { return eps * inv_sigma * inv_sigma; }  // v''(r)
  // For r2 < sigma^2: adds the pair energy; returns stiffness().
  double evaluate(double r2, double inv_sigma, double& u) const {
    const double r = std::sqrt(r2), ov = overlap(r, inv_sigma);
    u += energy(ov);
    return stiffness(ov, inv_sigma, r);
  }
};

// Everything measured on one configuration in one pass.
struct Measures {
  double energy = 0;           // U, total
  double pressure = 0;         // -tr(W) / 3V
  Mat3 stress = Mat3::Zero();  // W / V; shear stress is stress(0, 2)
  long overlapping = 0;        // pairs with r < sigma_ij (force-bearing contacts)
  long geometric = 0;          // pairs with r < sigma_ij + tol (the paper's contact neighbours)
  double max_overlap = 0;      // largest (sigma_ij - r) / sigma_ij
  double force_scale = 0;      // sqrt(sum of squared pair forces): sets the round-off floor
};

class HarmonicSpheres : public Objective {
 public:
  // `reach` is how far beyond contact pairs must be listed (>= every contact tol asked
  // for); `skin` is the Verlet skin beyond that.
  HarmonicSpheres(const Box& box, const Positions& x, std::vector<double> diameter, double eps, double reach,
                  double skin);

  size_t size() const override { return 3 * n_; }
  double energy_forces(const double* x, double* f) override;
  // Energy, pressure, stress and contact counts at x; tol is the geometric contact
  // tolerance (<= reach).
  Measures measure(const double* x, double tol);

  // Force-bearing contacts (r < sigma_ij) at x: index pairs, centre distance and the
  // magnitude of the normal force |v'(r)|.
  struct ContactList {
    std::vector<std::array<int, 2>> pairs;
    std::vector<double> distance, force;
  };
  ContactList contacts(const double* x);

  // PCG's preconditioner: per-sphere 3x3 blocks of the contact stiffness at x,
  //   P_i = sum over contacts j of v''(r) n n^T + shift I,   n = (r_j - r_i) / r,
  // (the diagonal blocks of the Hessian without the small prestress terms v'/r (1 - n n^T),
  // which would make them indefinite); shift = preconditioner_shift x eps / sigma_mean^2
  // keeps spheres with fewer than three contacts (and rattlers) invertible.
  bool build_preconditioner(const double* x) override;
  // PCG's Newton trial step: d^T H(x) d summed over the contacts found by the last
  // energy_forces call (no pass over the pair list), exact when that call was at x.
  bool curvature(const double* x, const double* d, double& c) const override;
  void apply_preconditioner(const double* f, double* z) const override;
  double preconditioner_shift = 1;

  // Affine simple shear of box and positions: x += (gamma - gamma_old) z, tilt follows.
  // On a box flip the positions are wrapped into the primary cell and the list rebuilt.
  void shear_to(double gamma, Positions& x);
  // Split force evaluations over this many threads (1: no pool). Results are identical for
  // a given thread count, and differ in the last bits between thread counts.
  void set_threads(int threads);
  // Forget the list (rebuilt on the next evaluation).
  void invalidate() { stale_ = true; }
  // Scale every diameter (the contact-definition compression): the list is rebuilt.
  void scale_diameters(double factor);

  const Box& box() const { return box_; }
  const std::vector<double>& diameter() const { return diameter_; }
  long evaluations() const { return evaluations_; }
  long list_builds() const { return list_.builds(); }
  size_t listed_pairs() const { return list_.size(); }
  double eps() const { return law_.eps; }

 private:
  void ensure_list(const double* x);
  struct Scratch;
  template <bool kMono>
  double force_loop(const double* x, double* f);
  template <bool kMono>
  double force_chunk(const double* x, double* f, size_t inner_begin, size_t inner_end, size_t outer_begin,
                     size_t outer_end, Scratch& sc) const;

  size_t n_;
  Box box_;
  std::vector<double> diameter_;
  HarmonicLaw law_;
  double reach_, max_diameter_;
  bool mono_;
  PairList list_;
  bool stale_ = true;
  long evaluations_ = 0;
  struct Scratch {                                  // per thread
    std::vector<int> touching;                      // indices of the overlapping pairs
    std::vector<double> sigma, stiffness, overlap;  // theirs, from the batched contact law
    std::vector<double> listed_r2;                  // r^2 of every listed pair: the inner ones, then the outer ones
    size_t touching_inner = 0, touching_all = 0;    // how many inner pairs, and all, of the last call
    std::vector<double> force;                      // partial forces (threads > 0)
    double energy = 0;
  };
  std::vector<Scratch> scratch_;
  std::vector<double> padded_;        // positions, four doubles per sphere (x, y, z, 0)
  std::vector<Mat3> inverse_blocks_;  // P_i^{-1} of the preconditioner
  std::unique_ptr<WorkerPool> pool_;
};

}  // namespace sj
