#include "dem.hpp"

#include "errors.hpp"
#include "neighbors.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace sj {

namespace {

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(4);
  s << v;
  return s.str();
}

bool pair_less(int ai, int aj, const Int3& as, int bi, int bj, const Int3& bs) {
  if (ai != bi) return ai < bi;
  if (aj != bj) return aj < bj;
  return std::lexicographical_compare(as.data(), as.data() + 3, bs.data(), bs.data() + 3);
}

// Spectral radius of the integrator's one-step map for x'' = -w^2 x - c x'. The state is
// (x, v, a): the force of a step was computed with the predicted velocity, not with v.
double spectral_radius(double w2, double c, double h) {
  Eigen::Matrix3d m;
  for (int col = 0; col < 3; ++col) {
    const double x = col == 0, v = col == 1, a = col == 2;
    const double vh = v + 0.5 * h * a, x1 = x + h * vh, vp = vh + 0.5 * h * a;
    const double a1 = -w2 * x1 - c * vp;
    m(0, col) = x1, m(1, col) = vh + 0.5 * h * a1, m(2, col) = a1;
  }
  return m.eigenvalues().cwiseAbs().maxCoeff();
}

}  // namespace

std::string normal_force_name(bool clip_normal) { return clip_normal ? "clipped" : "linear"; }

std::string sliding_rule_name(SlidingRule r) { return r == SlidingRule::Lammps ? "lammps" : "cap"; }

SlidingRule sliding_rule(const std::string& name) {
  if (name == "cap") return SlidingRule::Cap;
  if (name == "lammps") return SlidingRule::Lammps;
  throw UsageError("--sliding must be cap or lammps (got '" + name + "')");
}

void check_params(const DemParams& p) {
  auto need = [](double v, bool ok, const std::string& what) {
    if (!std::isfinite(v) || !ok) throw UsageError(what + " (got " + fmt(v) + ")");
  };
  need(p.kn, p.kn > 0, "--kn must be positive and finite");
  need(p.kt, p.kt >= 0, "--kt must be >= 0 and finite");
  need(p.zeta_n, p.zeta_n >= 0, "--zeta-n must be >= 0 and finite");
  need(p.zeta_t, p.zeta_t >= 0, "--zeta-t must be >= 0 and finite");
  need(p.mu, p.mu >= 0, "--mu must be >= 0 and finite");
  need(p.eta, p.eta >= 0, "--eta must be >= 0 and finite");
  need(p.mass, p.mass > 0, "the sphere mass must be positive and finite");
}

double stability_bound(double omega, double rate) {
  const double w2 = omega * omega, top = std::max(omega, rate);
  if (!(top > 0)) return std::numeric_limits<double>::infinity();
  const double hmax = 4 / top;
  const int grid = 4000;
  double lo = 0, hi = 0;
  for (int k = 1; k <= grid; ++k) {
    const double h = hmax * k / grid;
    if (spectral_radius(w2, rate, h) > 1 + 1e-12) {
      lo = hmax * (k - 1) / grid, hi = h;
      break;
    }
    lo = h;
  }
  if (hi == 0) return hmax;  // not reached for the modes of this model
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    (spectral_radius(w2, rate, mid) > 1 + 1e-12 ? hi : lo) = mid;
  }
  return lo;
}

