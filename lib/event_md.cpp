#include "event_md.hpp"

#include <algorithm>
#include <cmath>

#include "errors.hpp"
#include "random.hpp"
#include "simd.hpp"

namespace sj {

namespace {
enum Horizon { kNone = 0, kListsExpire, kScaleStop, kTimeStop, kSelfContact };

// The integer n of the lattice vector H n nearest to a Cartesian vector that should be one.
Int3 lattice_index(const Box& box, const Vec3& approx) {
  const Vec3 s = box.fractional(approx);
  return Int3((int)std::lround(s[0]), (int)std::lround(s[1]), (int)std::lround(s[2]));
}

// collision_time() for pairs touching by round-off, out of line: keeps the hot loop short.
[[gnu::noinline]] double touching_time(const Vec3& dr, const Vec3& dv, double sigma, double a) {
  return collision_time(dr, dv, sigma, a);
}

// Morton (Z-order) key of a cell: the bits of x, y, z interleaved (10 bits each), so
// cells close in space are mostly close in the key at every scale.
uint32_t morton_key(uint32_t x, uint32_t y, uint32_t z) {
  auto spread = [](uint32_t v) {  // bit k of v to bit 3k
    v &= 0x3ff;
    v = (v | (v << 16)) & 0x030000ff;
    v = (v | (v << 8)) & 0x0300f00f;
    v = (v | (v << 4)) & 0x030c30c3;
    v = (v | (v << 2)) & 0x09249249;
    return v;
  };
  return spread(x) | (spread(y) << 1) | (spread(z) << 2);
}

// Length of the shortest non-zero lattice vector (a sphere meets its own image there).
double shortest_lattice_vector(const Box& box) {
  const Box r = box.reduced();
  double best = kNoEvent;
  for (int a = -2; a <= 2; ++a)
    for (int b = -2; b <= 2; ++b)
      for (int c = -2; c <= 2; ++c)
        if (a || b || c) best = std::min(best, r.image(Int3(a, b, c)).norm());
  return best;
}
}  // namespace

RescaleSchedule parse_rescale_schedule(const std::string& name) {
  if (name == "heating") return RescaleSchedule::heating;
  if (name == "cycle") return RescaleSchedule::cycle;
  throw UsageError("--rescale must be heating or cycle, not '" + name + "'");
}

const char* schedule_name(RescaleSchedule s) { return s == RescaleSchedule::cycle ? "cycle" : "heating"; }

EventMD::EventMD(const Box& box, const Positions& position, const std::vector<double>& diameter,
                 const Positions& velocity, const EventMDOptions& options, uint64_t seed)
    : n_((int)position.size()), box_(box), opt_(options), d0_(diameter) {
  if (n_ == 0 || diameter.size() != position.size())
    throw InternalError("EventMD: positions and diameters must be non-empty and of equal size");
  if (!velocity.empty() && velocity.size() != position.size())
    throw InternalError("EventMD: velocity count differs from N");
  if (!(opt_.rate >= 0) || !std::isfinite(opt_.rate)) throw UsageError("the growth rate must be finite and >= 0");
  d0_mean_ = 0;
  d0_max_ = 0;
  for (double d : d0_) d0_mean_ += d, d0_max_ = std::max(d0_max_, d), d0_cube_sum_ += d * d * d;
  d0_mean_ /= n_;
  id_.resize((size_t)n_);
  for (int i = 0; i < n_; ++i) id_[(size_t)i] = i;
  monodisperse_ = std::all_of(d0_.begin(), d0_.end(), [&](double d) { return d == d0_[0]; });
  k_ = 2 * opt_.rate / d0_mean_;  // d<D>/dt = 2 g v_rms with v_rms = 1

  sp_.resize((size_t)n_);
  centre_.resize((size_t)n_);
  moved_.assign((size_t)n_, Vec3::Zero());
  event_.resize((size_t)n_);
  nbn_.assign((size_t)n_, 0);
  shift_lookup_.assign((size_t)((2 * kShiftRange + 1) * (2 * kShiftRange + 1) * (2 * kShiftRange + 1)), -1);
  queue_.resize(n_);
  Vec3 total = Vec3::Zero();
  for (int i = 0; i < n_; ++i) {
    Sphere& p = sp_[(size_t)i];
    p.r = position[(size_t)i];
    p.t = 0;
    p.count = 0;
    if (!velocity.empty()) {
      p.v = velocity[(size_t)i];
    } else {
      Rng rng(seed, "ls-velocities", (uint64_t)i);
      // Drawn in sequence: the order in which a call's arguments are evaluated is unspecified
      // (GCC: last first, Clang: first first), so three draws as arguments gave the two
      // compilers different velocities. z, y, x is the order of the GCC builds before.
      const double vz = rng.normal(), vy = rng.normal(), vx = rng.normal();
      p.v = Vec3(vx, vy, vz);
    }
    total += p.v;
  }
  // Zero total momentum, v_rms = 1 (a single sphere keeps v = 0: it has no frame to move in).
  double v2 = 0;
  for (Sphere& p : sp_) p.v -= total / n_, v2 += p.v.squaredNorm();
  if (v2 > 0)
    for (Sphere& p : sp_) p.v *= std::sqrt(n_ / v2);
  kinetic_target_ = 0.5 * n_;
  kinetic_ = kinetic_energy();
  until_shell_check_ = std::max(1, n_ / 2);
  until_rescale_ = std::max(1, n_ / 2);
  self_scale_ = shortest_lattice_vector(box_) / d0_max_;
  if (self_scale_ <= 1)
    throw DataError("", "the box is narrower than a sphere: spheres overlap their own periodic images");
  rebuild();
}

double EventMD::shell_radius(double z) const {
  const double d_now = d0_mean_ * s_base_;
  if (opt_.shell > 0) return opt_.shell * d_now;
  // A shell of about the mean free path, which kinetic theory puts at ~0.47 D / (Z - 1)
  // and which also tracks the cage size of a dense glass (~3 D / Z): a sphere then leaves
  // its shell every few collisions while its list stays short. Bounded below so that
  // rattlers in a jammed packing stay in their shells, above so a dilute fluid does not
  // list half the box. (Measured at N = 2000, phi = 0.45: 2 x faster than a shell of a
  // tenth of this, whose relists dominated.)
  if (!(z > 1)) {
    // No collisions yet: Carnahan-Starling at the current density (capped at high phi).
    const double phi = std::min(packing_fraction(), 0.55);
    z = (1 + phi + phi * phi - phi * phi * phi) / std::pow(1 - phi, 3);
  }
  return d_now * std::clamp(kShellFactor / (z - 1), kShellMin, kShellMax);
}

void EventMD::check_shell() {
  until_shell_check_ = std::max(1, n_ / 2);
  if (kinetic_sum_ > 0) recent_pressure_ = 1 + virial_sum_ / (2 * kinetic_sum_);
  virial_sum_ = kinetic_sum_ = 0;
  // Compression raises the pressure: once the shell is more than twice what it should
  // be, lists are longer than needed, and a rebuild with a smaller shell pays for itself.
  if (opt_.shell <= 0 && shell_radius(recent_pressure_) < 0.5 * delta_) rebuild();
}

void EventMD::synchronise() {
  for (int i = 0; i < n_; ++i) advance(sp_[(size_t)i], i);
  t_offset_ += t_;
  s_base_ = scale_at(t_);
  t_ = 0;
  for (Sphere& p : sp_) p.t = 0;
  kinetic_ = kinetic_energy();  // no drift of the running sum over millions of collisions
  update_horizon();
}

void EventMD::update_horizon() {
  horizon_ = kNoEvent;
  horizon_kind_ = kNone;
  auto consider = [&](double t, int kind) {
    if (t < horizon_) horizon_ = std::max(t, 0.0), horizon_kind_ = kind;
  };
  if (k_ > 0) {
    consider((s_list_ - s_base_) / k_, kListsExpire);
    if (s_stop_ > 0) consider((s_stop_ - s_base_) / k_, kScaleStop);
    if (std::isfinite(self_scale_)) consider((self_scale_ - s_base_) / k_, kSelfContact);
  }
  if (t_stop_ > 0) consider(t_stop_ - t_offset_, kTimeStop);
}

void EventMD::rebuild() {
  synchronise();
  for (Sphere& p : sp_) {  // back into the primary cell, by exact lattice vectors
    const Vec3 s = box_.fractional(p.r);
    p.r -= box_.image(Int3((int)std::floor(s[0]), (int)std::floor(s[1]), (int)std::floor(s[2])));
  }
  sort_spatially();
  delta_ = shell_radius(recent_pressure_);
  // Lists stay valid while the diameters grow by the relative margin delta / D.
  s_list_ = k_ > 0 ? s_base_ * (1 + delta_ / (d0_mean_ * s_base_)) : s_base_;
  grid_ = std::make_unique<CellGrid>(box_, d0_max_ * s_list_ + 2 * delta_);
  for (int i = 0; i < n_; ++i) centre_[(size_t)i] = sp_[(size_t)i].r;
  grid_->assign(centre_);
  shift_.clear();
  shift_key_.clear();
  std::fill(shift_lookup_.begin(), shift_lookup_.end(), -1);
  shift_index(Int3::Zero());  // index 0: no shift
  // Pairs first, then the lists laid out with room for the relists to come.
  struct Pair {
    int i, j, shift_ij, shift_ji;
  };
  std::vector<Pair> pairs;
  std::vector<int> count((size_t)n_, 0);
  grid_->for_each_pair([&](int i, int j, const Int3& shift, const Vec3&, double r2) {
    if (i == j) return;  // own images: the self-contact scale, not a collision partner
    const double sigma0 = 0.5 * (d0_[(size_t)i] + d0_[(size_t)j]);
    const double cut = sigma0 * s_list_ + 2 * delta_;
    if (r2 >= cut * cut) return;
    pairs.push_back({i, j, shift_index(shift), shift_index(Int3(-shift))});
    ++count[(size_t)i], ++count[(size_t)j];
  });
  const int most = n_ > 0 ? *std::max_element(count.begin(), count.end()) : 0;
  cap_ = 0;
  nbr_.clear();
  std::fill(nbn_.begin(), nbn_.end(), 0);
  set_capacity(most + most / 2 + 2);
  for (const Pair& q : pairs) add_neighbour(q.i, q.j, q.shift_ij), add_neighbour(q.j, q.i, q.shift_ji);
  ++rebuilds_;
  update_horizon();
  predict_all();
}

void EventMD::sort_spatially() {
  // Cells of about one mean diameter in fractional coordinates (any tilt), visited in
  // Morton order; within a cell the current order is kept (stable sort: deterministic).
  const Vec3 w = box_.perpendicular_widths();
  const double cell = d0_mean_ * s_base_;
  int m[3];
  for (int a = 0; a < 3; ++a) m[a] = std::clamp((int)(w[a] / cell), 1, 1024);
  std::vector<uint32_t> key((size_t)n_);
  for (int i = 0; i < n_; ++i) {
    const Vec3 f = box_.fractional(sp_[(size_t)i].r);
    uint32_t c[3];
    for (int a = 0; a < 3; ++a) c[a] = (uint32_t)std::clamp((int)(f[a] * m[a]), 0, m[a] - 1);
    key[(size_t)i] = morton_key(c[0], c[1], c[2]);
  }
  std::vector<int> order((size_t)n_);
  for (int i = 0; i < n_; ++i) order[(size_t)i] = i;
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return key[(size_t)a] < key[(size_t)b]; });
  auto permute = [&](auto& v) {
    std::remove_reference_t<decltype(v)> out(v.size());
    for (size_t k = 0; k < order.size(); ++k) out[k] = v[(size_t)order[k]];
    v.swap(out);
  };
  permute(sp_);
  permute(d0_);
  permute(moved_);
  permute(id_);
  // Events, lists, cell grid and queue are all rebuilt by the caller.
}

