// Radial distribution function g(r) of monodisperse spheres, accumulated over frames and
// files, then reduced to means with standard errors (freud's RDF shape: accumulate, reduce).
//
// Distances are in units of the sphere diameter sigma of each frame, so files with
// different sigma average consistently. Two binnings:
//   - linear bins of width dr over [0, r_max), the whole structure (split second peak
//     near sqrt(3) and 2 resolved with dr <= 0.02);
//   - optional logarithmic bins in x = r/sigma - 1 from log_min to log_max (default
//     1e-8 .. 1e-1), where jammed packings show g ~ x^(-0.4..0.5).
// Pairs at contact, -contact_window < x <= 0, belong to no bin: they are counted
// separately (a hard-sphere packing has many, at x ~ -1e-12 from rounding or ~ -1e-9 from
// the protocol), and the cumulative neighbour number Z(r) counts them as sitting at
// r = sigma. Deeper overlaps (x <= -contact_window: soft spheres, or an ideal gas) go into
// the linear bins at their distance and are also counted. Pairs with 0 < x < log_min are
// counted separately too, and enter Z(r) at every log edge.
//
// Errors: one "sample" is one file (the mean over its frames) or one frame, as the caller
// chooses by calling end_sample(); each reported error is the standard error of the mean
// over samples (NaN with a single sample). Per-sample vectors are kept, so derived values
// (contact value, Z(r)) get their errors from the same samples.
#pragma once
#include <string>
#include <utility>
#include <vector>

#include "box.hpp"
#include "vec.hpp"

namespace sj {

struct RdfRequest {
  double r_max = 3.0;  // in units of sigma
  double dr = 0.01;    // linear bin width, units of sigma
  bool log_bins = false;
  double log_min = 1e-8, log_max = 1e-1;  // range of x = r/sigma - 1
  long per_decade = 10;
  double contact_window = 1e-6;  // x in (-window, 0] is "at contact"
};
// More bins than this are refused (UsageError naming the options) before any allocation.
constexpr double kMaxRdfBins = 1e7;

struct MeanError {
  std::vector<double> mean, error;
};

struct RdfResult {
  long samples = 0, frames = 0;
  // Linear bins: edges r_lo[k] = k dr, r_hi = (k+1) dr.
  std::vector<double> lin_lo, lin_hi;
  MeanError g_lin, z_lin;  // z at the upper edge of each bin
  // Log bins in x = r/sigma - 1 (empty unless requested).
  std::vector<double> log_lo, log_hi;
  MeanError g_log, z_log;
  std::vector<double> log_pairs;  // pairs counted in each log bin, over all frames (Poisson errors)
  // Per-particle numbers of pairs at contact (-window < x <= 0), overlapping deeper
  // (x <= -window, also in the linear bins), and with 0 < x < log_min.
  double z_contact = 0, z_contact_error = 0, z_overlap = 0, z_overlap_error = 0;
  double z_below_log = 0, z_below_log_error = 0;
  double min_ratio = 0;  // smallest r/sigma seen (below 1 means overlaps); r_max if no pair
};

class RdfAccumulator {
 public:
  explicit RdfAccumulator(const RdfRequest& request);
  // Adds one frame to the current sample. Throws DataError when sigma is not positive.
  void add_frame(const Box& box, const Positions& pos, double sigma);
  // Closes the current sample (no-op when it holds no frame).
  void end_sample();
  RdfResult result() const;
  const RdfRequest& request() const { return req_; }

  // Contact value g(sigma+) and its error: a least-squares quadratic in r through the
  // linear bins in [1, 1 + width], evaluated at r = sigma, for each sample. Throws
  // UsageError when fewer than 3 bins fall in that window.
  std::pair<double, double> contact_value(double width = 0.1) const;

 private:
  struct Sample {
    std::vector<double> g_lin, z_lin, g_log, z_log;
    double z_contact = 0, z_overlap = 0, z_below_log = 0;
  };
  RdfRequest req_;
  int n_lin_ = 0, n_log_ = 0;
  Sample current_;
  int current_frames_ = 0;
  long frames_ = 0;
  double min_ratio_;
  std::vector<double> log_pairs_;
  std::vector<Sample> samples_;
};

// Least-squares power law y = a x^b through points with y > 0, weighted by (y / yerr)^2
// in log space (unit weights where yerr is missing or not positive).
struct PowerLaw {
  double prefactor = 0, exponent = 0, exponent_error = 0;
  int points = 0;
  double at(double x) const;
};
PowerLaw fit_power_law(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& yerr,
                       double x_lo, double x_hi);

// The paper's contact tolerance (SI, "Evaluation of the contact number"): fit the
// near-contact power law over [fit_lo, fit_hi] of the log bins, then walk down in x and
// stop at the first of two consecutive bins whose g exceeds the fit by more than
// `sigmas` standard errors (and 20 %); tol is the upper edge of that bin.
struct ToleranceEstimate {
  bool found = false;
  double tol = 0;  // in units of sigma
  PowerLaw fit;
  double fit_lo = 0, fit_hi = 0;
  std::string method;
};
ToleranceEstimate find_contact_tolerance(const RdfResult& r, double fit_lo = 1e-4, double fit_hi = 1e-2,
                                         double sigmas = 3);

}  // namespace sj