TimeScales time_scales(const DemParams& p, int z_max) {
  TimeScales ts;
  const double solvent = p.eta / p.mass;
  auto add = [&](const std::string& part, double omega, double rate) {
    ts.parts.push_back({part, omega, rate, stability_bound(omega, rate), omega > 0 ? M_PI / omega : 0});
  };
  add("normal contact", std::sqrt(p.kn / p.m_eff()), p.zeta_n + solvent);
  // Tangential relative motion of the contact points: 1/m_t = 2/m + 2 R^2/I = 7/m.
  if (p.tangential()) add("tangential contact with rotation", std::sqrt(7 * p.kt / p.mass), 3.5 * p.zeta_t + solvent);
  if (p.eta > 0) add("solvent", 0, solvent);
  ts.bound = std::numeric_limits<double>::infinity();
  ts.default_dt = std::numeric_limits<double>::infinity();
  for (const TimeScale& t : ts.parts) {
    if (t.bound < ts.bound) ts.bound = t.bound, ts.limiting = t.part;
    if (t.omega > 0) ts.default_dt = std::min(ts.default_dt, t.contact_time / 50);
    if (t.rate > 0) ts.default_dt = std::min(ts.default_dt, 0.1 / t.rate);
  }
  if (z_max > 0) {
    const bool rot = p.tangential();
    const double g = rot ? 2 * (1 + std::sqrt(2.5)) * std::sqrt(2.5) / p.mass : 2 / p.mass;
    const double k = rot ? std::max(p.kn, p.kt) : p.kn;
    const double c = p.m_eff() * (rot ? std::max(p.zeta_n, p.zeta_t) : p.zeta_n);
    const double omega = std::sqrt(z_max * g * k), rate = z_max * g * c + solvent;
    ts.parts.push_back({"contact network (z_max = " + std::to_string(z_max) + ")", omega, rate,
                        stability_bound(omega, rate), M_PI / omega});
    ts.network_bound = ts.parts.back().bound;
  }
  return ts;
}

int max_coordination(const Box& box, const Positions& x, const std::vector<double>& diameter) {
  const double dmax = *std::max_element(diameter.begin(), diameter.end());
  std::vector<int> z(x.size(), 0);
  for (const PairImage& q : neighbor_pairs(box, x, dmax)) {
    const double sigma = 0.5 * (diameter[(size_t)q.i] + diameter[(size_t)q.j]);
    if (q.i != q.j && (x[(size_t)q.j] - x[(size_t)q.i] + box.image(q.shift)).squaredNorm() < sigma * sigma)
      ++z[(size_t)q.i], ++z[(size_t)q.j];
  }
  return z.empty() ? 0 : *std::max_element(z.begin(), z.end());
}

DemSystem::DemSystem(const Box& box, Positions x, std::vector<double> diameter, const DemParams& params, double dt,
                     double skin)
    : box_(box), x_(std::move(x)), diameter_(std::move(diameter)), p_(params), dt_(dt), skin_(skin) {
  check_params(p_);
  const size_t n = x_.size();
  if (n == 0 || diameter_.size() != n) throw InternalError("DemSystem: diameters and positions differ in size");
  if (!(dt_ > 0) || !std::isfinite(dt_)) throw InternalError("DemSystem: the time step must be positive");
  rc_ = *std::max_element(diameter_.begin(), diameter_.end());
  if (box_.perpendicular_widths().minCoeff() <= rc_)
    throw DataError("", "the box is narrower than a sphere diameter (a sphere would touch its own image)");
  inv_inertia_.resize(n);
  for (size_t i = 0; i < n; ++i) inv_inertia_[i] = 10 / (p_.mass * diameter_[i] * diameter_[i]);
  const Positions zero(n, Vec3::Zero());
  v_ = w_ = f_ = torque_ = vp_ = wp_ = fd_ = td_ = fs_ = fd_old_ = td_old_ = fs_old_ = zero;
  build_list();
  set_velocities(zero);
}

void DemSystem::set_velocities(const Positions& v, const Positions& omega) {
  const size_t n = x_.size();
  if (v.size() != n || (!omega.empty() && omega.size() != n))
    throw InternalError("DemSystem: velocities do not match the particles");
  v_ = vp_ = v;
  w_ = wp_ = omega.empty() || !p_.tangential() ? Positions(n, Vec3::Zero()) : omega;
  for (Vec3& s : spring_) s.setZero();
  work_ = DemWork{};
  evaluate(false);
  const DemMeasures m = measure();
  e0_ = m.energy();
  max_balance_ = max_balance_time_ = 0;
}

