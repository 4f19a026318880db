#include "hard_sphere_mc.hpp"

#include "errors.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>

namespace sj {

HardSphereMC::HardSphereMC(const Box& box, Positions pos, std::vector<double> diameter, uint64_t seed)
    : box_(box), pos_(std::move(pos)), diam_(std::move(diameter)), seed_(seed) {
  dmax_ = *std::max_element(diam_.begin(), diam_.end());
  for (Vec3& p : pos_) p = box_.wrap(p);
  rebuild_grid();
}

void HardSphereMC::rebuild_grid() {
  grid_ = std::make_unique<CellGrid>(box_, dmax_ * (1 + grid_margin_));
  grid_->assign(pos_);
}

double HardSphereMC::packing_fraction() const { return sj::packing_fraction(diam_, box_); }

long HardSphereMC::sweep(double max_step) {
  Rng rng(seed_, "mc-sweep", (uint64_t)sweeps_);
  const int n = (int)pos_.size();
  const bool mono = std::all_of(diam_.begin(), diam_.end(), [&](double d) { return d == diam_[0]; });
  const double d0sq = diam_[0] * diam_[0];
  long accepted = 0;
  for (int attempt = 0; attempt < n; ++attempt) {
    const int i = (int)rng.below((uint64_t)n);
    const Vec3 trial = pos_[i] + Vec3(rng.uniform(-max_step, max_step), rng.uniform(-max_step, max_step),
                                      rng.uniform(-max_step, max_step));
    bool overlap = false;
    const double di = diam_[i];
    grid_->for_each_near(trial, i, [&](int j, const Vec3&, double r2) {
      const double s = mono ? d0sq : 0.25 * (di + diam_[j]) * (di + diam_[j]);
      if (r2 < s) overlap = true;
    });
    if (overlap) continue;
    pos_[i] = box_.wrap(trial);
    grid_->update(i, pos_[i]);
    ++accepted;
  }
  ++sweeps_;
  return accepted;
}

double HardSphereMC::min_contact_ratio() const {
  double best = 1 + grid_margin_;
  grid_->for_each_pair([&](int i, int j, const Int3&, const Vec3&, double r2) {
    best = std::min(best, std::sqrt(r2) / (0.5 * (diam_[i] + diam_[j])));
  });
  return best;
}

void HardSphereMC::rescale(double s) {
  if (!(s > 0) || !std::isfinite(s)) throw InternalError("rescale factor must be positive");
  const double gamma = box_.shear_strain();
  Box b(box_.lx() * s, box_.ly() * s, box_.lz() * s, box_.xy() * s, box_.xz() * s, box_.yz() * s);
  b.attach_shear_strain(gamma);
  box_ = b;
  for (Vec3& p : pos_) p = box_.wrap(p * s);
  rebuild_grid();
  // Round-off of the rescaled coordinates may bring a touching pair within ~1e-15 of
  // contact; anything deeper is a real overlap and a bug.
  if (min_contact_ratio() < 1.0 - 1e-12) throw InternalError("box rescale created an overlap");
}

void HardSphereMC::count_near_contact(std::vector<double>& counts, double max_gap) const {
  const int bins = (int)counts.size();
  grid_->for_each_pair([&](int i, int j, const Int3&, const Vec3&, double r2) {
    const double x = std::sqrt(r2) / (0.5 * (diam_[i] + diam_[j])) - 1;
    if (x < 0 || x >= max_gap) return;
    counts[(size_t)std::min(bins - 1, (int)(x / max_gap * bins))] += 1;
  });
}

// ---------------- contact value ----------------

void ContactValueEstimator::add_sample(const HardSphereMC& mc) {
  const auto& d = mc.diameters();
  if (std::any_of(d.begin(), d.end(), [&](double x) { return x != d[0]; }))
    throw InternalError("the contact-value pressure is implemented for monodisperse spheres only");
  if (max_gap_ > 0.1 + 1e-12) throw InternalError("contact-value shells reach beyond the MC cell grid");
  sigma3_ = d[0] * d[0] * d[0];
  std::vector<double> c((size_t)bins_, 0.0);
  mc.count_near_contact(c, max_gap_);
  per_sample_.push_back(std::move(c));
  n_ = (double)mc.positions().size();
  rho_ = n_ / mc.box().volume();
  phi_ = mc.packing_fraction();
}

double ContactValueEstimator::g_contact_of(const std::vector<double>& counts, long samples) const {
  // g in shell k: pair count / (samples * N/2 * rho * shell volume); sigma = 1.
  Eigen::MatrixXd a(bins_, 3);
  Eigen::VectorXd y(bins_), w(bins_);
  for (int k = 0; k < bins_; ++k) {
    const double r0 = 1 + max_gap_ * k / bins_, r1 = 1 + max_gap_ * (k + 1) / bins_;
    const double ideal = samples * 0.5 * n_ * rho_ * sigma3_ * 4 * M_PI / 3 * (r1 * r1 * r1 - r0 * r0 * r0);
    const double x = 0.5 * (r0 + r1) - 1;
    y[k] = counts[(size_t)k] / ideal;
    // Poisson weights: var(g_k) = count_k / ideal_k^2.
    w[k] = ideal / std::sqrt(std::max(1.0, counts[(size_t)k]));
    a(k, 0) = 1, a(k, 1) = x, a(k, 2) = x * x;
  }
  const Eigen::MatrixXd aw = w.asDiagonal() * a;
  const Eigen::VectorXd yw = w.asDiagonal() * y;
  const Eigen::Vector3d coef = aw.colPivHouseholderQr().solve(yw);
  return coef[0];
}

ContactValueEstimator::Estimate ContactValueEstimator::estimate() const {
  const long samples = (long)per_sample_.size();
  Estimate e{};
  e.samples = samples;
  if (samples == 0) throw InternalError("no samples for the contact value");
  std::vector<double> total((size_t)bins_, 0.0);
  for (const auto& s : per_sample_)
    for (int k = 0; k < bins_; ++k) total[(size_t)k] += s[(size_t)k];
  e.g_contact = g_contact_of(total, samples);
  const int blocks = (int)std::min<long>(blocks_, samples / 2);
  e.blocks = blocks;
  if (blocks >= 2) {
    std::vector<double> g;
    for (int b = 0; b < blocks; ++b) {
      const long lo = samples * b / blocks, hi = samples * (b + 1) / blocks;
      std::vector<double> c((size_t)bins_, 0.0);
      for (long s = lo; s < hi; ++s)
        for (int k = 0; k < bins_; ++k) c[(size_t)k] += per_sample_[(size_t)s][(size_t)k];
      g.push_back(g_contact_of(c, hi - lo));
    }
    double mean = 0, var = 0;
    for (double x : g) mean += x / blocks;
    for (double x : g) var += (x - mean) * (x - mean) / (blocks - 1);
    e.g_error = std::sqrt(var / blocks);
  } else {
    e.g_error = NAN;
  }
  e.pressure = 1 + 4 * phi_ * e.g_contact;
  e.pressure_error = 4 * phi_ * e.g_error;
  return e;
}

}  // namespace sj
