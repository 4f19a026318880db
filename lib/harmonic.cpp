#include "harmonic.hpp"

#include <algorithm>
#include <cmath>

#include "errors.hpp"
#include "simd.hpp"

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

namespace {
// The contact law over the overlapping pairs, in a loop of its own so that it runs 2-8
// pairs wide: the square root and the division dominate a contact's cost, and their
// throughput in vector registers is several times the scalar one. Lane for lane these are
// HarmonicLaw's operations (inlined), so the results are those of one pair at a time.
SJ_VECTOR_CLONES void harmonic_batch(size_t m, const int* hit, size_t first, const double* pair_r2, const double* sigma,
                                     double inv_sigma0, const HarmonicLaw law, double* stiffness, double* overlap) {
  // pair_r2[hit[c] - first] is contact c's r^2; sigma (mixed sizes) is per contact.
  if (sigma) {
#pragma omp simd
    for (size_t c = 0; c < m; ++c) {
      const double inv_sigma = 1 / sigma[c];
      const double r = std::sqrt(pair_r2[(size_t)hit[c] - first]), ov = HarmonicLaw::overlap(r, inv_sigma);
      overlap[c] = ov;
      stiffness[c] = law.stiffness(ov, inv_sigma, r);
    }
  } else {
#pragma omp simd
    for (size_t c = 0; c < m; ++c) {
      const double r = std::sqrt(pair_r2[(size_t)hit[c] - first]), ov = HarmonicLaw::overlap(r, inv_sigma0);
      overlap[c] = ov;
      stiffness[c] = law.stiffness(ov, inv_sigma0, r);
    }
  }
}

// Squared distances of listed pairs, four at a time, from positions padded to four doubles
// per sphere (one vector load each; an outer pair's offset is padded likewise). Lane for
// lane the sum is (dx^2 + dy^2) + (dz^2 + 0), the scalar (dx^2 + dy^2) + dz^2 to the last bit.
__attribute__((always_inline)) inline void squared(const double* x4, const InnerPair& p, Lanes4& s) {
  Lanes4 a, b;
  load4(x4 + 4 * p.i, a), load4(x4 + 4 * p.j, b);
  s = (b - a) * (b - a);
}
__attribute__((always_inline)) inline void squared(const double* x4, const OuterPair& p, Lanes4& s) {
  Lanes4 a, b, offset;
  load4(x4 + 4 * p.i, a), load4(x4 + 4 * p.j, b), load4(&p.ox, offset);  // (ox, oy, oz, 0)
  s = (b - a + offset) * (b - a + offset);
}
// Four vectors of squares -> their four sums, each in fixed_sum()'s order (s[0] + s[1]) + (s[2] + s[3]).
__attribute__((always_inline)) inline void sum_lanes(const Lanes4& s0, const Lanes4& s1, const Lanes4& s2,
                                                     const Lanes4& s3, double* out) {
  Lanes4 a, b, u01, u23;
  shuffle4<0, 4, 2, 6>(s0, s1, a), shuffle4<1, 5, 3, 7>(s0, s1, b), u01 = a + b;  // (s0 01, s1 01, s0 23, s1 23)
  shuffle4<0, 4, 2, 6>(s2, s3, a), shuffle4<1, 5, 3, 7>(s2, s3, b), u23 = a + b;
  shuffle4<0, 1, 4, 5>(u01, u23, a), shuffle4<2, 3, 6, 7>(u01, u23, b);
  store4(out, a + b);
}
template <class Pair>
__attribute__((always_inline)) inline void squared_distances(const Pair* pairs, size_t count, const double* x4,
                                                             double* r2) {
  size_t k = 0;
  for (; k + 4 <= count; k += 4) {
    Lanes4 s0, s1, s2, s3;
    squared(x4, pairs[k], s0), squared(x4, pairs[k + 1], s1), squared(x4, pairs[k + 2], s2),
        squared(x4, pairs[k + 3], s3);
    sum_lanes(s0, s1, s2, s3, r2 + k);
  }
  for (; k < count; ++k) {
    Lanes4 s;
    squared(x4, pairs[k], s);
    r2[k] = fixed_sum(s);
  }
}
// x (three numbers per sphere) -> x4 (four, the fourth 0), four spheres per round: three
// vector loads, five shuffles, four stores.
SJ_VECTOR_CLONES void pad_positions(const double* x, size_t n, double* x4) {
  const Lanes4 zero = {0, 0, 0, 0};
  size_t i = 0;
  for (; i + 4 <= n; i += 4) {
    Lanes4 a, b, c;  // (x0 y0 z0 x1), (y1 z1 x2 y2), (z2 x3 y3 z3)
    load4(x + 3 * i, a), load4(x + 3 * i + 4, b), load4(x + 3 * i + 8, c);
    Lanes4 t, u;
    shuffle4<0, 1, 2, 4>(a, zero, t);
    store4(x4 + 4 * i, t);
    shuffle4<3, 4, 5, 4>(a, b, u), shuffle4<0, 1, 2, 4>(u, zero, t);
    store4(x4 + 4 * i + 4, t);
    shuffle4<2, 3, 4, 4>(b, c, u), shuffle4<0, 1, 2, 4>(u, zero, t);
    store4(x4 + 4 * i + 8, t);
    shuffle4<1, 2, 3, 4>(c, zero, t);
    store4(x4 + 4 * i + 12, t);
  }
  for (; i < n; ++i)
    x4[4 * i] = x[3 * i], x4[4 * i + 1] = x[3 * i + 1], x4[4 * i + 2] = x[3 * i + 2], x4[4 * i + 3] = 0;
}
SJ_VECTOR_CLONES void inner_r2(const InnerPair* pairs, size_t count, const double* x4, double* r2) {
  squared_distances(pairs, count, x4, r2);
}
SJ_VECTOR_CLONES void outer_r2(const OuterPair* pairs, size_t count, const double* x4, double* r2) {
  squared_distances(pairs, count, x4, r2);
}
}  // namespace