void DemSystem::build_list() {
  std::vector<PairImage> found = neighbor_pairs(box_, x_, rc_ + skin_);
  found.erase(std::remove_if(found.begin(), found.end(), [](const PairImage& q) { return q.i == q.j; }), found.end());
  std::sort(found.begin(), found.end(),
            [](const PairImage& a, const PairImage& b) { return pair_less(a.i, a.j, a.shift, b.i, b.j, b.shift); });
  std::vector<Pair> next;
  next.reserve(found.size());
  for (const PairImage& q : found) next.push_back({q.i, q.j, q.shift, box_.image(q.shift)});
  // Carry the per-pair state over (both lists sorted). A pair that left the list was not in
  // contact (it moved beyond the skin), so its spring was already zero.
  std::vector<Vec3> spring(p_.history() ? next.size() : 0, Vec3::Zero());
  std::vector<int> initial(next.size(), -1);
  size_t a = 0;
  for (size_t b = 0; b < next.size(); ++b) {
    while (a < pairs_.size() &&
           pair_less(pairs_[a].i, pairs_[a].j, pairs_[a].shift, next[b].i, next[b].j, next[b].shift))
      ++a;
    if (a < pairs_.size() && pairs_[a].i == next[b].i && pairs_[a].j == next[b].j && pairs_[a].shift == next[b].shift) {
      if (!spring.empty() && !spring_.empty()) spring[b] = spring_[a];
      if (!initial_id_.empty()) initial[b] = initial_id_[a];
    }
  }
  pairs_ = std::move(next);
  spring_ = std::move(spring);
  initial_id_ = std::move(initial);
  x_ref_ = x_;
  rc_listed_ = rc_;
  ++builds_;
}

void DemSystem::maybe_rebuild() {
  double umax2 = 0;
  for (size_t i = 0; i < x_.size(); ++i) umax2 = std::max(umax2, (x_[i] - x_ref_[i]).squaredNorm());
  // Two spheres each moved less than u and the cutoff grew by rc - rc_listed since the list was
  // built: no unlisted pair can have come within rc while 2u + (rc - rc_listed) < skin.
  if (2 * std::sqrt(umax2) + (rc_ - rc_listed_) >= skin_) build_list();
}

void DemSystem::grow(double factor) {
  if (!(factor > 0) || !std::isfinite(factor)) throw InternalError("DemSystem::grow: the factor must be positive");
  const double before = measure().energy();
  for (double& d : diameter_) d *= factor;
  for (double& g : inv_inertia_) g /= factor * factor;
  rc_ *= factor;
  if (box_.perpendicular_widths().minCoeff() <= rc_)
    throw DataError("", "grown to a diameter wider than the box (a sphere would touch its own image)");
  maybe_rebuild();
  evaluate(false);
  e0_ += measure().energy() - before;
}

// The spring kept at its length when rotated into the new tangent plane: after removing the
// normal part sn n from s (|s|^2 = s2), the length is restored by 1/sqrt(1 - c), c = sn^2/s2.
// c is the squared angle the normal turned in one step (~1e-10 in a packing): the series to
// c^3 is exact to round-off below 1e-4 and saves a square root per contact and step.
inline double keep_length_factor(double sn, double s2) {
  const double c = sn * sn / s2;
  if (c < 1e-4) return 1 + c * (0.5 + c * (0.375 + c * 0.3125));
  return 1 / std::sqrt(1 - c);
}

