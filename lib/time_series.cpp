#include "time_series.hpp"

#include <algorithm>
#include <cmath>

namespace sj {

namespace {

// 99 % quantile of chi^2 with k degrees of freedom (Wilson-Hilferty; within 0.5 % of the
// exact value for k >= 1, which is far below the test's sampling noise).
double chi2_q99(int k) {
  const double z = 2.3263478740, a = 2.0 / (9.0 * k);
  const double c = 1 - a + z * std::sqrt(a);
  return k * c * c * c;
}

struct Level {
  long n;
  double mean, var, gamma;  // var biased (1/n), gamma the lag-1 autocovariance (1/n)
};

Level describe(const std::vector<double>& y) {
  Level l{(long)y.size(), 0, 0, 0};
  for (double v : y) l.mean += v;
  l.mean /= (double)l.n;
  for (size_t i = 0; i < y.size(); ++i) {
    const double d = y[i] - l.mean;
    l.var += d * d;
    if (i + 1 < y.size()) l.gamma += d * (y[i + 1] - l.mean);
  }
  l.var /= (double)l.n;
  l.gamma /= (double)l.n;
  return l;
}

double naive(const std::vector<double>& x, double& mean) {
  const Level l = describe(x);
  mean = l.mean;
  return l.n > 1 ? std::sqrt(l.var / (double)(l.n - 1)) : NAN;
}

}  // namespace

BlockingEstimate blocking_estimate(const std::vector<double>& x) {
  BlockingEstimate e;
  e.samples = (long)x.size();
  if (x.empty()) return e;
  e.naive_error = naive(x, e.mean);
  e.error = e.naive_error;
  if ((long)x.size() < 2 * kMinBlocks) return e;
  // Levels 0, 1, ... down to 2 blocks; an odd sample at a level is dropped from the start
  // (the oldest, nearest any remaining transient). The mean is that of all samples.
  std::vector<Level> levels;
  std::vector<double> y = x;
  while (y.size() >= 2) {
    levels.push_back(describe(y));
    const size_t off = y.size() % 2;
    std::vector<double> next((y.size() - off) / 2);
    for (size_t i = 0; i < next.size(); ++i) next[i] = 0.5 * (y[off + 2 * i] + y[off + 2 * i + 1]);
    y.swap(next);
  }
  const int d = (int)levels.size();
  // M_k from the coarsest level down (Jonsson's bias-corrected lag-1 statistic).
  std::vector<double> m((size_t)d + 1, 0.0);
  for (int k = d - 1; k >= 0; --k) {
    const Level& l = levels[(size_t)k];
    double term = 0;
    if (l.var > 0) {
      const double n = (double)l.n;
      const double c = (n - 1) / (n * n) * l.var + l.gamma;
      term = n * c * c / (l.var * l.var);
    }
    m[(size_t)k] = m[(size_t)k + 1] + term;
  }
  int chosen = -1;
  for (int k = 0; k < d; ++k)
    if (m[(size_t)k] < chi2_q99(d - k)) {
      chosen = k;
      break;
    }
  int coarsest = 0;  // the coarsest level with enough blocks for a usable variance
  while (coarsest + 1 < d && levels[(size_t)coarsest + 1].n >= kMinBlocks) ++coarsest;
  auto error_at = [&](int k) {
    const Level& l = levels[(size_t)k];
    return std::sqrt(l.var / (double)(l.n - 1));
  };
  // Two coarser usable levels must confirm the chosen one (the white-noise test has no
  // power with a handful of blocks: 8 blocks of an AR(1) series correlated over 100
  // samples pass it with an error 3.5 times too small).
  e.plateau = chosen >= 0 && chosen + 2 <= coarsest;
  e.level = e.plateau ? chosen : coarsest;
  e.error = error_at(e.level);
  // The white-noise test has little power with few blocks: if a coarser level's error is
  // still larger than this one's by more than twice its own relative noise
  // sqrt(2 / (n - 1)), the errors have not levelled off.
  for (int k = e.level + 1; e.plateau && k <= coarsest; ++k) {
    const double noise = std::sqrt(2.0 / (double)(levels[(size_t)k].n - 1));
    if (error_at(k) > e.error * (1 + 2 * noise)) e.plateau = false, e.level = coarsest, e.error = error_at(coarsest);
  }
  // The plateau's value: the largest error of the chosen level and the two that confirm
  // it (a slow component, such as the end of a relaxation, shows first in the coarse
  // levels; the white-noise test alone can stop below it).
  if (e.plateau)
    for (int k = e.level + 1; k <= e.level + 2; ++k) e.error = std::max(e.error, error_at(k));
  // Blocking never makes the error smaller than the naive one by more than noise; a
  // level with anticorrelated blocks is not evidence that the samples were better than
  // independent.
  e.error = std::max(e.error, e.naive_error);
  return e;
}

SeriesEstimate equilibrated_estimate(const std::vector<double>& x) {
  SeriesEstimate s;
  const long t = (long)x.size();
  s.blocking = blocking_estimate(x);
  if (t < 10 * kMinBlocks) return s;
  // The first start whose head agrees with its tail (Geweke's comparison).
  for (int c = 0; c <= 10; ++c) {
    const long t0 = t * c / 20, kept = t - t0;
    const auto first = x.begin() + t0;
    const BlockingEstimate head = blocking_estimate(std::vector<double>(first, first + kept / 5));
    const BlockingEstimate tail = blocking_estimate(std::vector<double>(x.end() - kept / 2, x.end()));
    const double err = std::hypot(head.error, tail.error);
    s.drift = err > 0 ? (tail.mean - head.mean) / err : 0;
    s.discarded = t0;
    if (std::fabs(s.drift) < kHeadSigma) break;
  }
  s.drifting = std::fabs(s.drift) >= kHeadSigma;
  // One step of margin: the test has little power against the tail end of a transient.
  if (!s.drifting && s.discarded > 0) s.discarded = std::min(t / 2, s.discarded + t / 20);
  s.blocking = blocking_estimate(std::vector<double>(x.begin() + s.discarded, x.end()));
  return s;
}

}  // namespace sj
