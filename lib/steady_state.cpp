#include "steady_state.hpp"

#include <cmath>

#include "errors.hpp"

namespace sj {

Estimate block_estimate(const std::vector<double>& samples, int blocks) {
  const size_t n = samples.size();
  if (n < (size_t)blocks || blocks < 2) return estimate(samples);
  std::vector<double> means((size_t)blocks, 0.0);
  for (int b = 0; b < blocks; ++b) {
    const size_t lo = n * (size_t)b / (size_t)blocks, hi = n * (size_t)(b + 1) / (size_t)blocks;
    for (size_t k = lo; k < hi; ++k) means[(size_t)b] += samples[k];
    means[(size_t)b] /= (double)(hi - lo);
  }
  Estimate e = estimate(means);
  e.samples = (long)n;
  return e;
}

bool windows_agree(const SteadyWindow& a, const SteadyWindow& b, double sigmas) {
  for (size_t q = 0; q < a.values.size(); ++q) {
    const Estimate &x = a.values[q], &y = b.values[q];
    // The noise of the steady state is the smaller of the two errors: a window that still
    // holds a transient has a large block spread, and using it would let a relaxing
    // window "agree" with anything.
    const double err = std::sqrt(2.0) * std::min(x.error, y.error);
    const double floor = 1e-12 * std::max(1.0, std::max(std::abs(x.mean), std::abs(y.mean)));
    if (!(std::abs(x.mean - y.mean) <= sigmas * err + floor)) return false;
  }
  return true;
}

SteadyStateDetector::SteadyStateDetector(SteadyRule rule, std::vector<std::string> names, double start_strain)
    : rule_(rule), names_(std::move(names)), window_start_(start_strain), samples_(names_.size()) {
  if (!(rule_.window > 0) || rule_.blocks < 2 || rule_.passes < 1 || !(rule_.sigmas > 0))
    throw UsageError("steady-state rule needs a positive window, >= 2 blocks, >= 1 pass, sigmas > 0");
}

void SteadyStateDetector::add(double strain, const std::vector<double>& values) {
  for (size_t q = 0; q < values.size(); ++q) samples_[q].push_back(values[q]);
  // Relative guard so that a window of exactly 0.25 / 5e-5 steps closes on its last step.
  if (strain - window_start_ >= rule_.window * (1 - 1e-9)) close_window(strain);
}

void SteadyStateDetector::close_window(double end) {
  SteadyWindow w;
  w.start = window_start_, w.end = end;
  for (auto& s : samples_) {
    w.values.push_back(block_estimate(s, rule_.blocks));
    s.clear();
  }
  windows_.push_back(w);
  window_start_ = end;
  if (windows_.size() < 2) return;
  if (windows_agree(windows_[windows_.size() - 2], windows_.back(), rule_.sigmas)) {
    ++agreeing_;
  } else {
    agreeing_ = 0;
  }
  if (!reached_ && agreeing_ >= rule_.passes) {
    reached_ = true;
    since_ = windows_[windows_.size() - 1 - (size_t)agreeing_].start;
  }
}

}  // namespace sj