// Compiled twice (target_clones): for x86-64 processors with AVX2 and FMA (2013 on), picked at
// run time, and the baseline. The AVX2/FMA clone is 10-15 % faster here (bench/RESULTS.md);
// with FMA its round-off differs from the baseline's, so one machine's runs are bitwise
// reproducible, two kinds of machine agree to round-off.
template <bool kTangential, bool kHistory>
__attribute__((target_clones("arch=x86-64-v3", "default"))) void DemSystem::pair_loop(bool advance_springs) {
  const double kn = p_.kn, kt = p_.kt, mu = p_.mu, h = dt_;
  const double cn = p_.m_eff() * p_.zeta_n, ct = p_.m_eff() * p_.zeta_t;
  const bool clip = p_.clip_normal, lammps_rule = p_.sliding == SlidingRule::Lammps;
  double u_normal = 0, u_tangential = 0, slip_loss = 0;
  long sliding = 0;
  // First the geometry of every listed pair: the touching ones go (in list order) to
  // touching_, the others end their contact if they had one. No branch on "touching" that the
  // processor must guess (about a third of the listed pairs do not touch, in no pattern).
  const size_t np = pairs_.size();
  if (touching_.size() < np) touching_.resize(np);
  size_t nc = 0;
  for (size_t k = 0; k < np; ++k) {
    const Pair& q = pairs_[k];
    const size_t i = (size_t)q.i, j = (size_t)q.j;
    const Vec3 d = x_[j] - x_[i] + q.offset;
    const double sigma = 0.5 * (diameter_[i] + diameter_[j]), r2 = d.squaredNorm();
    const bool touch = r2 < sigma * sigma;
    Touching& t = touching_[nc];
    t.k = k, t.d = d, t.r2 = r2, t.sigma = sigma;
    nc += touch;
    const int id = initial_id_[k];
    const bool had = (kHistory && spring_[k] != Vec3::Zero()) | (id >= 0 && initial_alive_flag_[(size_t)id]);
    if (!touch & had) {  // open: the contact ends, and the energy of its spring is lost
      if (kHistory) {
        slip_loss += 0.5 * kt * spring_[k].squaredNorm();
        spring_[k].setZero();
      }
      if (id >= 0 && initial_alive_flag_[(size_t)id]) initial_alive_flag_[(size_t)id] = 0, --initial_alive_;
    }
  }
  // Then, in two short passes whose iterations are independent (so the processor overlaps
  // many contacts; one long pass is bound by the latency of its chain of dependent square
  // roots, divisions and products): the contact frame and the relative velocities of every
  // touching pair, then its forces.
  for (size_t c = 0; c < nc; ++c) {
    Touching& t = touching_[c];
    const Pair& q = pairs_[t.k];
    const size_t i = (size_t)q.i, j = (size_t)q.j;
    const double r = std::sqrt(t.r2);
    t.delta = t.sigma - r;
    t.n = t.d * (1 / r);
    const double ri = 0.5 * diameter_[i], rj = 0.5 * diameter_[j];
    Vec3 vrel = vp_[i] - vp_[j];
    if (kTangential) vrel += (ri * wp_[i] + rj * wp_[j]).cross(t.n);
    t.vn = vrel.dot(t.n);  // d(delta)/dt
    if (kTangential) t.vt = vrel - t.vn * t.n;
    if (kHistory && advance_springs) {  // the tangential displacement of this step, from the half-step velocities
      const Vec3 vh = v_[i] - v_[j] + (ri * w_[i] + rj * w_[j]).cross(t.n);
      t.ds = h * (vh - vh.dot(t.n) * t.n);
    }
  }
  // The forces, sorted by i as the list is: sphere i's force, torque and their dissipative
  // parts are summed locally over the run of its pairs, then stored once.
  size_t c = 0;
  while (c < nc) {
    const size_t i = (size_t)pairs_[touching_[c].k].i;
    const double ri = 0.5 * diameter_[i];
    Vec3 f_i = Vec3::Zero(), fd_i = Vec3::Zero(), t_i = Vec3::Zero(), td_i = Vec3::Zero();
    for (; c < nc && (size_t)pairs_[touching_[c].k].i == i; ++c) {
      Touching& t = touching_[c];
      const size_t k = t.k;
      const size_t j = (size_t)pairs_[k].j;
      const double rj = 0.5 * diameter_[j];
      const Vec3& n = t.n;
      const double delta = t.delta, vn = t.vn;
      const double fspring = kn * delta;
      double fn = fspring + cn * vn;
      if (clip && fn < 0) fn = 0;
      u_normal += 0.5 * fspring * delta;
      Vec3 fi = -fn * n;
      Vec3 fdi = (fspring - fn) * n;  // the non-spring part: dashpot (and the clip)
      Vec3 ft = Vec3::Zero(), s = Vec3::Zero();
      bool slide = false;
      if (kTangential) {
        const Vec3& vt = t.vt;
        Vec3 s_start = Vec3::Zero(), ds = Vec3::Zero();
        if (kHistory) {
          s = spring_[k];
          if (advance_springs) {
            // Rigid rotation into the current tangent plane (length kept: no energy change),
            // then the tangential displacement of this step.
            const double s2 = s.squaredNorm();
            if (s2 > 0) {
              const double sn = s.dot(n);
              if (sn * sn < (1 - 1e-6) * s2) {
                s = (s - sn * n) * keep_length_factor(sn, s2);
              } else {
                // A spring (almost) along the normal has no tangential direction to keep: a
                // round-off spring of a head-on contact (|s| ~ 1e-22). It is dropped, its
                // energy counted as lost (the balance stays closed).
                slip_loss += 0.5 * kt * s2;
                s.setZero();
              }
            }
            s_start = s;
            ds = t.ds;
            s += ds;
          }
          ft = -kt * s - ct * vt;
        } else {
          ft = -ct * vt;
        }
        const double limit = mu * std::abs(fn), f2 = ft.squaredNorm();
        if (f2 > limit * limit) {
          slide = true;
          ft *= limit / std::sqrt(f2);
          // The spring after a slip (SlidingRule), then what sliding dissipated: the work done
          // on the spring over the step, kt (s_start + s_end)/2 . ds (the trapezoid that
          // Verlet's kinetic energy registers), minus the change of its energy (zero for a
          // stuck step; negative when the LAMMPS rule stores energy taken from the dashpot).
          if (kHistory) {
            bool reset = false;
            if (lammps_rule) {
              // LAMMPS gran/hooke/history: the spring is set so that spring and dashpot
              // together give the Coulomb force, -(kt s + m_eff zeta_t v_t) = F_t; a contact
              // with no spring at all slides without a tangential force.
              if (s == Vec3::Zero())
                ft.setZero();
              else
                s = -(ft + ct * vt) / kt;
              reset = true;
            } else {
              // Capped: the spring is rescaled to the Coulomb limit (kt |s| <= mu |F_n|);
              // below the limit (the dashpot made the excess) it is kept.
              const double s2 = s.squaredNorm(), smax = limit / kt;
              if (s2 > smax * smax) s *= smax / std::sqrt(s2), reset = true;
            }
            if (reset)
              slip_loss += kt * (0.5 * (s_start + s).dot(ds) - 0.5 * (s.squaredNorm() - s_start.squaredNorm()));
          }
        }
        Vec3 fdt = ft;  // the non-spring part of the tangential force
        if (kHistory) {
          spring_[k] = s;
          u_tangential += 0.5 * kt * s.squaredNorm();
          fdt += kt * s;
        }
        fi += ft;
        fdi += fdt;
        const Vec3 nxf = n.cross(ft), nxfd = n.cross(fdt);
        t_i += ri * nxf;
        torque_[j] += rj * nxf;
        td_i += ri * nxfd;
        td_[j] += rj * nxfd;
      }
      f_i += fi;
      f_[j] -= fi;
      fd_i += fdi;
      fd_[j] -= fdi;
      sliding += slide;
      // Kept for measure() and contacts(), which build the stress and the contact list from
      // it when asked (not every step).
      t.fn = fn, t.ft = ft, t.sliding = slide;
    }
    f_[i] += f_i;
    fd_[i] += fd_i;
    if (kTangential) torque_[i] += t_i, td_[i] += td_i;
  }
  u_normal_ += u_normal, u_tangential_ += u_tangential, slip_loss_ += slip_loss, sliding_ += sliding;
  touching_count_ = nc;
  if (kHistory) peak_springs_ = std::max(peak_springs_, (long)nc);
}