int EventMD::shift_index(const Int3& n) {
  const int R = kShiftRange, w = 2 * R + 1;
  int* slot = nullptr;
  if (n.cwiseAbs().maxCoeff() <= R) {
    slot = &shift_lookup_[(size_t)(((n[2] + R) * w + n[1] + R) * w + n[0] + R)];
    if (*slot >= 0) return *slot;
  } else {  // large shifts (tiny or very tilted boxes): a linear search of the few in use
    for (size_t k = 0; k < shift_key_.size(); ++k)
      if (shift_key_[k] == n) return (int)k;
  }
  shift_key_.push_back(n);
  shift_.push_back(box_.image(n));
  if (slot) *slot = (int)shift_.size() - 1;
  return (int)shift_.size() - 1;
}

void EventMD::set_capacity(int cap) {
  std::vector<Neighbour> grown((size_t)n_ * (size_t)cap);
  if (cap_ > 0)
    for (int i = 0; i < n_; ++i) std::copy(list_begin(i), list_end(i), grown.begin() + (ptrdiff_t)i * cap);
  nbr_.swap(grown);
  cap_ = cap;
}

void EventMD::add_neighbour(int i, int j, int shift) {
  if (nbn_[(size_t)i] == cap_) set_capacity(2 * cap_);  // rare: a crowded relist
  nbr_[(size_t)i * (size_t)cap_ + (size_t)nbn_[(size_t)i]++] = {j, shift};
}