template <bool kMono>
double HarmonicSpheres::force_chunk(const double* x, double* f, size_t inner_begin, size_t inner_end,
                                    size_t outer_begin, size_t outer_end, Scratch& sc) const {
  // Three passes. Most listed pairs are not in contact, and which ones are is irregular:
  // a branch on r < sigma is mispredicted about once per contact, and the contact work
  // (a square root and a division) would sit behind it. Pass 1 computes r^2 of every listed
  // pair (four at a time) and appends the overlapping pairs' indices without a branch;
  // pass 2 evaluates the contact law on them in vector lanes (harmonic_batch); pass 3 sums
  // energies and forces.
  const std::vector<InnerPair>& inner = list_.inner();
  const std::vector<OuterPair>& outer = list_.outer();
  const size_t listed = inner_end - inner_begin + outer_end - outer_begin + 1;
  sc.touching.resize(listed), sc.stiffness.resize(listed), sc.overlap.resize(listed);
  if (!kMono) sc.sigma.resize(listed);
  int* hit = sc.touching.data();
  double* hit_sigma = sc.sigma.data();
  size_t m = 0;
  const double sigma0 = diameter_[0], inv_sigma0 = 1 / sigma0, sigma0_2 = sigma0 * sigma0;
  auto found = [&](size_t k, int i, int j, double r2) {
    double sigma2 = sigma0_2;
    if (!kMono) {
      const double sg = 0.5 * (diameter_[(size_t)i] + diameter_[(size_t)j]);
      hit_sigma[m] = sg;
      sigma2 = sg * sg;
    }
    hit[m] = (int)k;
    m += r2 < sigma2;
  };
  // r^2 of every listed pair: the inner pairs', then the outer pairs'.
  std::vector<double>& pair_r2 = sc.listed_r2;
  const size_t n_inner = inner_end - inner_begin;
  pair_r2.resize(n_inner + outer_end - outer_begin);
  double* inner_r2s = pair_r2.data();
  double* outer_r2s = pair_r2.data() + n_inner;
  inner_r2(inner.data() + inner_begin, n_inner, padded_.data(), inner_r2s);
  for (size_t k = inner_begin; k < inner_end; ++k) found(k, inner[k].i, inner[k].j, inner_r2s[k - inner_begin]);
  const size_t m_inner = m;
  outer_r2(outer.data() + outer_begin, outer_end - outer_begin, padded_.data(), outer_r2s);
  for (size_t k = outer_begin; k < outer_end; ++k) found(k, outer[k].i, outer[k].j, outer_r2s[k - outer_begin]);
  sc.touching_inner = m_inner, sc.touching_all = m;
  harmonic_batch(m_inner, hit, inner_begin, inner_r2s, kMono ? nullptr : hit_sigma, inv_sigma0, law_,
                 sc.stiffness.data(), sc.overlap.data());
  harmonic_batch(m - m_inner, hit + m_inner, outer_begin, outer_r2s, kMono ? nullptr : hit_sigma + m_inner, inv_sigma0,
                 law_, sc.stiffness.data() + m_inner, sc.overlap.data() + m_inner);
  std::fill(f, f + 3 * n_, 0.0);
  double energy = 0;
  const double* stiffness = sc.stiffness.data();
  const double* overlap = sc.overlap.data();
  auto pair = [&](size_t c, int i, int j, double dx, double dy, double dz) {
    energy += law_.energy(overlap[c]);
    const double k = stiffness[c];
    double* fi = f + 3 * i;
    double* fj = f + 3 * j;
    fj[0] += k * dx, fj[1] += k * dy, fj[2] += k * dz;
    fi[0] -= k * dx, fi[1] -= k * dy, fi[2] -= k * dz;
  };
  for (size_t c = 0; c < m_inner; ++c) {
    const InnerPair& p = inner[(size_t)hit[c]];
    const double* xi = x + 3 * p.i;
    const double* xj = x + 3 * p.j;
    pair(c, p.i, p.j, xj[0] - xi[0], xj[1] - xi[1], xj[2] - xi[2]);
  }
  for (size_t c = m_inner; c < m; ++c) {
    const OuterPair& p = outer[(size_t)hit[c]];
    const double* xi = x + 3 * p.i;
    const double* xj = x + 3 * p.j;
    pair(c, p.i, p.j, xj[0] - xi[0] + p.ox, xj[1] - xi[1] + p.oy, xj[2] - xi[2] + p.oz);
  }
  return energy;
}