void DemSystem::evaluate(bool advance_springs) {
  const size_t n = x_.size();
  u_normal_ = u_tangential_ = slip_loss_ = 0;
  sliding_ = 0;
  contacts_stale_ = true;
  for (size_t i = 0; i < n; ++i) {
    fs_[i] = -p_.eta * vp_[i];
    f_[i] = fs_[i];
    fd_[i].setZero();
    torque_[i].setZero();
    td_[i].setZero();
  }
  if (!p_.tangential())
    pair_loop<false, false>(advance_springs);
  else if (!p_.history())
    pair_loop<true, false>(advance_springs);
  else
    pair_loop<true, true>(advance_springs);
}

void DemSystem::step() {
  const size_t n = x_.size();
  const double h = dt_, half = 0.5 * dt_, inv_m = 1 / p_.mass;
  const bool rotation = p_.tangential();
  v_old_ = v_, w_old_ = w_;
  fd_.swap(fd_old_), td_.swap(td_old_), fs_.swap(fs_old_);
  for (size_t i = 0; i < n; ++i) {
    const Vec3 a = f_[i] * inv_m;
    v_[i] += half * a;
    x_[i] += h * v_[i];
    vp_[i] = v_[i] + half * a;
    if (rotation) {
      const Vec3 alpha = torque_[i] * inv_inertia_[i];
      w_[i] += half * alpha;
      wp_[i] = w_[i] + half * alpha;
    }
  }
  maybe_rebuild();
  evaluate(true);
  // Velocity Verlet changes the kinetic energy by exactly (dt/2) sum (F(t) + F(t+dt)).vbar,
  // vbar the mean of the velocities at both ends (the same for torques): the part of that
  // done by the dashpots, the clip and the solvent is the work they dissipated.
  double damping = 0, solvent = 0;
  for (size_t i = 0; i < n; ++i) {
    v_[i] += half * inv_m * f_[i];
    const Vec3 vbar = 0.5 * (v_old_[i] + v_[i]);
    damping -= (fd_old_[i] + fd_[i]).dot(vbar);
    solvent -= (fs_old_[i] + fs_[i]).dot(vbar);
    if (rotation) {
      w_[i] += half * inv_inertia_[i] * torque_[i];
      damping -= (td_old_[i] + td_[i]).dot(0.5 * (w_old_[i] + w_[i]));
    }
  }
  work_.damping += half * damping;
  work_.solvent += half * solvent;
  work_.sliding += slip_loss_;
  ++steps_;
  track_balance();
}