void EventMD::remove_neighbour(int i, int j) {  // every image of j, order kept
  Neighbour* b = &nbr_[(size_t)i * (size_t)cap_];
  Neighbour* e = std::remove_if(b, b + nbn_[(size_t)i], [&](const Neighbour& x) { return x.j == j; });
  nbn_[(size_t)i] = (int)(e - b);
}

void EventMD::relist(int i) {
  Sphere& p = sp_[(size_t)i];
  advance(p, i);
  // Keep coordinates small: wrap this sphere by an exact lattice vector. Its list is
  // rebuilt below and its old neighbours forget it; events of others that name it as
  // partner carry a shift in its old frame, so they are made stale by bumping its counter
  // (they are re-predicted when they come up, before the collision they stood for).
  const Vec3 s = box_.fractional(p.r);
  const Int3 cell((int)std::floor(s[0]), (int)std::floor(s[1]), (int)std::floor(s[2]));
  if (cell != Int3::Zero()) p.r -= box_.image(cell), ++p.count;
  for (const Neighbour* e = list_begin(i); e != list_end(i); ++e) remove_neighbour(e->j, i);
  nbn_[(size_t)i] = 0;
  centre_[(size_t)i] = p.r;
  grid_->update(i, p.r);
  grid_->for_each_near(p.r, i, [&](int j, const Vec3& d, double r2) {
    const double sigma0 = 0.5 * (d0_[(size_t)i] + d0_[(size_t)j]);
    const double cut = sigma0 * s_list_ + 2 * delta_;
    if (r2 >= cut * cut) return;
    // d is the image of j's centre seen from p.r; the same shift applies to j's position.
    const Int3 shift = lattice_index(box_, p.r + d - centre_[(size_t)j]);
    add_neighbour(i, j, shift_index(shift));
    add_neighbour(j, i, shift_index(Int3(-shift)));
  });
  ++relists_;
  predict(i);
}

