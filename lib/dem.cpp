#include "dem.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <type_traits>

#include "dem_contact_law.hpp"
#include "dem_integrator.hpp"
#include "errors.hpp"
#include "neighbors.hpp"
#include "pair_list.hpp"
#include "simd.hpp"

namespace sj {

namespace {

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(4);
  s << v;
  return s.str();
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

// A spatial order of the spheres: cells about one diameter wide, visited in Morton (Z) order,
// so that the spheres a sphere touches are mostly near it in the arrays (6 % faster pair
// loop at N = 2000 than a random order, bench/RESULTS.md "Session 11"). Stable: spheres in
// one cell keep their order.
std::vector<int> spatial_order(const Box& box, const Positions& x, double cell) {
  const Vec3 widths = box.perpendicular_widths();
  int cells[3];
  for (int a = 0; a < 3; ++a) cells[a] = std::max(1, std::min(1024, (int)(widths[a] / cell)));
  std::vector<uint32_t> key(x.size());
  for (size_t i = 0; i < x.size(); ++i) {
    Vec3 f = box.fractional(x[i]);
    uint32_t k = 0;
    for (int a = 0; a < 3; ++a) {
      const double u = f[a] - std::floor(f[a]);
      const uint32_t c = (uint32_t)std::min(cells[a] - 1, (int)(u * cells[a]));
      for (int bit = 0; bit < 10; ++bit) k |= ((c >> bit) & 1u) << (3 * bit + a);
    }
    key[i] = k;
  }
  std::vector<int> order(x.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = (int)i;
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return key[(size_t)a] < key[(size_t)b]; });
  return order;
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
    : box_(box), p_(params), dt_(dt), skin_(skin), list_(params.history()) {
  check_params(p_);
  const size_t n = x.size();
  if (n == 0 || diameter.size() != n) throw InternalError("DemSystem: diameters and positions differ in size");
  order_ = spatial_order(box_, x, *std::max_element(diameter.begin(), diameter.end()));
  x_.resize(n), diameter_.resize(n);
  for (size_t a = 0; a < n; ++a) x_[a] = x[(size_t)order_[a]], diameter_[a] = diameter[(size_t)order_[a]];
  if (!(dt_ > 0) || !std::isfinite(dt_)) throw InternalError("DemSystem: the time step must be positive");
  rc_ = *std::max_element(diameter_.begin(), diameter_.end());
  if (box_.perpendicular_widths().minCoeff() <= rc_)
    throw DataError("", "the box is narrower than a sphere diameter (a sphere would touch its own image)");
  inv_inertia_.resize(n);
  for (size_t i = 0; i < n; ++i) inv_inertia_[i] = 10 / (p_.mass * diameter_[i] * diameter_[i]);
  expand_inertia();
  const Positions zero(n, Vec3::Zero());
  v_ = w_ = f_ = torque_ = vp_ = wp_ = fd_ = td_ = fs_ = fd_old_ = td_old_ = fs_old_ = v_old_ = w_old_ = zero;
  build_list();
  set_velocities(zero);
}

void DemSystem::set_velocities(const Positions& v, const Positions& omega) {
  const size_t n = x_.size();
  if (v.size() != n || (!omega.empty() && omega.size() != n))
    throw InternalError("DemSystem: velocities do not match the particles");
  for (size_t a = 0; a < n; ++a) v_[a] = v[(size_t)order_[a]];
  vp_ = v_;
  w_.assign(n, Vec3::Zero());
  if (!omega.empty() && p_.tangential())
    for (size_t a = 0; a < n; ++a) w_[a] = omega[(size_t)order_[a]];
  wp_ = w_;
  list_.clear_springs();
  work_ = DemWork{};
  evaluate(false);
  const DemMeasures m = measure();
  e0_ = m.energy();
  max_balance_ = max_balance_time_ = 0;
}

void DemSystem::build_list() {
  list_.rebuild(box_, x_, rc_ + skin_);
  rc_listed_ = rc_;
}

void DemSystem::maybe_rebuild(double umax2) {
  // Two spheres each moved less than u and the cutoff grew by rc - rc_listed since the list was
  // built: no unlisted pair can have come within rc while 2u + (rc - rc_listed) < skin.
  if (2 * std::sqrt(umax2) + (rc_ - rc_listed_) >= skin_) build_list();
}

void DemSystem::grow(double factor) {
  if (!(factor > 0) || !std::isfinite(factor)) throw InternalError("DemSystem::grow: the factor must be positive");
  const double before = measure().energy();
  for (double& d : diameter_) d *= factor;
  for (double& g : inv_inertia_) g /= factor * factor;
  expand_inertia();
  rc_ *= factor;
  if (box_.perpendicular_widths().minCoeff() <= rc_)
    throw DataError("", "grown to a diameter wider than the box (a sphere would touch its own image)");
  maybe_rebuild(max_displacement2(flat(x_), flat(list_.reference_positions()), x_.size()));
  evaluate(false);
  e0_ += measure().energy() - before;
}

void DemSystem::Touching::resize(size_t n) {
  k.resize(n);
  for (std::vector<double>* v : {&fn, &ftx, &fty, &ftz, &sliding}) v->resize(n);
}

template <bool kTangential, bool kHistory>
SJ_VECTOR_CLONES void DemSystem::pair_loop(bool advance_springs) {
  double u_normal = 0, u_tangential = 0, slip_loss = 0;
  long sliding = 0;
  // Pass 1: which listed pairs touch (their indices, in list order, go to touching_.k); the
  // contacts that opened since the last evaluation lose their springs' energy, and an initial
  // contact among them is counted as open.
  const std::vector<Pair>& pairs = list_.pairs();
  std::vector<Vec3>& spring = list_.springs();
  if (touching_.size() < pairs.size()) touching_.resize(pairs.size());
  Touching& t = touching_;
  int* hit = t.k.data();
  const size_t nc = list_.find_touching(x_, diameter_, hit);
  slip_loss += list_.open_contacts(hit, nc, p_.kt);
  // Pass 2, block by block: the contacts' inputs gathered, the contact law in vector lanes
  // (contact_law), then its forces and torques added to the spheres. The list is sorted by i:
  // sphere i's sums are kept locally over the run of its contacts (across blocks too) and
  // stored once.
  const Law law{p_.kn, p_.kt, p_.mu, dt_, p_.m_eff() * p_.zeta_n, p_.m_eff() * p_.zeta_t, p_.clip_normal};
  const bool lammps_rule = p_.sliding == SlidingRule::Lammps;
  BlockIn in{}, in_redo{};  // zeroed: a row copy of the redone contacts reads every field
  BlockOut out{}, out_redo{};
  size_t redo[kBlock];
  size_t cur = (size_t)-1;
  Vec3 f_i = Vec3::Zero(), fd_i = Vec3::Zero(), t_i = Vec3::Zero(), td_i = Vec3::Zero();
  for (size_t c0 = 0; c0 < nc; c0 += kBlock) {
    const size_t m = std::min(kBlock, nc - c0);
    for (size_t b = 0; b < m; ++b) {
      const Pair& q = pairs[(size_t)hit[c0 + b]];
      const size_t i = (size_t)q.i, j = (size_t)q.j;
      const Vec3 d = x_[j] - x_[i] + q.offset, dv = vp_[i] - vp_[j];
      const double ri = 0.5 * diameter_[i], rj = 0.5 * diameter_[j];
      in.dx[b] = d[0], in.dy[b] = d[1], in.dz[b] = d[2], in.sigma[b] = ri + rj, in.ri[b] = ri, in.rj[b] = rj;
      in.vx[b] = dv[0], in.vy[b] = dv[1], in.vz[b] = dv[2];
      if constexpr (kTangential) {
        const Vec3 a = ri * wp_[i] + rj * wp_[j];
        in.ax[b] = a[0], in.ay[b] = a[1], in.az[b] = a[2];
      }
      if constexpr (kHistory) {
        const Vec3& s = spring[(size_t)hit[c0 + b]];
        in.sx[b] = s[0], in.sy[b] = s[1], in.sz[b] = s[2];
        if (advance_springs) {
          const Vec3 u = v_[i] - v_[j], a = ri * w_[i] + rj * w_[j];
          in.ux[b] = u[0], in.uy[b] = u[1], in.uz[b] = u[2], in.bx[b] = a[0], in.by[b] = a[1], in.bz[b] = a[2];
        }
      }
    }
    // The fast law for all, the full law for the contacts it leaves (sliding, a large turn).
    // Only the variants a model has: without history neither the spring's advance nor the
    // sliding rule exists, without a tangential force neither does the fast law.
    auto law_of = [&](auto fast, const BlockIn& i_, size_t m_, BlockOut& o_) {
      constexpr bool kFast = decltype(fast)::value;
      if constexpr (!kTangential)
        contact_law<false, false, false, false, false>(law, i_, m_, o_);
      else if constexpr (!kHistory)
        contact_law<true, false, false, false, kFast>(law, i_, m_, o_);
      else if (!advance_springs && lammps_rule)
        contact_law<true, true, false, true, kFast>(law, i_, m_, o_);
      else if (!advance_springs)
        contact_law<true, true, false, false, kFast>(law, i_, m_, o_);
      else if (lammps_rule)
        contact_law<true, true, true, true, kFast>(law, i_, m_, o_);
      else
        contact_law<true, true, true, false, kFast>(law, i_, m_, o_);
    };
    if constexpr (kTangential) {
      law_of(std::true_type{}, in, m, out);
      size_t nr = 0;
      for (size_t b = 0; b < m; ++b) redo[nr] = b, nr += out.redo[b] != 0;
      if (nr > 0) {
        for (size_t r = 0; r < nr; ++r) copy_row(kInRows, in, redo[r], in_redo, r);
        law_of(std::false_type{}, in_redo, nr, out_redo);
        for (size_t r = 0; r < nr; ++r) copy_row(kOutRows, out_redo, r, out, redo[r]);
      }
    } else {
      law_of(std::false_type{}, in, m, out);
    }
    for (size_t b = 0; b < m; ++b) {
      const size_t k = (size_t)hit[c0 + b];
      const size_t i = (size_t)pairs[k].i, j = (size_t)pairs[k].j;
      if (i != cur) {
        if (cur != (size_t)-1) {
          f_[cur] += f_i, fd_[cur] += fd_i;
          if constexpr (kTangential) torque_[cur] += t_i, td_[cur] += td_i;
        }
        cur = i, f_i.setZero(), fd_i.setZero(), t_i.setZero(), td_i.setZero();
      }
      const Vec3 fi(out.fx[b], out.fy[b], out.fz[b]), fdi(out.fdx[b], out.fdy[b], out.fdz[b]);
      f_i += fi, f_[j] -= fi;
      fd_i += fdi, fd_[j] -= fdi;
      if constexpr (kTangential) {
        t_i += Vec3(out.tix[b], out.tiy[b], out.tiz[b]), torque_[j] += Vec3(out.tjx[b], out.tjy[b], out.tjz[b]);
        td_i += Vec3(out.dix[b], out.diy[b], out.diz[b]), td_[j] += Vec3(out.djx[b], out.djy[b], out.djz[b]);
      }
      if constexpr (kHistory) spring[k] = Vec3(out.sx[b], out.sy[b], out.sz[b]);
      u_normal += out.u_normal[b], u_tangential += out.u_tangential[b], slip_loss += out.loss[b];
      sliding += out.sliding[b] != 0;
    }
    std::copy_n(out.fn, m, &t.fn[c0]), std::copy_n(out.sliding, m, &t.sliding[c0]);
    std::copy_n(out.ftx, m, &t.ftx[c0]), std::copy_n(out.fty, m, &t.fty[c0]), std::copy_n(out.ftz, m, &t.ftz[c0]);
  }
  if (cur != (size_t)-1) {
    f_[cur] += f_i, fd_[cur] += fd_i;
    if constexpr (kTangential) torque_[cur] += t_i, td_[cur] += td_i;
  }
  u_normal_ += u_normal, u_tangential_ += u_tangential, slip_loss_ += slip_loss, sliding_ += sliding;
  touching_count_ = nc;
  if constexpr (kHistory) peak_springs_ = std::max(peak_springs_, (long)nc);
}

void DemSystem::evaluate(bool advance_springs) {
  const size_t n = x_.size();
  u_normal_ = u_tangential_ = slip_loss_ = 0;
  sliding_ = 0;
  contacts_stale_ = true;
  // What the model does not have stays zero: the solvent's force without solvent, torques
  // without tangential forces.
  const bool solvent = p_.eta > 0, rotation = p_.tangential();
  for (size_t i = 0; i < n; ++i) {
    if (solvent)
      fs_[i] = -p_.eta * vp_[i], f_[i] = fs_[i];
    else
      f_[i].setZero();
    fd_[i].setZero();
    if (rotation) torque_[i].setZero(), td_[i].setZero();
  }
  if (!p_.tangential())
    pair_loop<false, false>(advance_springs);
  else if (!p_.history())
    pair_loop<true, false>(advance_springs);
  else
    pair_loop<true, true>(advance_springs);
}

void DemSystem::step() {
  const size_t n = x_.size(), m = 3 * n;
  const double h = dt_, half = 0.5 * dt_, inv_m = 1 / p_.mass;
  const bool rotation = p_.tangential(), solvent = p_.eta > 0;
  fd_.swap(fd_old_), td_.swap(td_old_), fs_.swap(fs_old_);
  kick_drift(m, h, half, inv_m, flat(f_), flat(v_), flat(v_old_), flat(x_), flat(vp_));
  if (rotation) kick_rotation(m, half, flat(torque_), inv_inertia3_.data(), flat(w_), flat(w_old_), flat(wp_));
  maybe_rebuild(max_displacement2(flat(x_), flat(list_.reference_positions()), n));
  evaluate(true);
  // Velocity Verlet changes the kinetic energy by exactly (dt/2) sum (F(t) + F(t+dt)).vbar,
  // vbar the mean of the velocities at both ends (the same for torques): the part of that
  // done by the dashpots, the clip and the solvent is the work they dissipated. The kinetic
  // energies (sum v^2, sum I w^2) for the balance come from the same passes.
  const KickSums t =
      second_kick<false>(m, half * inv_m, nullptr, nullptr, flat(f_), flat(v_), flat(v_old_), flat(fd_), flat(fd_old_));
  double damping = -t.work, solvent_work = 0, rot = 0;
  if (solvent)
    for (size_t i = 0; i < n; ++i) solvent_work -= (fs_old_[i] + fs_[i]).dot(0.5 * (v_old_[i] + v_[i]));
  if (rotation) {
    const KickSums r = second_kick<true>(m, half, half_inv_inertia3_.data(), inertia3_.data(), flat(torque_), flat(w_),
                                         flat(w_old_), flat(td_), flat(td_old_));
    damping -= r.work;
    rot = r.square;
  }
  work_.damping += half * damping;
  work_.solvent += half * solvent_work;
  work_.sliding += slip_loss_;
  ++steps_;
  track_balance(t.square, rot);
}

void DemSystem::track_balance(double ke, double rot) {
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
  const size_t n3 = 3 * x_.size();
  m.kinetic = 0.5 * p_.mass * sum_squares<false>(n3, flat(v_), nullptr);  // as the balance sums them
  m.rotational = 0.5 * sum_squares<true>(n3, flat(w_), inertia3_.data());
  for (size_t i = 0; i < x_.size(); ++i) m.stress_kinetic -= p_.mass * v_[i] * v_[i].transpose();
  m.stress_kinetic /= vol;
  // The contact virial sum F_i d^T over the touching pairs of the last force evaluation.
  Mat3 virial = Mat3::Zero();
  const Touching& t = touching_;
  for (size_t c = 0; c < touching_count_; ++c) {
    const Pair& q = list_.pairs()[(size_t)t.k[c]];
    const Vec3 d = x_[(size_t)q.j] - x_[(size_t)q.i] + q.offset;
    const Vec3 f = -t.fn[c] * d / d.norm() + Vec3(t.ftx[c], t.fty[c], t.ftz[c]);
    virial += f * d.transpose();
  }
  m.stress_contact = virial / vol;
  m.pressure = -(m.stress_contact + m.stress_kinetic).trace() / 3;
  m.normal_spring = u_normal_;
  m.tangential_spring = u_tangential_;
  m.contacts = (long)touching_count_;
  m.sliding = sliding_;
  return m;
}

void DemSystem::expand_inertia() {
  const size_t m = 3 * inv_inertia_.size();
  inv_inertia3_.resize(m), half_inv_inertia3_.resize(m), inertia3_.resize(m);
  for (size_t k = 0; k < m; ++k) {
    const double g = inv_inertia_[k / 3];
    inv_inertia3_[k] = g, half_inv_inertia3_[k] = 0.5 * dt_ * g, inertia3_[k] = 1 / g;
  }
}

Positions DemSystem::in_caller_order(const Positions& internal) const {
  Positions out(internal.size());
  for (size_t a = 0; a < internal.size(); ++a) out[(size_t)order_[a]] = internal[a];
  return out;
}

std::vector<double> DemSystem::diameter() const {
  std::vector<double> out(diameter_.size());
  for (size_t a = 0; a < diameter_.size(); ++a) out[(size_t)order_[a]] = diameter_[a];
  return out;
}

const std::vector<DemContact>& DemSystem::contacts() const {
  if (contacts_stale_) {
    contacts_.clear();
    const Touching& t = touching_;
    for (size_t c = 0; c < touching_count_; ++c) {
      const Pair& q = list_.pairs()[(size_t)t.k[c]];
      const Vec3 s = list_.springs().empty() ? Vec3::Zero() : list_.springs()[(size_t)t.k[c]];
      const double r = (x_[(size_t)q.j] - x_[(size_t)q.i] + q.offset).norm();
      const double sigma = 0.5 * (diameter_[(size_t)q.i] + diameter_[(size_t)q.j]);
      DemContact dc{
          order_[(size_t)q.i], order_[(size_t)q.j], q.shift, sigma - r, t.fn[c], Vec3(t.ftx[c], t.fty[c], t.ftz[c]), s,
          t.sliding[c] != 0};
      if (dc.i > dc.j) {  // seen from the other sphere: its image of i, the force on it
        std::swap(dc.i, dc.j);
        dc.shift = Int3(-dc.shift[0], -dc.shift[1], -dc.shift[2]);
        dc.tangential_force = -dc.tangential_force;
        dc.spring = -dc.spring;
      }
      contacts_.push_back(dc);
    }
    std::sort(contacts_.begin(), contacts_.end(),
              [](const DemContact& a, const DemContact& b) { return pair_less(a.i, a.j, a.shift, b.i, b.j, b.shift); });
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
  // The contacts of the last force evaluation (the state has not moved since): the pairs whose
  // opening pass 1 of pair_loop detects, from the same list.
  list_.mark_initial(touching_.k.data(), touching_count_);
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
