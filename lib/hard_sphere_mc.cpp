#include "hard_sphere_mc.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "errors.hpp"
#include "time_series.hpp"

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
    // In sequence (argument order is unspecified: see EventMD's velocities); z, y, x as GCC did.
    const double dz = rng.uniform(-max_step, max_step), dy = rng.uniform(-max_step, max_step),
                 dx = rng.uniform(-max_step, max_step);
    const Vec3 trial = pos_[i] + Vec3(dx, dy, dz);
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

void HardSphereMC::replace_configuration(const Box& box, Positions pos) {
  if (pos.size() != pos_.size()) throw InternalError("replace_configuration: the number of spheres changed");
  box_ = box;
  pos_ = std::move(pos);
  for (Vec3& p : pos_) p = box_.wrap(p);
  rebuild_grid();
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

double contact_fit_range(double phi) {
  auto z_cs = [](double f) { return (1 + f + f * f - f * f * f) / std::pow(1 - f, 3); };
  return std::clamp(0.1 * (z_cs(0.45) - 1) / (z_cs(phi) - 1), 0.02, 0.1);
}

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

std::vector<double> ContactValueEstimator::contact_series() const {
  const long samples = (long)per_sample_.size();
  if (samples == 0) throw InternalError("no samples for the contact value");
  // g in shell k of one sample: pair count / (N/2 * rho * shell volume); sigma = 1.
  std::vector<double> ideal((size_t)bins_), total((size_t)bins_, 0.0);
  for (const auto& s : per_sample_)
    for (int k = 0; k < bins_; ++k) total[(size_t)k] += s[(size_t)k];
  Eigen::MatrixXd a(bins_, 3);
  Eigen::VectorXd w(bins_);
  for (int k = 0; k < bins_; ++k) {
    const double r0 = 1 + max_gap_ * k / bins_, r1 = 1 + max_gap_ * (k + 1) / bins_;
    ideal[(size_t)k] = 0.5 * n_ * rho_ * sigma3_ * 4 * M_PI / 3 * (r1 * r1 * r1 - r0 * r0 * r0);
    const double x = 0.5 * (r0 + r1) - 1;
    // Poisson weights from the total: var(g_k) = count_k / ideal_k^2 (of the total).
    w[k] = samples * ideal[(size_t)k] / std::sqrt(std::max(1.0, total[(size_t)k]));
    a(k, 0) = 1, a(k, 1) = x, a(k, 2) = x * x;
  }
  // g(sigma+) = L . y: the first row of the weighted least-squares solution operator.
  const Eigen::MatrixXd aw = w.asDiagonal() * a;
  const Eigen::MatrixXd solve = aw.colPivHouseholderQr().solve(Eigen::MatrixXd(w.asDiagonal()));
  std::vector<double> g;
  g.reserve((size_t)samples);
  for (const auto& s : per_sample_) {
    double v = 0;
    for (int k = 0; k < bins_; ++k) v += solve(0, k) * s[(size_t)k] / ideal[(size_t)k];
    g.push_back(v);
  }
  return g;
}

ContactValueEstimator::Estimate ContactValueEstimator::estimate() const {
  const SeriesEstimate s = equilibrated_estimate(contact_series());
  Estimate e{};
  e.samples = (long)per_sample_.size();
  e.discarded = s.discarded;
  e.g_contact = s.blocking.mean;
  e.g_error = e.samples >= 2 * kMinBlocks ? s.blocking.error : NAN;
  e.pressure = 1 + 4 * phi_ * e.g_contact;
  e.pressure_error = 4 * phi_ * e.g_error;
  e.naive_error = 4 * phi_ * s.blocking.naive_error;
  e.inefficiency = s.blocking.inefficiency();
  e.block_level = s.blocking.level;
  e.plateau = s.blocking.plateau;
  e.drift = s.drift;
  e.drifting = s.drifting;
  return e;
}

}  // namespace sj
