// Means with standard errors over independent samples (files or frames), the one
// reduction every analysis tool reports, and number formatting for CSV/JSON output.
#pragma once
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

namespace sj {

struct Estimate {
  double mean = std::numeric_limits<double>::quiet_NaN();
  double error = std::numeric_limits<double>::quiet_NaN();  // NaN below two samples
  long samples = 0;
};

// Standard error of the mean, sqrt(var / M) with the unbiased variance.
inline Estimate estimate(const std::vector<double>& v) {
  Estimate e;
  e.samples = (long)v.size();
  if (v.empty()) return e;
  double m = 0;
  for (double x : v) m += x;
  e.mean = m / (double)v.size();
  if (v.size() < 2) return e;
  double ss = 0;
  for (double x : v) ss += (x - e.mean) * (x - e.mean);
  e.error = std::sqrt(ss / (double)(v.size() - 1) / (double)v.size());
  return e;
}

// Fraction of successes with its binomial standard error sqrt(p (1 - p) / M).
inline Estimate proportion(long successes, long trials) {
  Estimate e;
  e.samples = trials;
  if (trials <= 0) return e;
  e.mean = (double)successes / (double)trials;
  e.error = std::sqrt(e.mean * (1 - e.mean) / (double)trials);
  return e;
}

// Shortest text that reads back to the same double ("nan" for NaN).
inline std::string num(double x) {
  if (std::isnan(x)) return "nan";
  char buf[40];
  for (int digits = 6; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, x);
    if (std::strtod(buf, nullptr) == x) break;
  }
  return buf;
}

}  // namespace sj