void EventMD::rescale_velocities() {
  synchronise();
  if (kinetic_ > 0) {
    const double f = std::sqrt(kinetic_target_ / kinetic_);
    for (Sphere& p : sp_) p.v *= f;
  }
  kinetic_ = kinetic_energy();
  ++rescales_;
  predict_all();
}

double EventMD::predict_time(int i, Event& ev) const {
  const Sphere& p = sp_[(size_t)i];
  const double exit = shell_exit_time(p.r - centre_[(size_t)i], p.v, delta_);
  const int chosen = monodisperse_ ? earliest_collision<true>(i, exit) : earliest_collision<false>(i, exit);
  ev.partner = -1;
  if (chosen < 0) return exit;
  const Neighbour& e = list_begin(i)[chosen];
  ev.partner = e.j;
  ev.shift = e.shift;
  ev.partner_count = sp_[(size_t)e.j].count;
  return pair_time_;
}

namespace {
// The collision roots of a batch of candidates from their b = dr.dv - sigma a, A = |dv|^2 -
// a^2 and C = |dr|^2 - sigma^2: t = C / (-b + sqrt|b^2 - A C|) where the pair approaches (b <
// 0 or A < 0) and the discriminant is not negative, else kNoEvent. In vector lanes (the
// square root and the division dominate a candidate's cost); lane for lane the scalar
// arithmetic, so the roots are bitwise those of one candidate at a time.
SJ_VECTOR_CLONES void collision_roots(size_t m, const double* b, const double* A, const double* C, double* t) {
#pragma omp simd
  for (size_t k = 0; k < m; ++k) {
    const double D = b[k] * b[k] - A[k] * C[k];
    const double root = C[k] / (-b[k] + std::sqrt(std::fabs(D)));
    const bool event = ((b[k] < 0) | (A[k] < 0)) & (D >= 0);
    t[k] = event ? root : kNoEvent;
  }
}
}  // namespace

