#include "harmonic.hpp"

#include "errors.hpp"

#include <algorithm>
#include <cmath>

namespace sj {

namespace {
Positions as_positions(const double* x, size_t n) {
  Positions p(n);
  for (size_t i = 0; i < n; ++i) p[i] = Vec3(x[3 * i], x[3 * i + 1], x[3 * i + 2]);
  return p;
}
}  // namespace

HarmonicSpheres::HarmonicSpheres(const Box& box, const Positions& x, std::vector<double> diameter, double eps,
                                 double reach, double skin)
    : n_(x.size()),
      box_(box),
      diameter_(std::move(diameter)),
      reach_(reach),
      max_diameter_(*std::max_element(diameter_.begin(), diameter_.end())),
      mono_(std::all_of(diameter_.begin(), diameter_.end(), [&](double d) { return d == diameter_[0]; })),
      list_(max_diameter_ + reach, skin) {
  law_.eps = eps;
  scratch_.resize(1);
  if (diameter_.size() != n_) throw InternalError("HarmonicSpheres: diameters and positions differ in size");
}

void HarmonicSpheres::ensure_list(const double* x) {
  if (stale_ || list_.needs_rebuild(x)) {
    list_.build(box_, as_positions(x, n_));
    stale_ = false;
  }
}

template <bool kMono>
double HarmonicSpheres::force_chunk(const double* x, double* f, size_t inner_begin, size_t inner_end,
                                    size_t outer_begin, size_t outer_end, Scratch& sc) const {
  // Two passes. Most listed pairs are not in contact, and which ones are is irregular:
  // a branch on r < sigma is mispredicted about once per contact, and the contact work
  // (a square root and a division) would sit behind it. Pass 1 finds the overlapping
  // pairs, appending their index without a branch; pass 2 computes their forces.
  const std::vector<InnerPair>& inner = list_.inner();
  const std::vector<OuterPair>& outer = list_.outer();
  std::vector<int>& touching = sc.touching;
  touching.resize(inner_end - inner_begin + outer_end - outer_begin + 1);
  int* hit = touching.data();
  size_t m = 0;
  const double sigma0 = diameter_[0], inv_sigma0 = 1 / sigma0, sigma0_2 = sigma0 * sigma0;
  auto sigma2_of = [&](int i, int j) {
    if (kMono) return sigma0_2;
    const double sg = 0.5 * (diameter_[(size_t)i] + diameter_[(size_t)j]);
    return sg * sg;
  };
  for (size_t k = inner_begin; k < inner_end; ++k) {
    const InnerPair& p = inner[k];
    const double* xi = x + 3 * p.i;
    const double* xj = x + 3 * p.j;
    const double dx = xj[0] - xi[0], dy = xj[1] - xi[1], dz = xj[2] - xi[2];
    hit[m] = (int)k;
    m += dx * dx + dy * dy + dz * dz < sigma2_of(p.i, p.j);
  }
  const size_t m_inner = m;
  for (size_t k = outer_begin; k < outer_end; ++k) {
    const OuterPair& p = outer[k];
    const double* xi = x + 3 * p.i;
    const double* xj = x + 3 * p.j;
    const double dx = xj[0] - xi[0] + p.ox, dy = xj[1] - xi[1] + p.oy, dz = xj[2] - xi[2] + p.oz;
    hit[m] = (int)k;
    m += dx * dx + dy * dy + dz * dz < sigma2_of(p.i, p.j);
  }
  sc.touching_inner = m_inner, sc.touching_all = m;
  std::fill(f, f + 3 * n_, 0.0);
  double energy = 0;
  auto pair = [&](int i, int j, double dx, double dy, double dz) {
    double sigma = sigma0, inv_sigma = inv_sigma0;
    if (!kMono) {
      sigma = 0.5 * (diameter_[(size_t)i] + diameter_[(size_t)j]);
      inv_sigma = 1 / sigma;
    }
    const double k = law_.evaluate(dx * dx + dy * dy + dz * dz, sigma, inv_sigma, energy);
    double* fi = f + 3 * i;
    double* fj = f + 3 * j;
    fj[0] += k * dx, fj[1] += k * dy, fj[2] += k * dz;
    fi[0] -= k * dx, fi[1] -= k * dy, fi[2] -= k * dz;
  };
  for (size_t c = 0; c < m_inner; ++c) {
    const InnerPair& p = inner[(size_t)hit[c]];
    const double* xi = x + 3 * p.i;
    const double* xj = x + 3 * p.j;
    pair(p.i, p.j, xj[0] - xi[0], xj[1] - xi[1], xj[2] - xi[2]);
  }
  for (size_t c = m_inner; c < m; ++c) {
    const OuterPair& p = outer[(size_t)hit[c]];
    const double* xi = x + 3 * p.i;
    const double* xj = x + 3 * p.j;
    pair(p.i, p.j, xj[0] - xi[0] + p.ox, xj[1] - xi[1] + p.oy, xj[2] - xi[2] + p.oz);
  }
  return energy;
}

template <bool kMono>
double HarmonicSpheres::force_loop(const double* x, double* f) {
  const std::vector<InnerPair>& inner = list_.inner();
  const std::vector<OuterPair>& outer = list_.outer();
  if (!pool_) return force_chunk<kMono>(x, f, 0, inner.size(), 0, outer.size(), scratch_[0]);
  // Thread t takes the pairs whose first sphere is in its slice of indices. The lists are
  // sorted by i, so the slices are contiguous, and they do not depend on which skin pairs
  // happen to be listed: the result is the same whenever the list was built.
  const int threads = pool_->threads();
  std::vector<size_t> ib((size_t)threads + 1), ob((size_t)threads + 1);
  for (int t = 0; t <= threads; ++t) {
    const int first = (int)((long)n_ * t / threads);
    ib[(size_t)t] = (size_t)(std::lower_bound(inner.begin(), inner.end(), first,
                                              [](const InnerPair& p, int v) { return p.i < v; }) - inner.begin());
    ob[(size_t)t] = (size_t)(std::lower_bound(outer.begin(), outer.end(), first,
                                              [](const OuterPair& p, int v) { return p.i < v; }) - outer.begin());
  }
  pool_->run([&](int t) {
    Scratch& sc = scratch_[(size_t)t];
    double* out = t == 0 ? f : sc.force.data();
    sc.energy = force_chunk<kMono>(x, out, ib[(size_t)t], ib[(size_t)t + 1], ob[(size_t)t], ob[(size_t)t + 1],
                                   sc);
  });
  double energy = scratch_[0].energy;
  for (int t = 1; t < threads; ++t) {  // fixed order: deterministic for a given thread count
    const double* ft = scratch_[(size_t)t].force.data();
    for (size_t k = 0; k < 3 * n_; ++k) f[k] += ft[k];
    energy += scratch_[(size_t)t].energy;
  }
  return energy;
}

void HarmonicSpheres::set_threads(int threads) {
  pool_.reset();
  scratch_.assign((size_t)std::max(1, threads), Scratch{});
  if (threads > 1) {
    for (Scratch& sc : scratch_) sc.force.resize(3 * n_);
    pool_ = std::make_unique<WorkerPool>(threads);
  }
}

double HarmonicSpheres::energy_forces(const double* x, double* f) {
  ensure_list(x);
  ++evaluations_;
  return mono_ ? force_loop<true>(x, f) : force_loop<false>(x, f);
}

Measures HarmonicSpheres::measure(const double* x, double tol) {
  if (tol > reach_) throw InternalError("contact tolerance beyond the listed reach");
  ensure_list(x);
  Measures m;
  Mat3 w = Mat3::Zero();
  double f2 = 0;
  list_.for_each([&](int i, int j, double ox, double oy, double oz) {
    const double* xi = x + 3 * i;
    const double* xj = x + 3 * j;
    const Vec3 d(xj[0] - xi[0] + ox, xj[1] - xi[1] + oy, xj[2] - xi[2] + oz);
    const double r2 = d.squaredNorm();
    const double sigma = 0.5 * (diameter_[(size_t)i] + diameter_[(size_t)j]);
    if (r2 < (sigma + tol) * (sigma + tol)) ++m.geometric;
    if (r2 >= sigma * sigma) return;
    ++m.overlapping;
    const double k = law_.evaluate(r2, sigma, 1 / sigma, m.energy);
    w -= k * d * d.transpose();  // v'(r)/r = -k
    f2 += k * k * r2;
    m.max_overlap = std::max(m.max_overlap, 1 - std::sqrt(r2) / sigma);
  });
  const double v = box_.volume();
  m.stress = w / v;
  m.pressure = -w.trace() / (3 * v);
  m.force_scale = std::sqrt(f2);
  return m;
}

HarmonicSpheres::ContactList HarmonicSpheres::contacts(const double* x) {
  ensure_list(x);
  ContactList c;
  list_.for_each([&](int i, int j, double ox, double oy, double oz) {
    const double* xi = x + 3 * i;
    const double* xj = x + 3 * j;
    const Vec3 d(xj[0] - xi[0] + ox, xj[1] - xi[1] + oy, xj[2] - xi[2] + oz);
    const double sigma = 0.5 * (diameter_[(size_t)i] + diameter_[(size_t)j]), r = d.norm();
    if (r >= sigma) return;
    c.pairs.push_back({i, j});
    c.distance.push_back(r);
    c.force.push_back(law_.eps * (1 - r / sigma) / sigma);
  });
  return c;
}

bool HarmonicSpheres::build_preconditioner(const double* x) {
  ensure_list(x);
  std::vector<Mat3>& b = inverse_blocks_;
  b.assign(n_, Mat3::Zero());
  double mean_sigma = 0;
  for (double d : diameter_) mean_sigma += d;
  mean_sigma /= (double)n_;
  list_.for_each([&](int i, int j, double ox, double oy, double oz) {
    const double* xi = x + 3 * i;
    const double* xj = x + 3 * j;
    const Vec3 d(xj[0] - xi[0] + ox, xj[1] - xi[1] + oy, xj[2] - xi[2] + oz);
    const double sigma = 0.5 * (diameter_[(size_t)i] + diameter_[(size_t)j]), r2 = d.squaredNorm();
    if (r2 >= sigma * sigma) return;
    const Mat3 k = (law_.eps / (sigma * sigma * r2)) * d * d.transpose();  // v'' n n^T
    b[(size_t)i] += k;
    b[(size_t)j] += k;
  });
  const double shift = preconditioner_shift * law_.eps / (mean_sigma * mean_sigma);
  for (Mat3& m : b) m = (m + shift * Mat3::Identity()).inverse().eval();
  return true;
}

bool HarmonicSpheres::curvature(const double* x, const double* d, double& c) const {
  // Pair Hessian: v''(r) n n^T + (v'(r) / r) (1 - n n^T); for the harmonic law v'' = eps /
  // sigma^2 and v'/r = -eps (1 - r / sigma) / (sigma r). With e = d_j - d_i,
  // e^T H e = v'' (n.e)^2 + (v'/r) (e.e - (n.e)^2).
  const std::vector<InnerPair>& inner = list_.inner();
  const std::vector<OuterPair>& outer = list_.outer();
  double sum = 0;
  auto pair = [&](int i, int j, double dx, double dy, double dz) {
    const double sigma = 0.5 * (diameter_[(size_t)i] + diameter_[(size_t)j]), inv_sigma = 1 / sigma;
    const double* di = d + 3 * i;
    const double* dj = d + 3 * j;
    const double ex = dj[0] - di[0], ey = dj[1] - di[1], ez = dj[2] - di[2];
    const double r = std::sqrt(dx * dx + dy * dy + dz * dz);
    const double ne = (dx * ex + dy * ey + dz * ez) / r, ee = ex * ex + ey * ey + ez * ez;
    const double stiffness = law_.eps * inv_sigma * inv_sigma;           // v''
    const double tension = -law_.eps * (1 - r * inv_sigma) * inv_sigma / r;  // v'/r < 0: compressed
    sum += stiffness * ne * ne + tension * (ee - ne * ne);
  };
  for (const Scratch& sc : scratch_) {
    for (size_t c2 = 0; c2 < sc.touching_inner; ++c2) {
      const InnerPair& p = inner[(size_t)sc.touching[c2]];
      const double* xi = x + 3 * p.i;
      const double* xj = x + 3 * p.j;
      pair(p.i, p.j, xj[0] - xi[0], xj[1] - xi[1], xj[2] - xi[2]);
    }
    for (size_t c2 = sc.touching_inner; c2 < sc.touching_all; ++c2) {
      const OuterPair& p = outer[(size_t)sc.touching[c2]];
      const double* xi = x + 3 * p.i;
      const double* xj = x + 3 * p.j;
      pair(p.i, p.j, xj[0] - xi[0] + p.ox, xj[1] - xi[1] + p.oy, xj[2] - xi[2] + p.oz);
    }
  }
  c = sum;
  return true;
}

void HarmonicSpheres::apply_preconditioner(const double* f, double* z) const {
  for (size_t i = 0; i < n_; ++i) {
    const Mat3& m = inverse_blocks_[i];
    const double* fi = f + 3 * i;
    double* zi = z + 3 * i;
    for (int a = 0; a < 3; ++a) zi[a] = m(a, 0) * fi[0] + m(a, 1) * fi[1] + m(a, 2) * fi[2];
  }
}

void HarmonicSpheres::shear_to(double gamma, Positions& x) {
  const double dgamma = gamma - box_.shear_strain();
  affine_shear(x, dgamma);
  Box next = box_;
  next.set_shear_strain(gamma);
  // The tilt moved by dgamma lz unless it was reduced by a box length (a flip).
  const bool flipped = std::abs(next.xz() - box_.xz() - dgamma * box_.lz()) > 0.25 * box_.lx();
  box_ = next;
  if (flipped) {
    // The image basis changed. Wrap into the primary cell so that positions stay
    // bounded over any strain (|x| < 2 L), then rebuild. Only here: wrapping at any
    // other time would make results depend on when the list was rebuilt.
    for (Vec3& r : x) {
      const Vec3 s = box_.fractional(r);
      r -= box_.image(Int3((int)std::floor(s[0]), (int)std::floor(s[1]), (int)std::floor(s[2])));
    }
    stale_ = true;
  } else if (!stale_ && !list_.shear(box_, dgamma)) {
    stale_ = true;
  }
}

void HarmonicSpheres::scale_diameters(double factor) {
  for (double& d : diameter_) d *= factor;
  max_diameter_ *= factor;
  list_ = PairList(max_diameter_ + reach_, list_.skin());
  stale_ = true;
}

}  // namespace sj
