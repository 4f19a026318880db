// The mean of a correlated time series (MC sweeps, MD cycles) with an honest error:
// an initial transient detected and dropped, and the error from a blocking analysis.
//
// Blocking (Flyvbjerg & Petersen, J. Chem. Phys. 91, 461 (1989)): averaging neighbouring
// pairs leaves the mean unchanged and halves the correlation time in samples; after enough
// halvings the block means are uncorrelated and their naive standard error is the true one.
// The level is chosen by Jonsson's test (Phys. Rev. E 98, 043304 (2018)): the first level
// k at which the normalised lag-1 autocovariances of all coarser levels,
// M_k = sum_{j >= k} n_j (gamma_j / s_j^2)^2, are consistent with white noise
// (below the 99 % quantile of chi^2 with one degree of freedom per level); the error is
// the largest of that level's and the next two's (the plateau's value: a slow component
// shows in the coarse levels first; without it a 0.45 fluid 500 sweeps from its lattice
// start claimed +- 0.055 on a pressure 0.27 above CS, the 16-block error was 0.083). When no level
// that has two coarser levels of at least kMinBlocks blocks above it passes, or a coarser
// level's error is still larger beyond its noise, the series is too short for its correlation time: `plateau` is false
// and the error is that of the coarsest level kept (a lower bound).
//
// Transient: a state just compressed relaxes over many samples, and including that
// relaxation biases the mean far beyond the error (issue 12: 8 errors at phi = 0.5). The
// start t0 is the first of 0, T/20, ..., T/2 at which the retained part passes a drift
// test in the manner of Geweke: the mean of its first fifth agrees with the mean of its
// last half within kHeadSigma = 2 combined (blocking) errors; once one passes, one more
// step T/20 is dropped as a margin (the test has little power against the tail end of a
// transient: without the margin a transient over 300 of 8000 samples passed at t0 = 400
// in 7 series of 12 and left biases of 1-4 errors). Choosing t0 as the one that
// minimises the error was tried and drops too little: with a transient decaying over 300
// of 8000 samples, 9 of 40 series ended more than 2 errors from the true mean (2 expected). If no t0 passes, T/2 is
// kept and the estimate is flagged as drifting (the run has not settled).
#pragma once
#include <vector>

namespace sj {

constexpr int kMinBlocks = 8;
constexpr double kHeadSigma = 2;

struct BlockingEstimate {
  double mean = 0;
  double error = 0;        // standard error of the mean at the chosen level
  double naive_error = 0;  // sqrt(var / n): right only for uncorrelated samples
  int level = 0;           // pairwise averagings applied (block length 2^level samples)
  long samples = 0;
  bool plateau = false;  // a level passed the white-noise test
  // Statistical inefficiency (error / naive error)^2: samples per independent sample.
  double inefficiency() const { return naive_error > 0 ? (error / naive_error) * (error / naive_error) : 1; }
};

BlockingEstimate blocking_estimate(const std::vector<double>& x);

struct SeriesEstimate {
  BlockingEstimate blocking;  // of the retained part
  long discarded = 0;         // initial samples dropped as transient
  double drift = 0;           // (mean of last half - first fifth) / combined error, retained part
  bool drifting = false;      // no start passed: |drift| >= kHeadSigma at t0 = T/2
};

// Transient detection + blocking. Needs at least 2 kMinBlocks samples for blocking;
// shorter series get the naive error with plateau = false.
SeriesEstimate equilibrated_estimate(const std::vector<double>& x);

}  // namespace sj
