#include "rdf.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "errors.hpp"
#include "neighbors.hpp"
#include "stats.hpp"

namespace sj {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// (1 + x)^3 - 1 without cancellation at x ~ 1e-8: shell volumes of the log bins.
double cube_excess(double x) { return x * (3 + x * (3 + x)); }

MeanError reduce(const std::vector<const std::vector<double>*>& per_sample) {
  MeanError out;
  if (per_sample.empty()) return out;
  const size_t bins = per_sample[0]->size(), m = per_sample.size();
  out.mean.assign(bins, 0.0), out.error.assign(bins, kNaN);
  for (const auto* s : per_sample)
    for (size_t k = 0; k < bins; ++k) out.mean[k] += (*s)[k] / (double)m;
  if (m < 2) return out;
  for (size_t k = 0; k < bins; ++k) {
    double ss = 0;
    for (const auto* s : per_sample) ss += ((*s)[k] - out.mean[k]) * ((*s)[k] - out.mean[k]);
    out.error[k] = std::sqrt(ss / (double)(m - 1) / (double)m);
  }
  return out;
}

std::pair<double, double> mean_error(const std::vector<double>& v) {
  const size_t m = v.size();
  if (m == 0) return {kNaN, kNaN};
  double mean = 0;
  for (double x : v) mean += x / (double)m;
  if (m < 2) return {mean, kNaN};
  double ss = 0;
  for (double x : v) ss += (x - mean) * (x - mean);
  return {mean, std::sqrt(ss / (double)(m - 1) / (double)m)};
}

}  // namespace

RdfAccumulator::RdfAccumulator(const RdfRequest& request) : req_(request) {
  if (!(req_.dr > 0) || !(req_.r_max > req_.dr)) throw UsageError("g(r) needs 0 < dr < r_max");
  if (!(req_.contact_window >= 0) || req_.contact_window >= 1) throw UsageError("the contact window must be in [0, 1)");
  // Bin counts are checked before any allocation: 1e7 bins (80 MB per histogram and sample)
  // is far beyond any resolution the pair counts could fill.
  const double lin_bins = std::ceil(req_.r_max / req_.dr - 1e-9);
  if (!(lin_bins <= kMaxRdfBins))
    throw UsageError("--r-max " + num(req_.r_max) + " / --dr " + num(req_.dr) + " = " + num(lin_bins) +
                     " bins: more than " + num(kMaxRdfBins) + "; use a larger --dr");
  n_lin_ = (int)lin_bins;
  if (req_.log_bins) {
    if (!(req_.log_min > 0) || !(req_.log_max > req_.log_min) || req_.per_decade < 1)
      throw UsageError("log bins need 0 < log_min < log_max and at least one bin per decade");
    if (1 + req_.log_max > n_lin_ * req_.dr) throw UsageError("log bins end at r/sigma = 1 + log_max, beyond r_max");
    const double log_bins = std::ceil(req_.per_decade * std::log10(req_.log_max / req_.log_min) - 1e-9);
    if (!(log_bins <= kMaxRdfBins))
      throw UsageError("--per-decade " + num(req_.per_decade) + " over --log-min .. --log-max gives " + num(log_bins) +
                       " log bins: more than " + num(kMaxRdfBins));
    n_log_ = (int)log_bins;
    log_pairs_.assign((size_t)n_log_, 0.0);
  }
  min_ratio_ = n_lin_ * req_.dr;
}

