#include "force_balance.hpp"

#include <ClpSimplex.hpp>
#include <ClpSolve.hpp>
#include <CoinPackedMatrix.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>

#include "contacts_fabric.hpp"
#include "errors.hpp"
#include "percolation.hpp"
#include "stats.hpp"

namespace sj {

namespace {

constexpr double kPi = 3.14159265358979323846;

// The tangent frame (e1, e2) of a unit normal n, with e1 x e2 = n: e1 is perpendicular to n
// and to the coordinate axis least aligned with n, so it is never ill-conditioned.
std::array<Vec3, 2> tangent_frame(const Vec3& n) {
  int axis = 0;
  for (int a = 1; a < 3; ++a)
    if (std::abs(n[a]) < std::abs(n[axis])) axis = a;
  const Vec3 e1 = n.cross(Vec3::Unit(axis)).normalized();
  return {e1, n.cross(e1)};
}

// Distance from the origin to the convex hull of two or three points (Ericson, Real-Time
// Collision Detection, 5.1.5, for the triangle).
double origin_distance_to_hull(const std::vector<Vec3>& v) {
  if (v.size() == 2) {
    const Vec3 ab = v[1] - v[0];
    const double t = std::clamp(-v[0].dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    return (v[0] + t * ab).norm();
  }
  const Vec3 &a = v[0], &b = v[1], &c = v[2];
  const Vec3 ab = b - a, ac = c - a, ap = -a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a.norm();
  const Vec3 bp = -b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b.norm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return (a + d1 / (d1 - d3) * ab).norm();
  const Vec3 cp = -c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c.norm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return (a + d2 / (d2 - d6) * ac).norm();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) return (b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b)).norm();
  const double denom = 1 / (va + vb + vc);
  return (a + ab * (vb * denom) + ac * (vc * denom)).norm();
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

// ---------------------------------------------------------------- the contact network

ContactNetwork geometric_network(const Box& box, const Positions& pos, const std::vector<double>& diameter,
                                 double tol) {
  ContactNetwork net;
  net.spheres = (int)pos.size();
  for (const Contact& c : find_contacts(box, pos, diameter, tol)) {
    if (c.i == c.j) {
      ++net.self_contacts_dropped;
      continue;
    }
    net.contacts.push_back({c.i, c.j, c.shift, c.u, 0.5 * diameter[(size_t)c.i], 0.5 * diameter[(size_t)c.j]});
  }
  return net;
}

ContactNetwork listed_network(const Box& box, const Positions& pos, const std::vector<double>& diameter,
                              const std::vector<std::array<int, 2>>& pairs, const std::string& where) {
  ContactNetwork net;
  net.spheres = (int)pos.size();
  std::map<std::array<int, 2>, int> seen;  // occurrences so far of each unordered pair
  for (size_t k = 0; k < pairs.size(); ++k) {
    const int i = pairs[k][0], j = pairs[k][1];
    if (i < 0 || j < 0 || i >= net.spheres || j >= net.spheres)
      throw DataError(where, "listed contact " + std::to_string(k) + " (" + std::to_string(i) + ", " +
                                 std::to_string(j) + ") names a sphere outside 0.." + std::to_string(net.spheres - 1));
    if (i == j)
      throw DataError(where, "contact " + std::to_string(k) + " joins sphere " + std::to_string(i) + " to itself");
    const int occurrence = seen[{std::min(i, j), std::max(i, j)}]++;
    // The images of j around the rounded fractional separation; a 5^3 block is more than
    // enough for any restricted triclinic box (tilts up to half a box length).
    const Vec3 d = pos[(size_t)j] - pos[(size_t)i];
    const Vec3 s = box.fractional(d);
    const Int3 base(-(int)std::lround(s[0]), -(int)std::lround(s[1]), -(int)std::lround(s[2]));
    std::vector<std::pair<double, Int3>> images;
    for (int a = -2; a <= 2; ++a)
      for (int b = -2; b <= 2; ++b)
        for (int c = -2; c <= 2; ++c) {
          const Int3 shift = base + Int3(a, b, c);
          images.emplace_back((d + box.image(shift)).squaredNorm(), shift);
        }
    std::nth_element(images.begin(), images.begin() + occurrence, images.end(),
                     [](const auto& x, const auto& y) { return x.first < y.first; });
    const Int3 shift = images[(size_t)occurrence].second;
    const Vec3 r = d + box.image(shift);
    const double contact = 0.5 * (diameter[(size_t)i] + diameter[(size_t)j]), dist = r.norm();
    // Contacts of another frame or another file would give a meaningless answer: refuse.
    if (!(dist < 1.5 * contact) || dist == 0)
      throw DataError(where, "listed contact " + std::to_string(k) + " (" + std::to_string(i) + ", " +
                                 std::to_string(j) + ") is " + num(dist / contact) +
                                 " contact distances apart: the contacts do not belong to this frame");
    net.contacts.push_back({i, j, shift, r / dist, 0.5 * diameter[(size_t)i], 0.5 * diameter[(size_t)j]});
  }
  return net;
}

// ---------------------------------------------------------------- rattlers by geometry

GeometricRattlers find_geometric_rattlers(const ContactNetwork& net, bool frictionless, bool hull_test) {
  const size_t n = (size_t)net.spheres;
  GeometricRattlers r;
  r.removed.assign(n, 0);
  r.contact_kept.assign(net.contacts.size(), 1);
  std::vector<std::vector<int>> touching(n);  // contact indices per sphere
  for (size_t c = 0; c < net.contacts.size(); ++c)
    touching[(size_t)net.contacts[c].i].push_back((int)c), touching[(size_t)net.contacts[c].j].push_back((int)c);

  // Can sphere s not be loaded, given its kept contacts?
  auto cannot_balance = [&](size_t s) {
    std::vector<Vec3> outward;  // unit vectors from s's centre to its contact points
    for (int c : touching[s])
      if (r.contact_kept[(size_t)c]) {
        const BranchContact& b = net.contacts[(size_t)c];
        outward.push_back((size_t)b.i == s ? b.n : Vec3(-b.n));
      }
    if (outward.size() < 2) return true;
    // Frictionless: the contact forces are -f_c u_c with f_c >= 0, so a balance needs a
    // vanishing positive combination of the u_c: the origin in their convex hull.
    if (frictionless && hull_test && outward.size() <= 3) return origin_distance_to_hull(outward) > 1e-9;
    return false;
  };
  for (;;) {
    std::vector<size_t> now;
    for (size_t s = 0; s < n; ++s)
      if (!r.removed[s] && cannot_balance(s)) now.push_back(s);
    if (now.empty()) break;
    ++r.passes;
    for (size_t s : now) {
      r.removed[s] = 1, ++r.count;
      for (int c : touching[s]) r.contact_kept[(size_t)c] = 0;
    }
  }
  for (char k : r.contact_kept) r.contacts_kept += k;
  return r;
}

// ---------------------------------------------------------------- the cone and the forces

ConePolygon parse_cone_polygon(const std::string& name) {
  if (name == "inscribed") return ConePolygon::inscribed;
  if (name == "circumscribed") return ConePolygon::circumscribed;
  throw UsageError("--cone must be inscribed, circumscribed or both, not '" + name + "'");
}
const char* cone_polygon_name(ConePolygon p) { return p == ConePolygon::inscribed ? "inscribed" : "circumscribed"; }

double polygon_radius_factor(ConePolygon p, int facets) {
  return p == ConePolygon::inscribed ? 1.0 : 1.0 / std::cos(kPi / facets);
}

// The LP's unknown for a rim generator is lambda / s, s = 1 / |n + rim v| = 1 / sqrt(1 + rim^2):
// its column then carries a unit force whatever mu. Unscaled, at mu = 100 force entries of 1 and
// 100 in one column made a cold dual simplex take minutes where mu = 10 took 3.5 s and mu = 1000
// 0.4 s (N = 256 steady state at 0.50). A positive column scale changes no verdict.
static double rim_column_scale(double rim) { return 1.0 / std::sqrt(1.0 + rim * rim); }

BalanceResidual balance_residual(const ContactNetwork& net, const ContactForces& f) {
  const size_t n = (size_t)net.spheres;
  std::vector<Vec3> force(n, Vec3::Zero()), torque(n, Vec3::Zero());  // torque over the radius
  double total = 0;
  long loaded = 0;
  BalanceResidual r;
  for (size_t c = 0; c < net.contacts.size(); ++c) {
    const BranchContact& b = net.contacts[c];
    const Vec3 on_j = f.normal[c] * b.n + f.tangential[c];
    force[(size_t)b.j] += on_j, force[(size_t)b.i] -= on_j;
    // (contact point - centre) x force over the radius: (-n) x f on j, n x (-f) on i.
    const Vec3 t = -b.n.cross(f.tangential[c]);
    torque[(size_t)b.i] += t, torque[(size_t)b.j] += t;
    if (f.normal[c] > 0) {
      total += f.normal[c], ++loaded;
      r.friction_ratio = std::max(r.friction_ratio, f.tangential[c].norm() / f.normal[c]);
    }
  }
  const double mean = loaded ? total / (double)loaded : 1.0;
  for (size_t s = 0; s < n; ++s) {
    r.force = std::max(r.force, force[s].norm() / mean);
    r.torque = std::max(r.torque, torque[s].norm() / mean);
  }
  return r;
}

int loaded_wrap_rank(const ContactNetwork& net, const ContactForces& f) {
  double largest = 0;
  for (double x : f.normal) largest = std::max(largest, x);
  if (largest <= 0) return 0;
  WrappingUnionFind clusters(net.spheres);
  for (size_t c = 0; c < net.contacts.size(); ++c)
    if (f.normal[c] > 1e-9 * largest) clusters.unite(net.contacts[c].i, net.contacts[c].j, net.contacts[c].shift);
  int rank = 0;
  for (int s = 0; s < net.spheres; ++s) rank = std::max(rank, clusters.wrap_rank(s));
  return rank;
}

LpStrategy::Method parse_lp_method(const std::string& name) {
  if (name == "dual") return LpStrategy::dual;
  if (name == "primal") return LpStrategy::primal;
  throw UsageError("--lp-method must be dual or primal, not '" + name + "'");
}

NetworkChoice parse_network_choice(const std::string& name) {
  if (name == "vertex") return NetworkChoice::vertex;
  if (name == "least-friction") return NetworkChoice::least_friction;
  throw UsageError("--network must be vertex or least-friction, not '" + name + "'");
}

// ---------------------------------------------------------------- the LPs

// A CLP model and the basis it ended with, kept for the next solve of the same LP.
struct ForceBalanceLp::Solver {
  ClpSimplex model;
  std::vector<unsigned char> basis;  // status of every column, then every row
  Solver() {
    model.setLogLevel(0);
    model.scaling(0);                // entries are O(1): scaling cost 1.3-100x in iterations
    model.setPerturbation(100);      // the costs are 0 or 1: perturbing them only slows the dual
    model.setPrimalTolerance(1e-9);  // rows in units of the mean normal force: 1e-7 let 4e-6 through
  }
};

ForceBalanceLp::ForceBalanceLp(const ContactNetwork& net, const GeometricRattlers& rattlers, bool frictionless,
                               int facets, const LpStrategy& strategy, double balance_tol)
    : net_(net),
      frictionless_(frictionless),
      facets_(frictionless ? 0 : facets),
      strategy_(strategy),
      balance_tol_(balance_tol),
      normalised_(new Solver),
      backbone_(new Solver) {
  if (!frictionless && facets < 3) throw UsageError("--facets must be at least 3, not " + std::to_string(facets));
  if (!(balance_tol >= 0 && balance_tol < 1)) throw UsageError("--balance-tol must be in [0, 1)");
  sphere_block_.assign((size_t)net.spheres, -1);
  for (int s = 0; s < net.spheres; ++s)
    if (!rattlers.removed[(size_t)s]) sphere_block_[(size_t)s] = blocks_++;
  for (size_t c = 0; c < net.contacts.size(); ++c)
    if (rattlers.contact_kept[c]) {
      lp_contacts_.push_back((int)c);
      frame_.push_back(tangent_frame(net.contacts[c].n));
    }
  forces_.normal.assign(net.contacts.size(), 0.0);
  forces_.tangential.assign(net.contacts.size(), Vec3::Zero());
}

ForceBalanceLp::~ForceBalanceLp() = default;

long ForceBalanceLp::rows() const { return 3L * blocks_ * (frictionless_ ? 1 : 2) + 1; }
long ForceBalanceLp::columns() const { return (long)lp_contacts_.size() * (frictionless_ ? 1 : facets_ + 1); }

// Column-wise, per LP contact: frictionless the one column f_n; otherwise the pure normal
// generator, then the K rim generators n + rim v_k (rim = mu rho). Rows: 3 force rows per
// sphere block, (frictional) 3 torque rows per block, then the closure: the normalisation
// row sum f_n = contacts, or (backbone) one load row per block, u_b - sum f_n <= 0, whose u_b
// columns come after the contacts'.
CoinPackedMatrix ForceBalanceLp::matrix(double rim, Closure closure) const {
  const int balance_rows = 3 * blocks_ * (frictionless_ ? 1 : 2), torque0 = 3 * blocks_;
  const int nrows = balance_rows + (closure == Closure::mean_force ? 1 : blocks_);
  const int per_contact = frictionless_ ? 1 : facets_ + 1;
  const size_t contact_columns = lp_contacts_.size() * (size_t)per_contact;
  const size_t ncols = contact_columns + (closure == Closure::backbone ? (size_t)blocks_ : 0);
  std::vector<CoinBigIndex> start;
  std::vector<int> index;
  std::vector<double> value;
  start.reserve(ncols + 1), index.reserve(contact_columns * 14 + ncols), value.reserve(contact_columns * 14 + ncols);
  // Components that are zero but for rounding (a tangent frame along an axis) are left out:
  // 1e-17 entries only make the factorisation work harder.
  const double negligible = 1e-13;  // every entry is O(1): unit forces, unit torque arms
  const double scale = rim_column_scale(rim);
  auto add = [&](int row, double v) {
    if (std::abs(v) > negligible) index.push_back(row), value.push_back(v);
  };
  for (size_t k = 0; k < lp_contacts_.size(); ++k) {
    const BranchContact& b = net_.contacts[(size_t)lp_contacts_[k]];
    const int bi = sphere_block_[(size_t)b.i], bj = sphere_block_[(size_t)b.j];
    // Rows in increasing order within each group: the lower block first.
    const int lo = std::min(bi, bj), hi = std::max(bi, bj);
    const double sign_lo = lo == bj ? 1.0 : -1.0;  // j receives +f, i receives -f
    for (int g = 0; g < per_contact; ++g) {
      start.push_back((CoinBigIndex)index.size());
      // Generator g per unit of its column (lambda_g, or lambda_g / s for a rim generator,
      // rim_column_scale): the force on j and -n x f_t, the torque over the radius that each of
      // the two spheres receives, here divided by rim s as well: only rim generators enter the
      // torque rows, and at mu = 1e-4 rows of 1e-4 made CLP give up (status 4). Row and column
      // scales change no verdict; the torque rows' tolerance scales with them.
      Vec3 force = b.n, torque = Vec3::Zero();
      double fn = 1.0;  // the normal force per unit of the column
      if (g > 0) {
        const double theta = 2 * kPi * (g - 1) / facets_;
        const Vec3 v = std::cos(theta) * frame_[k][0] + std::sin(theta) * frame_[k][1];
        force = scale * (b.n + rim * v);
        torque = -b.n.cross(v);
        fn = scale;
      }
      for (int a = 0; a < 3; ++a) add(3 * lo + a, sign_lo * force[a]);
      for (int a = 0; a < 3; ++a) add(3 * hi + a, -sign_lo * force[a]);
      if (!frictionless_) {
        for (int a = 0; a < 3; ++a) add(torque0 + 3 * lo + a, torque[a]);
        for (int a = 0; a < 3; ++a) add(torque0 + 3 * hi + a, torque[a]);
      }
      if (closure == Closure::mean_force) {
        add(balance_rows, fn);
      } else {
        add(balance_rows + lo, -fn), add(balance_rows + hi, -fn);
      }
    }
  }
  if (closure == Closure::backbone)
    for (int blk = 0; blk < blocks_; ++blk) start.push_back((CoinBigIndex)index.size()), add(balance_rows + blk, 1.0);
  start.push_back((CoinBigIndex)index.size());
  return CoinPackedMatrix(true, nrows, (int)ncols, (CoinBigIndex)index.size(), value.data(), index.data(), start.data(),
                          nullptr);
}

void ForceBalanceLp::throw_time_limit(double mu) const {
  throw NotDoneError("no verdict within --time-limit " + num(strategy_.time_limit) + " s of LP solving (at mu " +
                     num(mu) + ", " + std::to_string(lp_contacts_.size()) + " contacts, " +
                     std::to_string(work_.iterations) + " simplex iterations): give it more time, or fewer --facets");
}

// One simplex run on the loaded model, from its last basis when there is one; returns CLP's
// status (0 optimal, 1 primal infeasible) and keeps the final basis.
int ForceBalanceLp::run(Solver& s, double mu, bool primal) {
  ClpSimplex& m = s.model;
  const size_t size = (size_t)(m.numberRows() + m.numberColumns());
  const bool warm = strategy_.warm_start && s.basis.size() == size;
  if (warm) m.copyinStatus(s.basis.data());
  // The time limit is for all the solves of this network (a frame): each gets what the earlier left.
  if (strategy_.time_limit > 0) {
    const double left = strategy_.time_limit - work_.seconds;
    if (left <= 0) throw_time_limit(mu);
    m.setMaximumSeconds(left);
  }
  if (warm || !strategy_.presolve) {
    // Presolve would throw the basis away: a warm start runs on the model as it is.
    if (primal)
      m.primal();
    else
      m.dual();
  } else {
    ClpSolve options;
    options.setPresolveType(ClpSolve::presolveOn);
    options.setSolveType(primal ? ClpSolve::usePrimal : ClpSolve::useDual);
    m.initialSolve(options);
  }
  int status = m.status();
  work_.iterations += m.getIterationCount();
  if (status == 3 && strategy_.time_limit > 0 && m.hitMaximumIterations()) throw_time_limit(mu);
  // CLP can stop without a verdict (status 4: numerical trouble) from a warm basis where a cold
  // start does not: at mu = 0.1 on an N = 256 steady state at 0.61, K = 16, after the bisection's
  // other solves. Retry from the slack basis, then with the other simplex.
  for (int retry = 0; retry < 2 && status != 0 && status != 1; ++retry) {
    m.allSlackBasis(true);
    if (primal != (retry == 1))
      m.primal();
    else
      m.dual();
    status = m.status();
    work_.iterations += m.getIterationCount();
    work_.retries += 1;
  }
  if (status != 0 && status != 1)
    throw NotDoneError("the LP solver (CLP) stopped without a verdict (status " + std::to_string(status) +
                       ", secondary " + std::to_string(m.secondaryStatus()) + ") at mu " + num(mu));
  s.basis.assign(m.statusArray(), m.statusArray() + size);
  return status;
}

bool ForceBalanceLp::solve(double mu, ConePolygon polygon, NetworkChoice choice) {
  if (frictionless_ != (mu == 0)) throw InternalError("force balance: mu = 0 needs the frictionless LP, and only it");
  if (!(mu >= 0 && std::isfinite(mu))) throw InternalError("force balance: mu must be finite and non-negative");
  std::fill(forces_.normal.begin(), forces_.normal.end(), 0.0);
  std::fill(forces_.tangential.begin(), forces_.tangential.end(), Vec3::Zero());
  forces_mu_bound_ = 0;
  if (lp_contacts_.empty()) return false;  // nothing can carry load: no LP to solve

  const auto t0 = std::chrono::steady_clock::now();
  const double rim = frictionless_ ? 0.0 : mu * polygon_radius_factor(polygon, facets_);
  const CoinPackedMatrix a = matrix(rim, Closure::mean_force);
  const int nrows = a.getNumRows(), ncols = a.getNumCols();
  std::vector<double> col_lo((size_t)ncols, 0.0), col_hi((size_t)ncols, COIN_DBL_MAX), cost((size_t)ncols, 0.0);
  std::vector<double> row_lo((size_t)nrows, -balance_tol_), row_hi((size_t)nrows, balance_tol_);
  if (!frictionless_) {  // the torque rows are divided by rim s (matrix()): so is their tolerance
    const double torque_tol = balance_tol_ / (rim * rim_column_scale(rim));
    for (int row = 3 * blocks_; row < 6 * blocks_; ++row)
      row_lo[(size_t)row] = -torque_tol, row_hi[(size_t)row] = torque_tol;
  }
  row_lo.back() = row_hi.back() = (double)lp_contacts_.size();  // mean normal force 1
  ClpSimplex& m = normalised_->model;
  m.loadProblem(a, col_lo.data(), col_hi.data(), cost.data(), row_lo.data(), row_hi.data());
  int status = run(*normalised_, mu, strategy_.method == LpStrategy::primal);
  work_.solves += 1;
  if (status == 0 && choice == NetworkChoice::least_friction && !frictionless_) {
    // From the feasible basis: primal simplex on the friction objective (always bounded).
    for (int c = 0; c < ncols; ++c)
      if (c % (facets_ + 1) != 0) m.setObjectiveCoefficient(c, 1.0);  // the rim generators
    status = run(*normalised_, mu, true);
    if (status != 0) throw NotDoneError("the least-friction solve (CLP) lost the feasible network at mu " + num(mu));
  }
  if (status == 0) extract(m.primalColumnSolution(), mu, polygon);
  work_.seconds += seconds_since(t0);
  return status == 0;
}

// Forces from the lambdas, and the smallest mu at which they stay in the polygon: the gauge
// of x = (sum_k lambda_k u_k) / f_n (u_k the unit vertex directions) in the regular K-gon of
// unit vertex radius is max over its facet normals m_f (at 2 pi (f + 1/2) / K) of
// x . m_f / cos(pi/K).
void ForceBalanceLp::extract(const double* lambda, double mu, ConePolygon polygon) {
  const int per_contact = frictionless_ ? 1 : facets_ + 1;
  const double rim = frictionless_ ? 0.0 : mu * polygon_radius_factor(polygon, facets_);
  const double scale = rim_column_scale(rim);
  double gauge_max = 0;
  for (size_t k = 0; k < lp_contacts_.size(); ++k) {
    const double* l = lambda + k * (size_t)per_contact;
    double fn = 0, x1 = 0, x2 = 0;
    for (int g = 0; g < per_contact; ++g) {
      const double lg = std::max(l[g], 0.0) * (g > 0 ? scale : 1.0);  // CLP holds bounds to its tolerance only
      fn += lg;
      if (g > 0) {
        const double theta = 2 * kPi * (g - 1) / facets_;
        x1 += lg * std::cos(theta), x2 += lg * std::sin(theta);
      }
    }
    const size_t c = (size_t)lp_contacts_[k];
    forces_.normal[c] = fn;
    forces_.tangential[c] = rim * (x1 * frame_[k][0] + x2 * frame_[k][1]);
    if (!frictionless_ && fn > 0) {
      double gauge = 0;
      for (int f = 0; f < facets_; ++f) {
        const double phi = 2 * kPi * (f + 0.5) / facets_;
        gauge = std::max(gauge, (x1 * std::cos(phi) + x2 * std::sin(phi)) / fn);
      }
      gauge_max = std::max(gauge_max, gauge / std::cos(kPi / facets_));
    }
  }
  forces_mu_bound_ = mu * std::min(gauge_max, 1.0);
}

ForceBalanceLp::Backbone ForceBalanceLp::backbone(double mu, ConePolygon polygon) {
  if (frictionless_ != (mu == 0)) throw InternalError("force balance: mu = 0 needs the frictionless LP, and only it");
  if (balance_tol_ > 0) throw UsageError("--backbone needs exact balance (--balance-tol 0)");
  Backbone out;
  out.loaded.assign((size_t)net_.spheres, 0);
  if (lp_contacts_.empty()) return out;
  const auto t0 = std::chrono::steady_clock::now();
  const double rim = frictionless_ ? 0.0 : mu * polygon_radius_factor(polygon, facets_);
  const CoinPackedMatrix a = matrix(rim, Closure::backbone);
  const int nrows = a.getNumRows(), ncols = a.getNumCols(), contact_columns = ncols - blocks_;
  const int balance_rows = nrows - blocks_;
  std::vector<double> col_lo((size_t)ncols, 0.0), col_hi((size_t)ncols, COIN_DBL_MAX), cost((size_t)ncols, 0.0);
  std::vector<double> row_lo((size_t)nrows, 0.0), row_hi((size_t)nrows, 0.0);
  for (int blk = 0; blk < blocks_; ++blk) {
    col_hi[(size_t)(contact_columns + blk)] = 1, cost[(size_t)(contact_columns + blk)] = -1;  // max sum u
    row_lo[(size_t)(balance_rows + blk)] = -COIN_DBL_MAX;                                     // u <= load
  }
  backbone_->model.loadProblem(a, col_lo.data(), col_hi.data(), cost.data(), row_lo.data(), row_hi.data());
  const int status = run(*backbone_, mu, strategy_.method == LpStrategy::primal);
  work_.solves += 1;
  if (status != 0)
    throw NotDoneError("the backbone LP (feasible by construction: no load) was called infeasible by CLP");
  const double* x = backbone_->model.primalColumnSolution();
  for (int s = 0; s < net_.spheres; ++s) {
    const int blk = sphere_block_[(size_t)s];
    if (blk >= 0 && x[contact_columns + blk] > 0.5) out.loaded[(size_t)s] = 1, ++out.size;
  }
  // The wrapping of the optimal network (its scale is arbitrary: only which contacts carry load).
  ContactForces f;
  f.normal.assign(net_.contacts.size(), 0.0);
  f.tangential.assign(net_.contacts.size(), Vec3::Zero());
  const size_t per_contact = frictionless_ ? 1 : (size_t)facets_ + 1;
  const double scale = rim_column_scale(rim);
  for (size_t k = 0; k < lp_contacts_.size(); ++k)
    for (size_t g = 0; g < per_contact; ++g)
      f.normal[(size_t)lp_contacts_[k]] += std::max(x[k * per_contact + g], 0.0) * (g > 0 ? scale : 1.0);
  out.wrap_rank = loaded_wrap_rank(net_, f);
  work_.seconds += seconds_since(t0);
  return out;
}

// ---------------------------------------------------------------- mu_min

MuBracket bracket_mu_min(const std::function<MuTest(double)>& test, const MuSearchSettings& s) {
  MuBracket out;
  // lo = 0 means "not yet shown infeasible anywhere above 0".
  double lo = 0, hi = std::numeric_limits<double>::infinity();
  std::vector<double> undecided;  // where a test moved neither end
  auto feasible_at = [&](double mu) {
    MuTest t = test(mu);
    ++out.tests;
    bool moved = false;
    if (t.feasible_at < hi) {
      hi = std::max(t.feasible_at, lo), moved = true;
      out.forces = std::move(t.forces);  // they fit at hi
    }
    if (t.infeasible_to > lo) lo = std::min(t.infeasible_to, hi), moved = true;
    if (!moved) undecided.push_back(mu);
    return hi <= mu;
  };
  // Bracket by decades from mu = 1 (physical mu_min are O(0.01 - 1): a decade step costs
  // fewer tests than bisecting [floor, ceiling], and keeps away from extreme mu): a decade up at a
  // time until a network is found (infeasible at the ceiling: unbounded), then a decade down
  // from the lower of 1 and hi until a test shows that none exists (feasible at the floor: below
  // it). A test that decides nothing (a witness near mu_min) does not stop either walk: a
  // network is easier to find at a larger mu and a certificate at a smaller one, and the band
  // of undecided tests is left to the bisection's rule below. Undecided all the way up or down:
  // stalled.
  const double first = std::clamp(1.0, s.mu_floor, s.mu_ceiling);
  feasible_at(first);
  for (double mu = first; std::isinf(hi) && mu < s.mu_ceiling;) {
    mu = std::min(std::max(mu, lo) * 10, s.mu_ceiling);
    feasible_at(mu);
  }
  if (lo >= s.mu_ceiling) {
    out.unbounded = true;
    out.lo = s.mu_ceiling, out.hi = hi;
    return out;
  }
  for (double mu = std::min(first, hi); std::isfinite(hi) && lo == 0 && mu > s.mu_floor;) {
    mu = std::max(std::min(mu, hi) / 10, s.mu_floor);
    feasible_at(mu);
  }
  out.below_floor = std::isfinite(hi) && lo == 0 && hi <= s.mu_floor;
  out.stalled = std::isinf(hi) || (lo == 0 && !out.below_floor);
  // Bisection. Where tests were undecided (a witness that neither finds a network nor certifies
  // there is none: near mu_min), the band they span is left alone and each side of it bisected,
  // upper side first, until neither side is wider than rtol; the bracket then holds the band.
  while (!out.below_floor && !out.stalled && hi > lo * (1 + s.rtol)) {
    std::vector<double> inside;
    for (double u : undecided)
      if (u > lo && u < hi) inside.push_back(u);
    undecided = inside;
    if (undecided.empty()) {
      feasible_at(std::sqrt(lo * hi));
      continue;
    }
    const double ulo = *std::min_element(undecided.begin(), undecided.end());
    const double uhi = *std::max_element(undecided.begin(), undecided.end());
    if (hi > uhi * (1 + s.rtol))
      feasible_at(std::sqrt(uhi * hi));
    else if (ulo > lo * (1 + s.rtol))
      feasible_at(std::sqrt(lo * ulo));
    else
      out.stalled = true;
  }
  out.lo = out.below_floor ? 0.0 : lo, out.hi = hi;
  return out;
}

MuBracket find_mu_min(ForceBalanceLp* frictionless_lp, ForceBalanceLp& lp, const MuSearchSettings& s) {
  const long solves0 = lp.work().solves + (frictionless_lp ? frictionless_lp->work().solves : 0);
  auto solves = [&]() { return lp.work().solves + (frictionless_lp ? frictionless_lp->work().solves : 0) - solves0; };
  if (frictionless_lp && frictionless_lp->solve(0, s.polygon)) {
    MuBracket out;
    out.frictionless = true;
    out.forces = frictionless_lp->forces();
    out.solves = solves(), out.tests = 1;
    return out;
  }
  // An LP at mu: feasible lowers hi to the mu its forces need (forces_mu_bound), infeasible
  // raises lo to mu.
  MuBracket out = bracket_mu_min(
      [&](double mu) {
        MuTest t;
        if (lp.solve(mu, s.polygon)) {
          t.feasible_at = std::min(mu, lp.forces_mu_bound()), t.forces = lp.forces();
        } else {
          t.infeasible_to = mu;
        }
        return t;
      },
      s);
  if (frictionless_lp) out.tests += 1;
  if (out.unbounded) {
    out.forces = lp.forces();  // zero
  } else if (s.choice == NetworkChoice::least_friction && lp.solve(out.hi, s.polygon, s.choice)) {
    // The returned network: `choice` at hi. Should CLP's tolerances call hi infeasible after
    // all, the last feasible solve's forces (which fit at hi) stand.
    out.forces = lp.forces();
  }
  out.solves = solves();
  return out;
}

}  // namespace sj
