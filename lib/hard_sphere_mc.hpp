// Metropolis Monte Carlo of hard spheres: single-sphere displacement moves (accepted
// unless they create an overlap), compression by box rescaling, and the equation of
// state from the contact value of g(r).
//
// Detailed balance: the moved sphere is chosen at random and the displacement is
// uniform in a cube, so proposals are symmetric. The step size is tuned towards a target
// acceptance only outside the production phase (adapting it during sampling would
// bias the averages).
#pragma once
#include "box.hpp"
#include "neighbors.hpp"
#include "particles.hpp"
#include "random.hpp"

#include <cstdint>
#include <memory>

namespace sj {

class HardSphereMC {
 public:
  HardSphereMC(const Box& box, Positions pos, std::vector<double> diameter, uint64_t seed);

  // One sweep = N attempted moves; returns the number accepted. The random stream of
  // sweep k is keyed by (seed, "mc-sweep", k), so runs are reproducible and resumable.
  long sweep(double max_step);
  // Scale lengths by s (< 1 compresses); throws InternalError if that creates overlaps.
  void rescale(double s);
  // Smallest r_ij / ((d_i + d_j) / 2) (>= 1 for a valid state).
  double min_contact_ratio() const;

  const Box& box() const { return box_; }
  const Positions& positions() const { return pos_; }
  const std::vector<double>& diameters() const { return diam_; }
  double packing_fraction() const;
  int64_t sweeps_done() const { return sweeps_; }

  // Pair counts in shells r / sigma_ij in [1, 1 + max_gap) with `bins` bins, added to
  // `counts` (for the contact value).
  void count_near_contact(std::vector<double>& counts, double max_gap) const;

 private:
  void rebuild_grid();
  Box box_;
  Positions pos_;
  std::vector<double> diam_;
  double dmax_;
  uint64_t seed_;
  int64_t sweeps_ = 0;
  std::unique_ptr<CellGrid> grid_;
  double grid_margin_ = 0.1;  // grid cutoff dmax (1 + margin): serves moves and contact counts
};

// Reduced pressure P / (rho kT) = 1 + 4 phi g(sigma+) for monodisperse spheres, with
// g(sigma+) extrapolated from a quadratic least-squares fit to the near-contact shells.
// Accumulates per-sample histograms into blocks; the error is the standard error of the
// block estimates.
class ContactValueEstimator {
 public:
  ContactValueEstimator(double max_gap = 0.1, int bins = 20, int blocks = 16)
      : max_gap_(max_gap), bins_(bins), blocks_(blocks) {}
  void add_sample(const HardSphereMC& mc);
  struct Estimate {
    double g_contact, g_error, pressure, pressure_error;
    long samples;
    int blocks;
  };
  // Needs at least 2 samples per block used; blocks = min(blocks, samples / 2).
  Estimate estimate() const;

 private:
  double g_contact_of(const std::vector<double>& counts, long samples) const;
  double max_gap_;
  int bins_, blocks_;
  std::vector<std::vector<double>> per_sample_;  // kept per sample, then blocked
  double n_ = 0, rho_ = 0, phi_ = 0, sigma3_ = 1;
};

}  // namespace sj