void RdfAccumulator::add_frame(const Box& box, const Positions& pos, double sigma) {
  if (!(sigma > 0) || !std::isfinite(sigma)) throw DataError("", "sphere diameter must be positive");
  const size_t n = pos.size();
  if (n < 2) throw DataError("", "g(r) needs at least two spheres");
  const double r_max = n_lin_ * req_.dr;
  std::vector<double> lin((size_t)n_lin_, 0.0), lg((size_t)n_log_, 0.0);
  double contact = 0, overlap = 0, below_log = 0;
  const double window = req_.contact_window;
  const double inv_sigma = 1 / sigma, inv_dr = 1 / req_.dr;
  const double log_scale = req_.per_decade / std::log(10.0), log_min = req_.log_min, log_max = req_.log_max;
  if (!(r_max * sigma <= 100 * box.perpendicular_widths().minCoeff()))
    throw UsageError("--r-max " + num(req_.r_max) + " sigma = " + num(r_max * sigma) +
                     " is more than 100 box widths (" + num(box.perpendicular_widths().minCoeff()) + ")");
  CellGrid grid(box, r_max * sigma);
  grid.assign(pos);
  grid.for_each_pair([&](int, int, const Int3&, const Vec3&, double r2) {
    const double r = std::sqrt(r2) * inv_sigma;
    min_ratio_ = std::min(min_ratio_, r);
    const double x = r - 1;
    if (x <= 0 && x > -window) {
      contact += 1;
      return;
    }
    if (x <= 0) overlap += 1;
    const int k = (int)(r * inv_dr);
    if (k < n_lin_) lin[(size_t)k] += 1;
    if (n_log_ > 0 && x > 0 && x < log_max) {
      if (x < log_min)
        below_log += 1;
      else
        lg[(size_t)std::min(n_log_ - 1, (int)(std::log(x / log_min) * log_scale))] += 1;
    }
  });

  // Ideal-gas pairs in a shell of volume v: N (N - 1) / 2 * v / V (exactly g = 1 for
  // independent uniform points); Z counts neighbours per sphere, 2 pairs / N.
  const double pairs_per_volume = 0.5 * (double)n * (double)(n - 1) / box.volume() * sigma * sigma * sigma;
  const double z_per_pair = 2.0 / (double)n;
  if (current_.g_lin.empty()) {
    current_.g_lin.assign((size_t)n_lin_, 0.0), current_.z_lin.assign((size_t)n_lin_, 0.0);
    current_.g_log.assign((size_t)n_log_, 0.0), current_.z_log.assign((size_t)n_log_, 0.0);
  }
  double cumulative = 0;
  for (int k = 0; k < n_lin_; ++k) {
    const double lo = k * req_.dr, hi = (k + 1) * req_.dr;
    const double shell = 4 * M_PI / 3 * (hi * hi * hi - lo * lo * lo);
    current_.g_lin[(size_t)k] += lin[(size_t)k] / (pairs_per_volume * shell);
    cumulative += lin[(size_t)k];
    current_.z_lin[(size_t)k] += z_per_pair * (cumulative + (hi >= 1 ? contact : 0));
  }
  // Z at the log edges: every pair closer than the edge, overlaps included.
  cumulative = contact + overlap + below_log;
  for (int k = 0; k < n_log_; ++k) {
    const double lo = log_min * std::pow(10.0, (double)k / req_.per_decade);
    const double hi = std::min(log_max, log_min * std::pow(10.0, (double)(k + 1) / req_.per_decade));
    const double shell = 4 * M_PI / 3 * (cube_excess(hi) - cube_excess(lo));
    current_.g_log[(size_t)k] += lg[(size_t)k] / (pairs_per_volume * shell);
    cumulative += lg[(size_t)k];
    current_.z_log[(size_t)k] += z_per_pair * cumulative;
    log_pairs_[(size_t)k] += lg[(size_t)k];
  }
  current_.z_contact += z_per_pair * contact;
  current_.z_overlap += z_per_pair * overlap;
  current_.z_below_log += z_per_pair * below_log;
  ++current_frames_;
  ++frames_;
}

void RdfAccumulator::end_sample() {
  if (current_frames_ == 0) return;
  const double w = 1.0 / current_frames_;
  for (auto* v : {&current_.g_lin, &current_.z_lin, &current_.g_log, &current_.z_log})
    for (double& x : *v) x *= w;
  current_.z_contact *= w, current_.z_overlap *= w, current_.z_below_log *= w;
  samples_.push_back(std::move(current_));
  current_ = Sample();
  current_frames_ = 0;
}

RdfResult RdfAccumulator::result() const {
  RdfResult r;
  r.samples = (long)samples_.size();
  r.frames = frames_;
  r.min_ratio = min_ratio_;
  for (int k = 0; k < n_lin_; ++k) r.lin_lo.push_back(k * req_.dr), r.lin_hi.push_back((k + 1) * req_.dr);
  for (int k = 0; k < n_log_; ++k) {
    r.log_lo.push_back(req_.log_min * std::pow(10.0, (double)k / req_.per_decade));
    r.log_hi.push_back(std::min(req_.log_max, req_.log_min * std::pow(10.0, (double)(k + 1) / req_.per_decade)));
  }
  r.log_pairs = log_pairs_;
  std::vector<const std::vector<double>*> g_lin, z_lin, g_log, z_log;
  std::vector<double> contact, overlap, below;
  for (const Sample& s : samples_) {
    g_lin.push_back(&s.g_lin), z_lin.push_back(&s.z_lin), g_log.push_back(&s.g_log), z_log.push_back(&s.z_log);
    contact.push_back(s.z_contact), overlap.push_back(s.z_overlap), below.push_back(s.z_below_log);
  }
  r.g_lin = reduce(g_lin), r.z_lin = reduce(z_lin), r.g_log = reduce(g_log), r.z_log = reduce(z_log);
  std::tie(r.z_contact, r.z_contact_error) = mean_error(contact);
  std::tie(r.z_overlap, r.z_overlap_error) = mean_error(overlap);
  std::tie(r.z_below_log, r.z_below_log_error) = mean_error(below);
  return r;
}

