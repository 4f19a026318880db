#include "force_witness.hpp"

#include <Eigen/SparseCore>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "anderson_acceleration.hpp"
#include "errors.hpp"
#include "sparse_cholesky.hpp"
#include "stats.hpp"

namespace sj {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

using SparseMatrix = Eigen::SparseMatrix<double>;
using Vector = Eigen::VectorXd;

// The equilibrium matrix of the contacts in the LP: per sphere block b 3 force rows and
// (frictional) 3 torque rows divided by the radius; per contact 3 columns, the force f on j
// (frictional), or 1 column, f_n (frictionless). Sphere j receives +f and the torque / radius
// -n x f, sphere i -f and -n x f (docs/force-balance.md, "The problem").
SparseMatrix equilibrium_matrix(const ContactNetwork& net, const std::vector<int>& contacts,
                                const std::vector<int>& block, int blocks, bool frictionless) {
  const int rows = blocks * (frictionless ? 3 : 6), torque0 = 3 * blocks, per = frictionless ? 1 : 3;
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(contacts.size() * (frictionless ? 6 : 24));
  for (size_t k = 0; k < contacts.size(); ++k) {
    const BranchContact& c = net.contacts[(size_t)contacts[k]];
    const int bi = block[(size_t)c.i], bj = block[(size_t)c.j], col = (int)k * per;
    const Vec3& n = c.n;
    if (frictionless) {
      for (int a = 0; a < 3; ++a) t.emplace_back(3 * bj + a, col, n[a]), t.emplace_back(3 * bi + a, col, -n[a]);
      continue;
    }
    // -n x f as a matrix: -[n]x.
    const double cross[3][3] = {{0, n[2], -n[1]}, {-n[2], 0, n[0]}, {n[1], -n[0], 0}};
    for (int a = 0; a < 3; ++a) {
      t.emplace_back(3 * bj + a, col + a, 1.0), t.emplace_back(3 * bi + a, col + a, -1.0);
      for (int b = 0; b < 3; ++b)
        if (cross[a][b] != 0)
          t.emplace_back(torque0 + 3 * bj + a, col + b, cross[a][b]),
              t.emplace_back(torque0 + 3 * bi + a, col + b, cross[a][b]);
    }
  }
  SparseMatrix a(rows, (int)contacts.size() * per);
  a.setFromTriplets(t.begin(), t.end());  // i and j in the same block cannot happen: no self-contacts
  return a;
}

// Contact k's part along its normal n and the length of the rest, in x: the column itself
// (frictionless, one per contact) or the 3-vector's components along n and across it.
struct NormalTangential {
  double normal, tangential;
};
NormalTangential split(const Vector& x, size_t k, const Vec3& n, bool frictionless) {
  if (frictionless) return {x[(Eigen::Index)k], 0.0};
  const Vec3 v(x[(Eigen::Index)(3 * k)], x[(Eigen::Index)(3 * k + 1)], x[(Eigen::Index)(3 * k + 2)]);
  const double along = v.dot(n);
  return {along, (v - along * n).norm()};
}

// Per contact, the nearest point (Euclidean) of the cone |t| <= rho f_n, f = f_n n + t.
void project_on_cone(double* f, const Vec3& n, double rho) {
  const Vec3 v(f[0], f[1], f[2]);
  const double fn = v.dot(n);
  const Vec3 t = v - fn * n;
  const double tn = t.norm();
  if (tn <= rho * fn) return;
  Vec3 out = Vec3::Zero();
  if (rho * tn > -fn) {  // not in the polar cone: onto the boundary ray (1, rho t/|t|)
    const double s = (fn + rho * tn) / (1 + rho * rho);
    if (tn > 0) out = s * n + (s * rho / tn) * t;
  }
  f[0] = out[0], f[1] = out[1], f[2] = out[2];
}

}  // namespace

// ---------------------------------------------------------------- WitnessSearch