template <bool kMono>
double HarmonicSpheres::force_loop(const double* x, double* f) {
  const std::vector<InnerPair>& inner = list_.inner();
  const std::vector<OuterPair>& outer = list_.outer();
  padded_.resize(4 * n_);
  pad_positions(x, n_, padded_.data());
  if (!pool_) return force_chunk<kMono>(x, f, 0, inner.size(), 0, outer.size(), scratch_[0]);
  // Thread t takes the pairs whose first sphere is in its slice of indices. The lists are
  // sorted by i, so the slices are contiguous, and they do not depend on which skin pairs
  // happen to be listed: the result is the same whenever the list was built.
  const int threads = pool_->threads();
  std::vector<size_t> ib((size_t)threads + 1), ob((size_t)threads + 1);
  for (int t = 0; t <= threads; ++t) {
    const int first = (int)((long)n_ * t / threads);
    ib[(size_t)t] = (size_t)(std::lower_bound(inner.begin(), inner.end(), first,
                                              [](const InnerPair& p, int v) { return p.i < v; }) -
                             inner.begin());
    ob[(size_t)t] = (size_t)(std::lower_bound(outer.begin(), outer.end(), first,
                                              [](const OuterPair& p, int v) { return p.i < v; }) -
                             outer.begin());
  }
  pool_->run([&](int t) {
    Scratch& sc = scratch_[(size_t)t];
    double* out = t == 0 ? f : sc.force.data();
    sc.energy = force_chunk<kMono>(x, out, ib[(size_t)t], ib[(size_t)t + 1], ob[(size_t)t], ob[(size_t)t + 1], sc);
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
    const double inv_sigma = 1 / sigma;
    const double k = law_.evaluate(r2, inv_sigma, m.energy);
    w -= k * d * d.transpose();  // v'(r)/r = -k
    f2 += k * k * r2;
    m.max_overlap = std::max(m.max_overlap, HarmonicLaw::overlap(std::sqrt(r2), inv_sigma));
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
    const double inv_sigma = 1 / sigma;
    c.force.push_back(law_.force(HarmonicLaw::overlap(r, inv_sigma), inv_sigma));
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
    const Mat3 k = (law_.curvature(1 / sigma) / r2) * d * d.transpose();  // v'' n n^T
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
    const double stiffness = law_.curvature(inv_sigma);                                        // v''
    const double tension = -law_.stiffness(HarmonicLaw::overlap(r, inv_sigma), inv_sigma, r);  // v'/r < 0: compressed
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
