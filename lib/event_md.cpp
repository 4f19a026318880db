#include "event_md.hpp"

#include "errors.hpp"
#include "random.hpp"

#include <algorithm>
#include <cmath>

namespace sj {

namespace {
enum Horizon { kNone = 0, kListsExpire, kScaleStop, kTimeStop, kSelfContact };

// The exact lattice vector H n nearest to a Cartesian vector that should be one.
Vec3 lattice_vector(const Box& box, const Vec3& approx) {
  const Vec3 s = box.fractional(approx);
  return box.image(Int3((int)std::lround(s[0]), (int)std::lround(s[1]), (int)std::lround(s[2])));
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
  for (double d : d0_) d0_mean_ += d, d0_max_ = std::max(d0_max_, d);
  d0_mean_ /= n_;
  monodisperse_ = std::all_of(d0_.begin(), d0_.end(), [&](double d) { return d == d0_[0]; });
  k_ = 2 * opt_.rate / d0_mean_;  // d<D>/dt = 2 g v_rms with v_rms = 1

  sp_.resize((size_t)n_);
  centre_.resize((size_t)n_);
  moved_.assign((size_t)n_, Vec3::Zero());
  event_.resize((size_t)n_);
  nb_.resize((size_t)n_);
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
      p.v = Vec3(rng.normal(), rng.normal(), rng.normal());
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
  delta_ = shell_radius(recent_pressure_);
  // Lists stay valid while the diameters grow by the relative margin delta / D.
  s_list_ = k_ > 0 ? s_base_ * (1 + delta_ / (d0_mean_ * s_base_)) : s_base_;
  grid_ = std::make_unique<CellGrid>(box_, d0_max_ * s_list_ + 2 * delta_);
  for (int i = 0; i < n_; ++i) centre_[(size_t)i] = sp_[(size_t)i].r, nb_[(size_t)i].clear();
  grid_->assign(centre_);
  grid_->for_each_pair([&](int i, int j, const Int3& shift, const Vec3&, double r2) {
    if (i == j) return;  // own images: the self-contact scale, not a collision partner
    const double sigma0 = 0.5 * (d0_[(size_t)i] + d0_[(size_t)j]);
    const double cut = sigma0 * s_list_ + 2 * delta_;
    if (r2 >= cut * cut) return;
    const Vec3 s = box_.image(shift);
    nb_[(size_t)i].push_back({s, j});
    nb_[(size_t)j].push_back({-s, i});
  });
  ++rebuilds_;
  update_horizon();
  predict_all();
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
  for (const Neighbour& e : nb_[(size_t)i]) {
    auto& list = nb_[(size_t)e.j];
    list.erase(std::remove_if(list.begin(), list.end(), [&](const Neighbour& x) { return x.j == i; }), list.end());
  }
  nb_[(size_t)i].clear();
  centre_[(size_t)i] = p.r;
  grid_->update(i, p.r);
  grid_->for_each_near(p.r, i, [&](int j, const Vec3& d, double r2) {
    const double sigma0 = 0.5 * (d0_[(size_t)i] + d0_[(size_t)j]);
    const double cut = sigma0 * s_list_ + 2 * delta_;
    if (r2 >= cut * cut) return;
    // d is the image of j's centre seen from p.r; the same shift applies to j's position.
    const Vec3 shift = lattice_vector(box_, p.r + d - centre_[(size_t)j]);
    nb_[(size_t)i].push_back({shift, j});
    nb_[(size_t)j].push_back({-shift, i});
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
  double best = shell_exit_time(p.r - centre_[(size_t)i], p.v, delta_);
  const double s_now = scale_at(t_);
  const auto& list = nb_[(size_t)i];
  const double d0_i = d0_[(size_t)i];
  int chosen = -1;
  // collision_time() written out without unpredictable branches: most candidates are
  // decided by comparisons that go either way at random, so every candidate's root is
  // computed and the non-events masked out (sqrt and division pipeline well; mispredicted
  // branches do not).
  for (size_t k = 0; k < list.size(); ++k) {
    const Neighbour& e = list[k];
    const Sphere& q = sp_[(size_t)e.j];
    const double dt = t_ - q.t;
    const Vec3 dr = q.r + q.v * dt + e.shift - p.r;
    const Vec3 dv = q.v - p.v;
    const double sigma0 = monodisperse_ ? d0_i : 0.5 * (d0_i + d0_[(size_t)e.j]);
    const double sigma = sigma0 * s_now, a = sigma0 * k_;
    const double b = dr.dot(dv) - sigma * a;
    const double A = dv.squaredNorm() - a * a;
    const double C = dr.squaredNorm() - sigma * sigma;
    double tc;
    if (C > 0) {
      const double D = b * b - A * C;
      const double root = C / (-b + std::sqrt(std::fabs(D)));
      const bool event = (b < 0 || A < 0) & (D >= 0);
      tc = event ? root : kNoEvent;
    } else {
      tc = collision_time(dr, dv, sigma, a);  // touching by round-off: rare
    }
    const bool better = tc < best;
    best = better ? tc : best;
    chosen = better ? (int)k : chosen;
  }
  ev.partner = -1;
  if (chosen >= 0) {
    const Neighbour& e = list[(size_t)chosen];
    ev.partner = e.j;
    ev.shift = e.shift;
    ev.partner_count = sp_[(size_t)e.j].count;
  }
  return best;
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
  const Vec3 dr = q.r + ev.shift - p.r;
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
  if (on_collision) on_collision({total_time(), i, j, impulse});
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
      limit_ = horizon_kind_ == kScaleStop ? RunLimit::scale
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
    if (kinetic_ > kinetic_target_ * (1 + opt_.temperature_tol)) rescale_velocities();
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
    out[(size_t)i] = r - box_.image(Int3((int)std::floor(s[0]), (int)std::floor(s[1]), (int)std::floor(s[2])));
  }
  return out;
}

Positions EventMD::velocities() const {
  Positions out((size_t)n_);
  for (int i = 0; i < n_; ++i) out[(size_t)i] = sp_[(size_t)i].v;
  return out;
}

std::vector<double> EventMD::diameters() const {
  std::vector<double> d(d0_);
  const double s = scale();
  for (double& x : d) x *= s;
  return d;
}

double EventMD::packing_fraction() const {
  double v = 0;
  for (double d : d0_) v += d * d * d;
  const double s = scale();
  return M_PI / 6 * v * s * s * s / box_.volume();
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

double EventMD::min_contact_ratio() const {
  double best = kNoEvent;
  const double s = scale();
  for (int i = 0; i < n_; ++i) {
    const Sphere& p = sp_[(size_t)i];
    const Vec3 ri = p.r + p.v * (t_ - p.t);
    for (const Neighbour& e : nb_[(size_t)i]) {
      const Sphere& q = sp_[(size_t)e.j];
      const Vec3 d = q.r + q.v * (t_ - q.t) + e.shift - ri;
      best = std::min(best, d.norm() / (0.5 * (d0_[(size_t)i] + d0_[(size_t)e.j]) * s));
    }
  }
  return best;
}

double EventMD::mean_neighbours() const {
  size_t total = 0;
  for (const auto& l : nb_) total += l.size();
  return (double)total / n_;
}

}  // namespace sj