std::pair<double, double> RdfAccumulator::contact_value(double width) const {
  // Bins entirely inside [1, 1 + width]; fit g = c0 + c1 t + c2 t^2 with t = r - 1 at
  // the bin centres, so g(sigma+) = c0.
  std::vector<int> bins;
  for (int k = 0; k < n_lin_; ++k)
    if (k * req_.dr >= 1 - 1e-12 && (k + 1) * req_.dr <= 1 + width + 1e-12) bins.push_back(k);
  if (bins.size() < 3)
    throw UsageError("the contact value needs at least 3 linear bins in [sigma, 1.1 sigma]: use dr <= 0.03");
  std::vector<double> values;
  for (const Sample& s : samples_) {
    Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
    Eigen::Vector3d b = Eigen::Vector3d::Zero();
    for (int k : bins) {
      const double t = (k + 0.5) * req_.dr - 1;
      const Eigen::Vector3d basis(1, t, t * t);
      a += basis * basis.transpose();
      b += basis * s.g_lin[(size_t)k];
    }
    values.push_back(a.ldlt().solve(b)[0]);
  }
  return mean_error(values);
}

double PowerLaw::at(double x) const { return prefactor * std::pow(x, exponent); }

PowerLaw fit_power_law(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& yerr,
                       double x_lo, double x_hi) {
  double sw = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  PowerLaw p;
  for (size_t k = 0; k < x.size(); ++k) {
    if (!(x[k] >= x_lo && x[k] <= x_hi && y[k] > 0)) continue;
    const double e = k < yerr.size() ? yerr[k] : kNaN;
    // d(log y) = dy / y: weight 1 / (dy / y)^2.
    const double w = (e > 0 && std::isfinite(e)) ? (y[k] / e) * (y[k] / e) : 1.0;
    const double lx = std::log(x[k]), ly = std::log(y[k]);
    sw += w, sx += w * lx, sy += w * ly, sxx += w * lx * lx, sxy += w * lx * ly;
    ++p.points;
  }
  if (p.points < 2) return p;
  const double det = sw * sxx - sx * sx;
  p.exponent = (sw * sxy - sx * sy) / det;
  p.prefactor = std::exp((sy * sxx - sx * sxy) / det);
  p.exponent_error = std::sqrt(sw / det);
  return p;
}

ToleranceEstimate find_contact_tolerance(const RdfResult& r, double fit_lo, double fit_hi, double sigmas) {
  ToleranceEstimate t;
  t.fit_lo = fit_lo, t.fit_hi = fit_hi;
  const size_t n = r.log_lo.size();
  if (n == 0) throw UsageError("the contact tolerance needs the log bins");
  std::vector<double> centre(n), err(n);
  for (size_t k = 0; k < n; ++k) {
    centre[k] = std::sqrt(r.log_lo[k] * r.log_hi[k]);
    // Standard error over samples, never below the Poisson error of the pair count.
    const double g = r.g_log.mean[k], poisson = r.log_pairs[k] > 0 ? g / std::sqrt(r.log_pairs[k]) : kNaN;
    err[k] = std::isfinite(r.g_log.error[k]) ? std::max(r.g_log.error[k], poisson) : poisson;
  }
  t.fit = fit_power_law(centre, r.g_log.mean, err, fit_lo, fit_hi);
  t.method = "power law g = a x^b fitted over x = r/sigma - 1 in [" + std::to_string(fit_lo) + ", " +
             std::to_string(fit_hi) +
             "]; tol = upper edge of the first of two consecutive lower bins whose g departs "
             "from the fit by more than " +
             std::to_string(sigmas) + " standard errors and 20 %";
  if (t.fit.points < 3) {
    t.method += " (not found: fewer than 3 populated bins in the fit window)";
    return t;
  }
  auto departs = [&](size_t k) {
    const double g = r.g_log.mean[k], f = t.fit.at(centre[k]);
    const double e = std::isfinite(err[k]) ? err[k] : f / std::sqrt(std::max(1.0, r.log_pairs[k]));
    return std::fabs(g - f) > sigmas * e && std::fabs(g - f) > 0.2 * f;
  };
  for (size_t k = n; k-- > 1;) {
    if (r.log_hi[k] > fit_lo * (1 + 1e-9)) continue;
    if (departs(k) && departs(k - 1)) {
      t.found = true;
      t.tol = r.log_hi[k];
      return t;
    }
  }
  t.method += " (not found: g follows the power law down to the lowest bin)";
  return t;
}

}  // namespace sj