// The list entry of sphere i's earliest collision if before `best` (its time in
// pair_time_), else -1. Monodisperse: the contact distance and its growth are the same for
// every pair, so they are computed once per sphere rather than once per candidate. Three
// passes without unpredictable branches (most candidates are decided by comparisons that go
// either way at random): each candidate's b, A, C; their roots in vector lanes; the earliest.
template <bool kMono>
int EventMD::earliest_collision(int i, double best) const {
  const Sphere& p = sp_[(size_t)i];
  const double s_now = scale_at(t_);
  const Neighbour* list = list_begin(i);
  const size_t len = (size_t)nbn_[(size_t)i];
  const double d0_i = d0_[(size_t)i];
  const double sigma_i = d0_i * s_now, a_i = d0_i * k_;
  const double sa_i = sigma_i * a_i, aa_i = a_i * a_i, ss_i = sigma_i * sigma_i;
  if (roots_.size() < 4 * len) roots_.resize(4 * len);
  double *bs = roots_.data(), *As = bs + len, *Cs = As + len, *ts = Cs + len;
  auto geometry = [&](size_t k, Vec3& dr, Vec3& dv, double& sigma, double& a) {
    const Neighbour& e = list[k];
    const Sphere& q = sp_[(size_t)e.j];
    const double dt = t_ - q.t;
    dr = q.r + q.v * dt + shift_[(size_t)e.shift] - p.r;
    dv = q.v - p.v;
    sigma = sigma_i, a = a_i;
    if (!kMono) {
      const double sigma0 = 0.5 * (d0_i + d0_[(size_t)e.j]);
      sigma = sigma0 * s_now, a = sigma0 * k_;
    }
  };
  bool touching = false;  // some C <= 0: a pair touching by round-off (rare)
  for (size_t k = 0; k < len; ++k) {
    Vec3 dr, dv;
    double sigma, a;
    geometry(k, dr, dv, sigma, a);
    double sa = sa_i, aa = aa_i, ss = ss_i;
    if (!kMono) sa = sigma * a, aa = a * a, ss = sigma * sigma;
    bs[k] = dr.dot(dv) - sa;
    As[k] = dv.squaredNorm() - aa;
    Cs[k] = dr.squaredNorm() - ss;
    touching |= !(Cs[k] > 0);
  }
  collision_roots(len, bs, As, Cs, ts);
  if (__builtin_expect(touching, 0)) {
    for (size_t k = 0; k < len; ++k) {
      if (Cs[k] > 0) continue;
      Vec3 dr, dv;
      double sigma, a;
      geometry(k, dr, dv, sigma, a);
      ts[k] = touching_time(dr, dv, sigma, a);
    }
  }
  int chosen = -1;
  for (size_t k = 0; k < len; ++k) {
    const bool better = ts[k] < best;
    best = better ? ts[k] : best;
    chosen = better ? (int)k : chosen;
  }
  pair_time_ = best;
  return chosen;
}

void EventMD::predict_all() {
  std::vector<double> t((size_t)n_);
  for (int i = 0; i < n_; ++i) t[(size_t)i] = t_ + predict_time(i, event_[(size_t)i]);
  queue_.assign(t);
}

double EventMD::collide(int i) {
  const Event ev = event_[(size_t)i];
  const int j = ev.partner;
  Sphere& p = sp_[(size_t)i];
  Sphere& q = sp_[(size_t)j];
  advance(p, i);
  advance(q, j);
  const Vec3 dr = q.r + shift_[(size_t)ev.shift] - p.r;
  const double r = dr.norm();
  const Vec3 n = dr / r;
  const double sigma0 = 0.5 * (d0_[(size_t)i] + d0_[(size_t)j]);
  const double a = sigma0 * k_;
  const double vn = n.dot(q.v - p.v);
  // LS rule: normal relative velocity vn -> 2a - vn, i.e. impulse J = a - vn on each
  // (unit masses); the pair then separates at J in the frame of the growing surfaces.
  const double impulse = std::max(a - vn, kMinSeparation);
  p.v -= impulse * n;
  q.v += impulse * n;
  kinetic_ += impulse * (impulse + vn);
  ++p.count;
  ++q.count;
  ++collisions_;
  if (on_collision) on_collision({total_time(), id_[(size_t)i], id_[(size_t)j], impulse});
  predict(i);
  predict(j);
  return r * impulse;
}

