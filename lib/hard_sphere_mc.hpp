// Metropolis Monte Carlo of hard spheres: single-sphere displacement moves (accepted
// unless they create an overlap), compression by box rescaling, and the equation of
// state from the contact value of g(r).
//
// Detailed balance: the moved sphere is chosen at random and the displacement is
// uniform in a cube, so proposals are symmetric. The step size is tuned towards a target
// acceptance only outside the production phase (adapting it during sampling would
// bias the averages).
#pragma once
#include <cstdint>
#include <memory>

#include "box.hpp"
#include "neighbors.hpp"
#include "particles.hpp"
#include "random.hpp"

namespace sj {

class HardSphereMC {
 public:
  HardSphereMC(const Box& box, Positions pos, std::vector<double> diameter, uint64_t seed);

  // One sweep = N attempted moves; returns the number accepted. The random stream of
  // sweep k is keyed by (seed, "mc-sweep", k), so runs are reproducible and resumable.
  long sweep(double max_step);
  // Scale lengths by s (< 1 compresses); throws InternalError if that creates overlaps.
  void rescale(double s);
  // Continue from another configuration (e.g. after event-driven compression), keeping
  // the seed and the sweep counter, so no random stream is reused.
  void replace_configuration(const Box& box, Positions pos);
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
// g(sigma+) extrapolated from a weighted quadratic least-squares fit to the near-contact
// shells. The fit is linear in the shell counts (weights from the total histogram), so
// each sample has its own contact value g_s and their mean is the fit to all samples:
// that series gets the transient detection and blocking error of time_series.hpp (MC
// samples one sweep apart are strongly correlated, and a freshly compressed state relaxes).
//
// Fit range: g(r) falls from its contact value over a width that shrinks as the pressure
// grows (about the mean free path, ~ 1 / (Z - 1)), so a fixed range biases the quadratic
// extrapolation at high density (-2.5 % at phi = 0.58 with 0.1 D, against the EDMD
// collision virial on the same state). contact_fit_range(phi) scales 0.1 D at phi = 0.45
// by (Z_CS(0.45) - 1) / (Z_CS(phi) - 1), within [0.02, 0.1] D.
double contact_fit_range(double phi);

class ContactValueEstimator {
 public:
  ContactValueEstimator(double max_gap = 0.1, int bins = 20) : max_gap_(max_gap), bins_(bins) {}
  void add_sample(const HardSphereMC& mc);
  struct Estimate {
    double g_contact, g_error, pressure, pressure_error;
    long samples, discarded;  // all samples, and those dropped as the initial transient
    double naive_error;       // of the pressure, as if samples were independent
    double inefficiency;      // samples per independent sample (blocking)
    int block_level;
    bool plateau;   // the blocking analysis found uncorrelated blocks
    double drift;   // last half minus first fifth of the retained samples, in errors
    bool drifting;  // no start passed the drift test: not settled
  };
  // Needs at least one sample (errors NaN below 2 kMinBlocks samples).
  Estimate estimate() const;
  // The per-sample contact values (the series the error is computed from).
  std::vector<double> contact_series() const;

 private:
  double max_gap_;
  int bins_;
  std::vector<std::vector<double>> per_sample_;
  double n_ = 0, rho_ = 0, phi_ = 0, sigma3_ = 1;
};

}  // namespace sj
