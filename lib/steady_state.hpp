// When has a sheared system reached its steady state?
//
// The rule (documented in docs/tools/aqs-shear.md and tested): the strain axis is cut into consecutive
// windows of `window` strain. For each closed window, the mean of each monitored
// quantity (contact number and shear stress) and its standard error are computed from
// `blocks` block averages (blocks absorb the correlation along the strain). Two
// neighbouring windows agree when, for every quantity,
//   |mean_k - mean_{k-1}| <= sigmas * sqrt(2) * min(err_k, err_{k-1})  (+ a 1e-12 floor),
// the smaller error standing for the steady-state noise (a window with a transient in it
// has a large block spread, which must not make it agree with its neighbour).
// The steady state is reached when `passes` consecutive comparisons agree; it is said to
// start at the beginning of the first window of that run of agreements. A relaxation
// still in progress shows as a systematic difference between windows and fails the test;
// a quantity that is exactly constant (no contacts at phi = 0.26) passes at once.
#pragma once
#include <string>
#include <vector>

#include "stats.hpp"

namespace sj {

struct SteadyRule {
  double window = 0.25;  // strain per window
  int blocks = 10;
  double sigmas = 3;
  int passes = 2;
};

struct SteadyWindow {
  double start = 0, end = 0;
  std::vector<Estimate> values;  // one per monitored quantity
};

class SteadyStateDetector {
 public:
  SteadyStateDetector(SteadyRule rule, std::vector<std::string> names, double start_strain);
  // One sample per strain step; values in the order of `names`.
  void add(double strain, const std::vector<double>& values);
  bool reached() const { return reached_; }
  double since() const { return since_; }  // strain where the steady state began
  const std::vector<SteadyWindow>& windows() const { return windows_; }
  const std::vector<std::string>& names() const { return names_; }
  const SteadyRule& rule() const { return rule_; }

 private:
  void close_window(double end);
  SteadyRule rule_;
  std::vector<std::string> names_;
  double window_start_;
  std::vector<std::vector<double>> samples_;  // per quantity, current window
  std::vector<SteadyWindow> windows_;
  int agreeing_ = 0;
  bool reached_ = false;
  double since_ = 0;
};

// Two windows agree under the rule.
bool windows_agree(const SteadyWindow& a, const SteadyWindow& b, double sigmas);
// Mean and standard error from `blocks` consecutive block averages.
Estimate block_estimate(const std::vector<double>& samples, int blocks);

}  // namespace sj