struct WitnessSearch::Problem {
  const ContactNetwork& net;
  bool frictionless;
  std::vector<int> contacts;  // the network's contacts in the LP (not a rattler's)
  int blocks = 0;
  SparseMatrix a;
  SparseCholesky chol;  // of A A^T (shifted)
  bool factorised = false;
  Vector c_load, u_load;  // the load row (contact normals) and its balanced part P_S(c)
  double uu = 0;
  Problem(const ContactNetwork& n, bool f) : net(n), frictionless(f) {}
  // P_S(x): x minus its unbalanced part, repeated from its own residual (the shift below):
  // iterative refinement, `passes` solves, or (tol > 0) fewer once |A x| <= tol |x|. Verdicts
  // (a certificate, the load row's balanced part) take three; the Douglas-Rachford rounds stop at
  // 1e-12, which on the N = 2000 steady states is two from x itself (one leaves |A x| / |x| at
  // 6e-12 on 0.61 and 7e-10 on 0.58, two 1.5e-16 and 1e-13, three 1.4e-16 on both), and one from
  // the last round's projection (below). Stopping after one solve from x instead, DR on 0.58 at
  // mu = 1 stalls where it finds the network with two or three (round 1,626): the creep near a
  // solution is sensitive to the projection's error. A solve costs ~5 ms at N = 2000. The error
  // left lies in the range of A^T (it is A^T of the shifted solve's error), which P_S removes: so
  // P_S(x) = P_S(x_last + (x - x_last)) from any x_last balanced to that error, and the rounds
  // refine from the change of x, not from x (below). Returns the solves made.
  int balance(Vector& x, int passes = 3, double tol = 0) const {
    for (int pass = 0; pass < passes; ++pass) {
      const Vector r = a * x;
      if (tol > 0 && pass > 0 && r.norm() <= tol * x.norm()) return pass;
      x -= a.transpose() * chol.solve(r);
    }
    return passes;
  }
};