WindowStats EventMD::run(long long collisions, double s_stop, double t_stop) {
  WindowStats w;
  w.s_start = scale();
  const double t_begin = total_time();
  const long long target = collisions_ + collisions;
  limit_ = RunLimit::none;
  s_stop_ = s_stop;
  t_stop_ = t_stop;
  update_horizon();
  while (collisions_ < target) {
    const int i = queue_.top();
    const double te = std::max(queue_.top_time(), t_);
    if (horizon_ <= te) {
      const double tg = std::max(horizon_, t_);
      w.kinetic_integral += kinetic_ * (tg - t_);
      t_ = tg;
      if (horizon_kind_ == kListsExpire) {
        rebuild();
        continue;
      }
      limit_ = horizon_kind_ == kScaleStop  ? RunLimit::scale
               : horizon_kind_ == kTimeStop ? RunLimit::time
                                            : RunLimit::self_contact;
      break;
    }
    w.kinetic_integral += kinetic_ * (te - t_);
    kinetic_sum_ += kinetic_ * (te - t_);
    t_ = te;
    const Event& ev = event_[(size_t)i];
    if (ev.partner < 0) {
      relist(i);
      continue;
    }
    if (sp_[(size_t)ev.partner].count != ev.partner_count) {  // the partner collided since
      ++stale_;
      advance(sp_[(size_t)i], i);
      predict(i);
      continue;
    }
    const double virial = collide(i);
    w.virial += virial;
    virial_sum_ += virial;
    if (--until_shell_check_ == 0) check_shell();
    if (opt_.rescale == RescaleSchedule::cycle) {
      if (--until_rescale_ == 0) {
        until_rescale_ = std::max(1, n_ / 2);
        if (k_ > 0) rescale_velocities();
      }
    } else if (kinetic_ > kinetic_target_ * (1 + opt_.temperature_tol)) {
      rescale_velocities();
    }
  }
  s_stop_ = t_stop_ = 0;
  update_horizon();
  w.collisions = collisions - (target - collisions_);
  w.time = total_time() - t_begin;
  w.s_end = scale();
  return w;
}

Positions EventMD::positions() const {
  Positions out((size_t)n_);
  for (int i = 0; i < n_; ++i) {
    const Sphere& p = sp_[(size_t)i];
    const Vec3 r = p.r + p.v * (t_ - p.t);
    const Vec3 s = box_.fractional(r);
    out[(size_t)id_[(size_t)i]] =
        r - box_.image(Int3((int)std::floor(s[0]), (int)std::floor(s[1]), (int)std::floor(s[2])));
  }
  return out;
}

Positions EventMD::velocities() const {
  Positions out((size_t)n_);
  for (int i = 0; i < n_; ++i) out[(size_t)id_[(size_t)i]] = sp_[(size_t)i].v;
  return out;
}

std::vector<double> EventMD::diameters() const {
  std::vector<double> d((size_t)n_);
  const double s = scale();
  for (int i = 0; i < n_; ++i) d[(size_t)id_[(size_t)i]] = d0_[(size_t)i] * s;
  return d;
}

double EventMD::packing_fraction() const {
  const double s = scale();  // the sum of d0^3 in input order, so phi does not depend on the sorting
  return M_PI / 6 * d0_cube_sum_ * s * s * s / box_.volume();
}

double EventMD::kinetic_energy() const {
  double k = 0;
  for (const Sphere& p : sp_) k += 0.5 * p.v.squaredNorm();
  return k;
}

Vec3 EventMD::momentum() const {
  Vec3 m = Vec3::Zero();
  for (const Sphere& p : sp_) m += p.v;
  return m;
}

double EventMD::max_displacement() const {
  double best = 0;
  for (int i = 0; i < n_; ++i) {
    const Sphere& p = sp_[(size_t)i];
    best = std::max(best, (moved_[(size_t)i] + p.v * (t_ - p.t)).norm());
  }
  return best;
}

double EventMD::mean_square_displacement() const {
  double sum = 0;
  for (int i = 0; i < n_; ++i) {
    const Sphere& p = sp_[(size_t)i];
    sum += (moved_[(size_t)i] + p.v * (t_ - p.t)).squaredNorm();
  }
  return sum / n_;
}

double EventMD::min_contact_ratio() const {
  double best = kNoEvent;
  const double s = scale();
  for (int i = 0; i < n_; ++i) {
    const Sphere& p = sp_[(size_t)i];
    const Vec3 ri = p.r + p.v * (t_ - p.t);
    for (const Neighbour* e = list_begin(i); e != list_end(i); ++e) {
      const Sphere& q = sp_[(size_t)e->j];
      const Vec3 d = q.r + q.v * (t_ - q.t) + shift_[(size_t)e->shift] - ri;
      best = std::min(best, d.norm() / (0.5 * (d0_[(size_t)i] + d0_[(size_t)e->j]) * s));
    }
  }
  return best;
}

double EventMD::mean_neighbours() const {
  size_t total = 0;
  for (int c : nbn_) total += (size_t)c;
  return (double)total / n_;
}

}  // namespace sj