void DemSystem::track_balance() {
  double ke = 0, rot = 0;
  for (size_t i = 0; i < x_.size(); ++i) ke += v_[i].squaredNorm(), rot += w_[i].squaredNorm() / inv_inertia_[i];
  const double e = 0.5 * p_.mass * ke + 0.5 * rot + u_normal_ + u_tangential_;
  const double err = std::abs(e + work_.total() - e0_);
  if (!std::isfinite(err))
    throw NotDoneError("the dynamics became unstable at t = " + fmt(time()) +
                       " (non-finite energy): lower the time step");
  if (e0_ > 0 && err > balance_limit_ * e0_)
    throw NotDoneError("the energy balance is off by " + fmt(err / e0_) + " E(0) at t = " + fmt(time()) +
                       " (limit --max-balance-error " + fmt(balance_limit_) +
                       "): the step is too large for this packing (many-body modes are stiffer than a binary "
                       "contact), lower --dt");
  if (err > max_balance_) max_balance_ = err, max_balance_time_ = time();
}

DemMeasures DemSystem::measure() const {
  DemMeasures m;
  const double vol = box_.volume();
  for (size_t i = 0; i < x_.size(); ++i) {
    m.kinetic += 0.5 * p_.mass * v_[i].squaredNorm();
    m.rotational += 0.5 * w_[i].squaredNorm() / inv_inertia_[i];
    m.stress_kinetic -= p_.mass * v_[i] * v_[i].transpose();
  }
  m.stress_kinetic /= vol;
  // The contact virial sum F_i d^T over the touching pairs of the last force evaluation.
  Mat3 virial = Mat3::Zero();
  for (size_t c = 0; c < touching_count_; ++c) {
    const Touching& t = touching_[c];
    const Vec3 f = -t.fn * t.d / std::sqrt(t.r2) + t.ft;
    virial += f * t.d.transpose();
  }
  m.stress_contact = virial / vol;
  m.pressure = -(m.stress_contact + m.stress_kinetic).trace() / 3;
  m.normal_spring = u_normal_;
  m.tangential_spring = u_tangential_;
  m.contacts = (long)touching_count_;
  m.sliding = sliding_;
  return m;
}