WitnessSearch::WitnessSearch(const ContactNetwork& net, const GeometricRattlers& rattlers, bool frictionless)
    : p_(new Problem(net, frictionless)) {
  const auto t0 = std::chrono::steady_clock::now();
  Problem& p = *p_;
  std::vector<int> block((size_t)net.spheres, -1);
  for (int i = 0; i < net.spheres; ++i)
    if (!rattlers.removed[(size_t)i]) block[(size_t)i] = p.blocks++;
  for (size_t c = 0; c < net.contacts.size(); ++c)
    if (rattlers.contact_kept[c]) p.contacts.push_back((int)c);
  if (!p.contacts.empty()) {
    p.a = equilibrium_matrix(net, p.contacts, block, p.blocks, frictionless);
    // A A^T is singular (the sum of all force rows vanishes identically: 3 global translations,
    // and a sphere with two contacts adds more): a shift of 1e-12 of its diagonal makes it
    // definite, and each projection is repeated from its own residual (iterative refinement),
    // which removes the shift's error on the range of A, where every A f lies.
    SparseMatrix m = p.a * SparseMatrix(p.a.transpose());
    double diag = 0;
    for (int r = 0; r < m.rows(); ++r) diag = std::max(diag, m.coeff(r, r));
    for (int r = 0; r < m.rows(); ++r) m.coeffRef(r, r) += 1e-12 * diag;
    p.factorised = p.chol.compute(m);
    const int per = frictionless ? 1 : 3;
    p.c_load.resize((Eigen::Index)(p.contacts.size() * (size_t)per));
    for (size_t k = 0; k < p.contacts.size(); ++k) {
      const Vec3& n = net.contacts[(size_t)p.contacts[k]].n;
      if (frictionless)
        p.c_load[(Eigen::Index)k] = 1;
      else
        for (int d = 0; d < 3; ++d) p.c_load[(Eigen::Index)(3 * k + (size_t)d)] = n[d];
    }
    if (p.factorised) {
      p.u_load = p.c_load;
      p.balance(p.u_load);
      p.uu = p.u_load.squaredNorm();
    }
  }
  setup_seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

WitnessSearch::~WitnessSearch() = default;

Witness balanced_network_near(const ContactNetwork& net, const GeometricRattlers& rattlers, const ContactForces& guess,
                              double rho, const WitnessSettings& s) {
  const WitnessSearch search(net, rattlers, rho == 0);
  Witness w = search.near(guess, rho, s);
  w.seconds += search.setup_seconds();
  return w;
}

Witness WitnessSearch::near(const ContactForces& guess, double rho, const WitnessSettings& s) const {
  const auto t0 = std::chrono::steady_clock::now();
  const Problem& pr = *p_;
  const ContactNetwork& net = pr.net;
  if (guess.normal.size() != net.contacts.size() || guess.tangential.size() != net.contacts.size())
    throw InternalError("force witness: the guess must have a force per contact of the network");
  if (!(rho >= 0 && std::isfinite(rho))) throw InternalError("force witness: the cone radius must be finite, >= 0");
  if ((rho == 0) != pr.frictionless)
    throw InternalError("force witness: rho = 0 needs the frictionless search, and only it");
  const bool frictionless = pr.frictionless;
  const std::vector<int>& contacts = pr.contacts;
  const int blocks = pr.blocks;
  const SparseMatrix& a = pr.a;
  Witness w;
  w.forces.normal.assign(net.contacts.size(), 0.0);
  w.forces.tangential.assign(net.contacts.size(), Vec3::Zero());
  w.spheres = blocks, w.contacts = (long)contacts.size();
  auto done = [&]() {
    w.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return w;
  };
  if (contacts.empty()) {  // every sphere a rattler: nothing can carry a load (the LP's verdict too)
    if (s.certificate_every > 0)
      w.infeasible = true, w.certified_mu = kInfinity, w.stopped = "infeasible: no contacts in the LP";
    return done();
  }

  const int per = frictionless ? 1 : 3;
  Vector f((Eigen::Index)(contacts.size() * (size_t)per));
  double guess_mean = 0;
  for (size_t k = 0; k < contacts.size(); ++k) {
    const size_t c = (size_t)contacts[k];
    const Vec3& n = net.contacts[c].n;
    guess_mean += std::max(guess.normal[c], 0.0);
    if (frictionless) {
      f[(Eigen::Index)k] = guess.normal[c];
    } else {
      const Vec3 v = guess.normal[c] * n + guess.tangential[c];
      for (int d = 0; d < 3; ++d) f[(Eigen::Index)(3 * k + (size_t)d)] = v[d];
    }
  }
  guess_mean /= (double)contacts.size();
  if (!(guess_mean > 0) || !f.allFinite()) return done();

  {
    const Vector r = a * f;
    for (int b = 0; b < blocks; ++b) {
      w.guess_residual_force = std::max(w.guess_residual_force, r.segment(3 * b, 3).norm() / guess_mean);
      if (!frictionless)
        w.guess_residual_torque =
            std::max(w.guess_residual_torque, r.segment(3 * blocks + 3 * b, 3).norm() / guess_mean);
    }
  }
  if (!pr.factorised) {
    w.stopped = "the factorisation of A A^T failed";
    return done();
  }
  const auto& chol = pr.chol;
  // The infeasibility certificate (the header) along e: y from A A^T y = A e with two refinement
  // passes, g = A^T y recomputed from y, both signs of g tried. True (and recorded) when it holds,
  // with the largest radius at which the same motion still holds (certified_mu >= rho).
  // A motion's openings against its slips: max_c |g_c|, and min_c (g_n - rho |g_t|) for g and for -g.
  struct Openings {
    double scale = 0, plus = kInfinity, minus = kInfinity;
  };
  auto openings = [&](const Vector& g) {
    Openings o;
    for (size_t k = 0; k < contacts.size(); ++k) {
      const NormalTangential nt = split(g, k, net.contacts[(size_t)contacts[k]].n, frictionless);
      o.scale = std::max(o.scale, std::hypot(nt.normal, nt.tangential));
      o.plus = std::min(o.plus, nt.normal - rho * nt.tangential);
      o.minus = std::min(o.minus, -nt.normal - rho * nt.tangential);
    }
    return o;
  };
  auto certify = [&](const Vector& e) {
    ++w.certificate_tries;
    const Vector rhs = a * e;
    Vector y = chol.solve(rhs);
    for (int pass = 0; pass < 2; ++pass) y += chol.solve(rhs - a * (a.transpose() * y));
    w.solves += 3;
    const Vector g = a.transpose() * y;
    const auto [scale, plus, minus] = openings(g);
    if (!(scale > 0)) return false;
    w.certificate_margin = std::max(w.certificate_margin, std::max(plus, minus) / scale);
    if (!(w.certificate_margin > s.certificate_margin)) return false;
    // The same motion certifies every radius r with sign g_n - r |g_t| > margin max |g| at every
    // contact: r up to min over slipping contacts of (sign g_n - margin max |g|) / |g_t|.
    const double sign = plus >= minus ? 1.0 : -1.0;
    double reach = kInfinity;
    for (size_t k = 0; k < contacts.size(); ++k) {
      const NormalTangential nt = split(g, k, net.contacts[(size_t)contacts[k]].n, frictionless);
      if (nt.tangential > 0) reach = std::min(reach, (sign * nt.normal - s.certificate_margin * scale) / nt.tangential);
    }
    w.infeasible = true;
    w.certified_mu = frictionless ? 0.0 : std::max(reach, rho);
    w.stopped = "infeasible: a virtual motion opens every contact by more than mu |slip|";
    return true;
  };
  const Vector& c_load = pr.c_load;
  const Vector& u_load = pr.u_load;
  const double uu = pr.uu;
  // The load: S itself contains the zero network, and Douglas-Rachford can drift there (on a
  // jammed N = 2000 DEM state, 0.58 seed 2 at zeta_n = 30, the balanced part of the guess
  // vanished after 40 rounds). So the search is on S' = S with the total normal force fixed to
  // the guess's, c . f = C (c: the contact normals, a single dense row). The cones are scale
  // invariant, so S' meets K exactly when a network that carries load exists. Projection onto
  // S': y = P_S(x) + (C - c . P_S(x)) u / |u|^2 with u = P_S(c), one extra solve in all.
  const double load = guess_mean * (double)contacts.size();
  if (!(uu > 1e-20 * c_load.squaredNorm())) {  // every balanced network has sum f_n = 0: only zero
    w.stopped = "no balanced network carries a load";
    // Then c = A^T y: the motion y opens every contact by 1 without slip, the certificate with
    // margin 1 (a network that does not span the box: its parts move apart).
    if (s.certificate_every > 0 && certify(c_load)) w.stopped = "infeasible: no balanced network carries a load";
    return done();
  }
  auto balance_loaded = [&](Vector& x, int passes, double tol) {
    w.solves += pr.balance(x, passes, tol);
    x += ((load - c_load.dot(x)) / uu) * u_load;
  };
  // The certificate from a Douglas-Rachford step d: along e = d - t c, t = u . P_S(d) / |u|^2
  // (d's component along the load row after balance; v = A^T y0 + t c for the gap vector v).
  // P_S is an orthogonal projection (symmetric), so u . P_S(d) = P_S(u) . d = u . d: no solve.
  // Where DR has converged to the gap, e is already in the range of A^T (certify's g = e), so
  // its own margin, min_c (e_n - rho |e_t|) / max_c |e_c| with no solve, is g's; the three solves
  // of certify are skipped where that margin is below -0.05 (on the N = 2000 steady states a
  // certificate held only where it was within 1e-3 of certify's: 0.58 at mu = 0.3, 3.6e-3 against
  // 3.6e-3, 0.61 at mu = 0.05, 2.6e-3 against 1.7e-3; before, both were negative; on 0.58 at mu = 1,
  // feasible, -0.14 to -0.99 against -1e-3 to -1).
  auto try_certificate = [&](const Vector& d) {
    const Vector e = d - (u_load.dot(d) / uu) * c_load;
    const Openings o = openings(e);
    if (!(o.scale > 0) || std::max(o.plus, o.minus) < -0.05 * o.scale) return false;
    return certify(e);
  };
  const double shrunk = rho * (1 - s.margin);
  std::vector<double> history;  // cone violation per round
  // P_K: per contact onto the cone of radius rho (1 - margin), a little inside the true cone in
  // |f_t|. (Not in f_n: some balanced networks need contacts that carry exactly nothing, and an
  // apex shifted to f_n = 1e-3 or 1e-6 of the mean excluded every network of a jammed N = 2000
  // DEM state; the iterates then reach f_n >= 0 to 1e-10, the acceptance below.)
  auto project_cones = [&](Vector& x) {
    for (size_t k = 0; k < contacts.size(); ++k) {
      if (frictionless) {
        x[(Eigen::Index)k] = std::max(x[(Eigen::Index)k], 0.0);
      } else {
        project_on_cone(x.data() + 3 * k, net.contacts[(size_t)contacts[k]].n, shrunk);
      }
    }
  };

  Vector step = Vector::Zero(f.size());  // the primal's last Douglas-Rachford step
  // The search for the opposite certificate itself (s.dual_rounds > 0), where the primal one
  // ended undecided: Douglas-Rachford on the dual problem, a point of
  //   R': motions g = A^T y (the range of A^T, P_R(x) = x - P_S(x), the same factorisation) with
  //       mean opening 1 over the contacts, c . g = C, and
  //   K*: per contact the cone g_n >= rho |g_t| (radius 1 / rho about the normal; g_n >= 0
  //       without friction), shrunk by the margin and with its apex raised to g_n = 1e-4, so that
  //       a point of both opens every contact strictly,
  // which exist exactly when no network exists (the theorem of the alternative for these cones,
  // apart from the boundary case where both fail). Each round costs a primal round. A point
  // found is checked by `certify` in double, as the primal's steps are.
  auto search_motion = [&]() {
    const Vector u_range = c_load - u_load;  // P_R(c)
    const double rr = u_range.squaredNorm();
    if (!(rr > 1e-20 * c_load.squaredNorm())) return false;
    const double count = (double)contacts.size(), apex = 1e-4;
    const double radius = frictionless ? 0.0 : (1 - s.margin) / rho;  // |g_t| <= radius (g_n - apex)
    // P_R(x) = x - P_S(x), P_S(x) refined from the last round's (Problem::balance): one solve a
    // round where refining from x itself took two.
    Vector balanced, x_last;
    auto project_range = [&](Vector& x) {
      if (x_last.size() == 0) {
        balanced = x;
      } else {
        balanced += x - x_last;
      }
      x_last = x;
      w.solves += pr.balance(balanced, 3, 1e-12);  // a point found is checked by certify, which refines
      x -= balanced;
      x += ((count - c_load.dot(x)) / rr) * u_range;
    };
    auto project_dual_cones = [&](Vector& x) {
      for (size_t k = 0; k < contacts.size(); ++k) {
        if (frictionless) {
          x[(Eigen::Index)k] = std::max(x[(Eigen::Index)k], apex);
          continue;
        }
        const Vec3& n = net.contacts[(size_t)contacts[k]].n;
        double* v = x.data() + 3 * k;
        for (int d = 0; d < 3; ++d) v[d] -= apex * n[d];
        // the cone |g_t| <= radius g_n: project_on_cone's rho is its |t| / f_n
        project_on_cone(v, n, radius);
        for (int d = 0; d < 3; ++d) v[d] += apex * n[d];
      }
    };
    Vector zd = c_load;
    AndersonAcceleration dual_anderson(s.anderson_memory);
    for (int round = 1; round <= s.dual_rounds; ++round) {
      ++w.dual_rounds;
      Vector g = zd;
      project_range(g);
      bool inside = true;
      for (size_t k = 0; k < contacts.size() && inside; ++k) {
        const NormalTangential nt = split(g, k, net.contacts[(size_t)contacts[k]].n, frictionless);
        inside = nt.normal > 0 && nt.normal - rho * nt.tangential > 0;
      }
      if (inside && certify(g)) {
        w.stopped = "infeasible: a virtual motion (searched for) opens every contact by more than mu |slip|";
        return true;
      }
      Vector x = 2 * g - zd;
      project_dual_cones(x);
      dual_anderson.next(zd, x - g, w.rejected);
    }
    return false;
  };
  auto undecided = [&](const std::string& why) {
    w.stopped = why;
    if (s.certificate_every > 0 && !try_certificate(step) && s.dual_rounds > 0) search_motion();
    return done();
  };

  // Douglas-Rachford splitting for a point of S (balance) and K (the cones): y = P_S(z), then
  // z += P_K(2 y - z) - y. On these problems it needs 2-10x fewer rounds than alternating
  // projections (z <- P_K(P_S(z))): on a jammed N = 2000 DEM state 2 against 3 (margin as
  // here) or 17 (no apex shift); where S and K do not meet, y stalls at a finite violation.
  Vector z = f;
  AndersonAcceleration anderson(s.anderson_memory);
  bool endgame = false;  // the rounds' projections exact (three solves): see below
  Vector z_last;         // the last round's z, whose projection f is
  for (w.rounds = 1; w.rounds <= s.max_rounds; ++w.rounds) {
    if (s.certificate_every > 0 && w.rounds > 1 && (w.rounds - 1) % s.certificate_every == 0 && try_certificate(step))
      return done();
    // y = P_S'(z) from the last round's: P_S' is affine and its error lies in the range of A^T
    // (Problem::balance), so P_S'(f_last + (z - z_last)) = P_S'(z), and the first solve leaves the
    // residual of one round's change of z, not of z (~1e-3 of it on 0.58): one solve a round where
    // refining from z took two (0.58 at mu = 1: 1,216 solves in 1,069 rounds with the certificates,
    // against 2,174 in 1,008; 0.59 986 in 901 against 1,970 in 904).
    if (w.rounds > 1) {
      f += z - z_last;
    } else {
      f = z;
    }
    z_last = z;
    balance_loaded(f, 3, endgame ? 0 : 1e-12);
    // In the cone? (f_n >= 0 and |f_t| <= rho f_n, to 1e-10 of the mean normal force; the network
    // returned is then clipped into the cone, and its balance checked in double against `accept`.)
    double mean = 0, violation = 0;
    auto measure = [&]() {
      mean = 0, violation = 0;
      for (size_t k = 0; k < contacts.size(); ++k) {
        const NormalTangential p = split(f, k, net.contacts[(size_t)contacts[k]].n, frictionless);
        mean += std::max(p.normal, 0.0);
        violation = std::max({violation, -p.normal, p.tangential - rho * p.normal});
      }
      mean /= (double)contacts.size();
    };
    measure();
    // Near acceptance the projection must be exact: |A x| <= 1e-12 |x| leaves ~1e-12 sqrt(3 C)
    // of the mean force per contact, 1.3e-10 at C = 5,663 (0.627 seed 5 at mu = 1 then plateaued
    // at a violation of 1.30e-10 for 400 rounds and stopped, where three solves find the network
    // at round 89). From a violation of 1e-8 on every round takes three solves (the endgame),
    // and the candidate at hand is refined before it is judged.
    if (!endgame && violation <= 1e-8 * mean) {
      endgame = true;
      balance_loaded(f, 3, 0);
      measure();
    }
    if (!(mean > 1e-6 * guess_mean)) {  // the balanced part of the guess is (nearly) the zero network
      w.stopped = "the balanced part of the guess vanishes";
      return done();
    }
    w.cone_violation = violation / mean;
    history.push_back(w.cone_violation);
    // Douglas-Rachford is not monotone: it plateaus, even rises, for tens of rounds, then drops
    // by decades; on some jammed states it creeps down for thousands of rounds after an early
    // dip. Judged by the trend: the median violation of the last 100 rounds against that of the
    // 100 before, which must be 0.5 % lower; where S' and K do not meet, y settles at a fixed
    // violation. (Rules on the best so far stopped jammed N = 2000 DEM states found later: 50
    // rounds and 10 % at round 500 and 8e-9, found at 526; 100 rounds and 50 % at round 200 and
    // 0.04, found at 2,250, the violation falling 1-20 % per 100 rounds: docs/force-balance.md.)
    if (s.stop_without_progress && w.cone_violation > 1e-10 && history.size() >= 400 && history.size() % 100 == 0) {
      auto median = [](std::vector<double> v) {
        std::nth_element(v.begin(), v.begin() + (long)v.size() / 2, v.end());
        return v[v.size() / 2];
      };
      const double recent = median(std::vector<double>(history.end() - 100, history.end()));
      const double before = median(std::vector<double>(history.end() - 200, history.end() - 100));
      if (recent > 0.995 * before) return undecided("no progress");
    }
    if (w.cone_violation <= 1e-10) {
      for (size_t k = 0; k < contacts.size(); ++k) {
        const size_t c = (size_t)contacts[k];
        const Vec3& n = net.contacts[c].n;
        if (frictionless) {
          w.forces.normal[c] = std::max(f[(Eigen::Index)k], 0.0) / mean;
          continue;
        }
        double v[3] = {f[(Eigen::Index)(3 * k)] / mean, f[(Eigen::Index)(3 * k + 1)] / mean,
                       f[(Eigen::Index)(3 * k + 2)] / mean};
        project_on_cone(v, n, rho);  // a move of at most 1e-10 (the violation)
        const Vec3 x(v[0], v[1], v[2]);
        const double fn = std::max(x.dot(n), 0.0);
        w.forces.normal[c] = fn, w.forces.tangential[c] = x - x.dot(n) * n;
      }
      w.residual = balance_residual(net, w.forces);
      w.found = w.residual.force <= s.accept && w.residual.torque <= s.accept;
      w.stopped =
          w.found ? "found" : "the network balances only to " + num(std::max(w.residual.force, w.residual.torque));
      if (!w.found) {
        std::fill(w.forces.normal.begin(), w.forces.normal.end(), 0.0);
        std::fill(w.forces.tangential.begin(), w.forces.tangential.end(), Vec3::Zero());
      }
      return done();
    }
    Vector x = 2 * f - z;
    project_cones(x);
    step = x - f;
    anderson.next(z, step, w.rejected);
  }
  w.rounds = std::min(w.rounds, s.max_rounds);
  return undecided("--witness-rounds reached");
}

// ---------------------------------------------------------------- mu_min from witnesses

GuessedMuSearch find_mu_min_from_guess(const ContactNetwork& net, const GeometricRattlers& frictionless_rattlers,
                                       const GeometricRattlers& rattlers,
                                       const std::function<ForceBalanceLp&()>& frictionless_lp,
                                       const std::function<ForceBalanceLp&()>& lp, int facets,
                                       const ContactForces& guess, const MuSearchSettings& s, const WitnessSettings& w,
                                       bool lp_fallback, const std::function<void(const std::string&)>& log) {
  GuessedMuSearch out;
  long solves = 0;                                                  // LP solves
  const double shrink = std::cos(3.14159265358979323846 / facets);  // the inscribed polygon holds the disc mu shrink
  auto count = [&](const Witness& x) {
    ++out.witness_tests, out.rounds += x.rounds, out.dual_rounds += x.dual_rounds, out.witness_seconds += x.seconds;
    out.solves += x.solves, out.rejected += x.rejected;
    out.found += x.found, out.certified += x.infeasible;
  };
  auto say = [&](const std::string& what) {
    if (log) log(what);
  };
  {
    const WitnessSearch search0(net, frictionless_rattlers, true);
    out.witness_seconds += search0.setup_seconds();
    const Witness x = search0.near(guess, 0, w);
    count(x);
    bool frictionless = x.found;
    ContactForces forces = x.forces;
    if (!x.found && !x.infeasible) {
      ++out.lp_tests;
      ForceBalanceLp& l = frictionless_lp();
      const long before = l.work().solves;
      frictionless = l.solve(0, ConePolygon::inscribed);
      if (frictionless) forces = l.forces();
      solves += l.work().solves - before;
    }
    if (frictionless) {
      out.bracket.frictionless = true, out.bracket.forces = forces, out.bracket.tests = 1;
      out.bracket.solves = solves;
      return out;
    }
  }
  const WitnessSearch search(net, rattlers, false);
  out.witness_seconds += search.setup_seconds();
  ContactForces start = guess;  // the guess, then the last network found
  out.bracket = bracket_mu_min(
      [&](double mu) {
        MuTest t;
        const Witness x = search.near(start, mu, w);
        count(x);
        say("mu " + num(mu) + ": witness " + x.stopped + " after " + std::to_string(x.rounds) + " rounds, " +
            num(x.seconds) + " s" + (x.found ? ", needs " + num(x.residual.friction_ratio) : "") +
            (x.infeasible ? ", certified to " + num(x.certified_mu) : ""));
        if (x.found) {
          t.feasible_at = std::min(x.residual.friction_ratio, mu), t.forces = x.forces;
          start = x.forces;
          return t;
        }
        if (x.infeasible) {
          t.infeasible_to = x.certified_mu;
          return t;
        }
        if (!lp_fallback) return t;  // undecided
        ++out.lp_tests;
        ForceBalanceLp& l = lp();
        const long before = l.work().solves;
        auto network_at = [&](double polygon_mu) {  // the LP's network: in the cone at its own ratio
          t.forces = l.forces();
          t.feasible_at = std::min(balance_residual(net, t.forces).friction_ratio, polygon_mu);
          start = t.forces;
        };
        if (l.solve(mu, ConePolygon::inscribed)) {
          network_at(mu);
        } else {
          // None in the disc of radius mu cos(pi / K) (inside the inscribed polygon). The
          // circumscribed polygon holds the cone at mu and lies in the disc of radius
          // mu / cos(pi / K): infeasible, none at mu; feasible, a network in that disc.
          t.infeasible_to = mu * shrink;
          if (l.solve(mu, ConePolygon::circumscribed))
            network_at(mu / shrink);
          else
            t.infeasible_to = mu;
        }
        say("mu " + num(mu) + ": LP " + std::to_string(l.work().solves - before) + " solves, infeasible to " +
            num(t.infeasible_to) + ", feasible at " + num(t.feasible_at));
        solves += l.work().solves - before;
        return t;
      },
      s);
  out.bracket.tests += 1;  // the frictionless one
  out.bracket.solves = solves;
  if (out.bracket.forces.normal.empty()) {
    out.bracket.forces.normal.assign(net.contacts.size(), 0.0);
    out.bracket.forces.tangential.assign(net.contacts.size(), Vec3::Zero());
  }
  return out;
}

}  // namespace sj