const std::vector<DemContact>& DemSystem::contacts() const {
  if (contacts_stale_) {
    contacts_.clear();
    for (size_t c = 0; c < touching_count_; ++c) {
      const Touching& t = touching_[c];
      const Pair& q = pairs_[t.k];
      const Vec3 s = spring_.empty() ? Vec3::Zero() : spring_[t.k];
      contacts_.push_back({q.i, q.j, q.shift, t.sigma - std::sqrt(t.r2), t.fn, t.ft, s, t.sliding});
    }
    contacts_stale_ = false;
  }
  return contacts_;
}

Vec3 DemSystem::momentum() const {
  Vec3 p = Vec3::Zero();
  for (const Vec3& v : v_) p += p_.mass * v;
  return p;
}

void DemSystem::mark_initial_contacts() {
  initial_id_.assign(pairs_.size(), -1);
  initial_alive_flag_.clear();
  for (size_t k = 0; k < pairs_.size(); ++k) {
    const Pair& q = pairs_[k];
    const double sigma = 0.5 * (diameter_[(size_t)q.i] + diameter_[(size_t)q.j]);
    if ((x_[(size_t)q.j] - x_[(size_t)q.i] + q.offset).squaredNorm() < sigma * sigma) {
      initial_id_[k] = (int)initial_alive_flag_.size();
      initial_alive_flag_.push_back(1);
    }
  }
  initial_total_ = initial_alive_ = (long)initial_alive_flag_.size();
}

DemStart prepare_start(const Box& box, const Positions& x, const std::vector<double>& diameter, double compress,
                       double dgamma) {
  DemStart st{box, x, diameter};
  for (double& d : st.diameter) d *= 1 + compress;
  affine_shear(st.x, dgamma);
  st.box.set_shear_strain(box.shear_strain() + dgamma);
  return st;
}

Verdict jamming_verdict(const std::vector<double>& time, const std::vector<double>& stress,
                        const std::vector<double>& pressure, const std::vector<double>& z) {
  Verdict v;
  const size_t rows = time.size();
  if (rows < 2) return v;  // nothing after the start: not shown to be jammed
  const size_t from = std::min(rows - 1, std::max((size_t)1, (size_t)std::floor(0.9 * (double)rows)));
  const bool by_pressure = std::abs(stress[0]) < Verdict::kNegligible * std::abs(pressure[0]);
  const std::vector<double>& s = by_pressure ? pressure : stress;
  double sum = 0, zz = 0;
  for (size_t k = from; k < rows; ++k) sum += s[k], zz += z[k];
  v.by = by_pressure ? "pressure" : "shear stress";
  v.stress0 = s[0], v.z0 = z[0], v.window_from = time[from];
  v.stress_final = sum / (double)(rows - from), v.z_final = zz / (double)(rows - from);
  const double sign = v.stress0 < 0 ? -1 : 1;
  v.jammed = v.z0 > 0 && v.stress0 != 0 && sign * v.stress_final >= Verdict::kStressFraction * std::abs(v.stress0) &&
             v.z_final >= Verdict::kZFraction * v.z0;
  return v;
}

}  // namespace sj
