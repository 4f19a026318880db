#include "newton.hpp"

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <memory>

namespace sj {

// What Newton keeps between calls: the sparse matrix (its pattern) and the symbolic
// factorisation, redone only when the pattern of force-bearing contacts changes.
struct NewtonWorkspace {
  using Matrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;
  std::vector<PairStiffness> pairs;  // force-bearing contacts
  std::vector<Eigen::Triplet<double, int>> triplets;
  std::vector<char> rattler;
  Matrix hessian;
  std::vector<int> pattern_outer, pattern_inner;  // of the analysed pattern
  Eigen::SimplicialLDLT<Matrix, Eigen::Lower, Eigen::AMDOrdering<int>> ldlt;
  Eigen::VectorXd rhs, step;
};

namespace {

// Relative Tikhonov shift of the Hessian: makes the rattlers' free directions solvable
// without touching modes that a contact network holds (the softest ones near jamming
// are ~1e-4 of the contact stiffness).
constexpr double kShift = 1e-6;

double dot(const std::vector<double>& a, const std::vector<double>& b) {
  double s0 = 0, s1 = 0, s2 = 0, s3 = 0;
  size_t k = 0, n = a.size();
  for (; k + 4 <= n; k += 4) {
    s0 += a[k] * b[k];
    s1 += a[k + 1] * b[k + 1];
    s2 += a[k + 2] * b[k + 2];
    s3 += a[k + 3] * b[k + 3];
  }
  for (; k < n; ++k) s0 += a[k] * b[k];
  return (s0 + s1) + (s2 + s3);
}

double max_norm3(const double* v, size_t n) {
  double m = 0;
  for (size_t k = 0; k < n; k += 3) m = std::max(m, v[k] * v[k] + v[k + 1] * v[k + 1] + v[k + 2] * v[k + 2]);
  return std::sqrt(m);
}

// Rattlers: particles with fewer than d + 1 = 4 contacts to non-rattlers, removed
// iteratively (removing one can make its neighbours rattlers).
void find_rattlers(const std::vector<PairStiffness>& pairs, size_t particles, std::vector<char>& rattler) {
  rattler.assign(particles, 0);
  std::vector<int> count(particles);
  for (bool changed = true; changed;) {
    changed = false;
    std::fill(count.begin(), count.end(), 0);
    for (const PairStiffness& p : pairs) {
      if (p.i == p.j || rattler[(size_t)p.i] || rattler[(size_t)p.j]) continue;
      ++count[(size_t)p.i], ++count[(size_t)p.j];
    }
    for (size_t i = 0; i < particles; ++i)
      if (!rattler[i] && count[i] < 4) rattler[i] = 1, changed = true;
  }
}

// Lower triangle of H + mu I over the listed pairs (in list order, so the sums are
// deterministic). Pair block K = normal n n^T + tangential (I - n n^T); H_ii += K,
// H_jj += K, H_ij = H_ji -= K.
void assemble(NewtonWorkspace& w, size_t dof, bool prestress) {
  const size_t particles = dof / 3;
  find_rattlers(w.pairs, particles, w.rattler);
  w.triplets.clear();
  std::vector<double> diag(dof, 0.0);
  for (const PairStiffness& p : w.pairs) {
    if (p.i == p.j) continue;  // a sphere and its own image: d does not depend on x
    const bool loose = !prestress || w.rattler[(size_t)p.i] || w.rattler[(size_t)p.j];
    const double kt = loose ? 0.0 : p.tangential;
    double k[3][3];
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) k[a][b] = (p.normal - kt) * p.n[a] * p.n[b] + (a == b ? kt : 0.0);
    const int lo = std::min(p.i, p.j), hi = std::max(p.i, p.j);
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) {
        w.triplets.emplace_back(3 * hi + a, 3 * lo + b, -k[a][b]);
        if (a >= b) {
          if (a == b) {
            diag[(size_t)(3 * lo + a)] += k[a][a];
            diag[(size_t)(3 * hi + a)] += k[a][a];
          } else {
            w.triplets.emplace_back(3 * lo + a, 3 * lo + b, k[a][b]);
            w.triplets.emplace_back(3 * hi + a, 3 * hi + b, k[a][b]);
          }
        }
      }
  }
  double mean_diag = 0;
  for (double d : diag) mean_diag += d;
  mean_diag = dof ? mean_diag / (double)dof : 0.0;
  const double mu = kShift * (mean_diag > 0 ? mean_diag : 1.0);
  for (size_t k = 0; k < dof; ++k) w.triplets.emplace_back((int)k, (int)k, diag[k] + mu);
  w.hessian.resize((int)dof, (int)dof);
  w.hessian.setFromTriplets(w.triplets.begin(), w.triplets.end());
}

// Factorises; false if some pivot is not positive (H is not positive definite on the
// contact network: the state is at or past an instability).
bool factorize(NewtonWorkspace& w) {
  const NewtonWorkspace::Matrix& h = w.hessian;
  const bool same_pattern =
      (int)w.pattern_outer.size() == h.outerSize() + 1 && (int)w.pattern_inner.size() == h.nonZeros() &&
      std::equal(w.pattern_outer.begin(), w.pattern_outer.end(), h.outerIndexPtr()) &&
      std::equal(w.pattern_inner.begin(), w.pattern_inner.end(), h.innerIndexPtr());
  if (!same_pattern) {
    w.ldlt.analyzePattern(h);
    w.pattern_outer.assign(h.outerIndexPtr(), h.outerIndexPtr() + h.outerSize() + 1);
    w.pattern_inner.assign(h.innerIndexPtr(), h.innerIndexPtr() + h.nonZeros());
  }
  w.ldlt.factorize(h);
  if (w.ldlt.info() != Eigen::Success) return false;
  const Eigen::VectorXd& d = w.ldlt.vectorD();
  long neg = 0; double dmin = 1e300;
  for (Eigen::Index k = 0; k < d.size(); ++k) { if (!(d[k] > 0)) ++neg; dmin = std::min(dmin, d[k]); }
  long ratt = 0; for (char c : w.rattler) ratt += c;
  if (std::getenv("SJ_NEWTON_DEBUG")) std::fprintf(stderr, "factorize: %ld non-positive pivots, min %g, rattlers %ld, pairs %zu\n", neg, dmin, ratt, w.pairs.size());
  return neg == 0;
}

// Removes the mean of each Cartesian component (the global translations).
void remove_translation(double* v, size_t dof) {
  const size_t particles = dof / 3;
  if (particles == 0) return;
  for (int a = 0; a < 3; ++a) {
    double mean = 0;
    for (size_t i = 0; i < particles; ++i) mean += v[3 * i + (size_t)a];
    mean /= (double)particles;
    for (size_t i = 0; i < particles; ++i) v[3 * i + (size_t)a] -= mean;
  }
}


// One Newton step from x with forces f: dx solves (H + mu I) dx = F over the pairs
// overlapping at x. False if the factorisation is not positive definite.
bool newton_step(NewtonWorkspace& w, const std::vector<double>& f, size_t n) {
  std::copy(f.begin(), f.end(), w.rhs.data());
  assemble(w, n, true);
  if (!factorize(w)) return false;
  remove_translation(w.rhs.data(), n);
  w.step = w.ldlt.solve(w.rhs);
  remove_translation(w.step.data(), n);
  return true;
}

// Newton steps from x (forces f, energy e) until |F|_2 <= ftol. On success x, f, e hold
// the minimum; on failure they are left as they were and `why` says what went wrong.
bool newton_phase(PairObjective& obj, const MinimizeOptions& o, MinimizeWorkspace& w, double& energy, double& ff,
                  MinimizeResult& r, long& evaluations, std::string& why) {
  NewtonWorkspace& nw = *w.newton;
  const size_t n = obj.size();
  std::vector<double>&x = w.position, &x_trial = w.trial_position, &f = w.force, &f_trial = w.trial_force;
  std::vector<double>& x_start = w.direction;  // restored on failure
  std::vector<double>& f_start = w.velocity;
  x_start = x, f_start = f;
  const double e_start = energy, ff_start = ff;
  const double ftol2 = o.ftol * o.ftol;
  for (int k = 0; ff > ftol2; ++k) {
    if (k >= o.newton_max_steps) {
      why = "no convergence in " + std::to_string(o.newton_max_steps) + " Newton steps";
      break;
    }
    obj.pair_stiffness(x.data(), 0.0, nw.pairs);
    ++r.factorizations;
    if (!newton_step(nw, f, n)) {
      why = "Hessian not positive definite";
      break;
    }
    if (!(max_norm3(nw.step.data(), n) <= o.max_displacement)) {
      why = "Newton step beyond the displacement cap";
      break;
    }
    for (size_t q = 0; q < n; ++q) x_trial[q] = x[q] + nw.step[(Eigen::Index)q];
    const double e_trial = obj.energy_forces(x_trial.data(), f_trial.data());
    ++evaluations;
    const double ff_trial = dot(f_trial, f_trial);
    if (std::getenv("SJ_NEWTON_DEBUG"))
      std::fprintf(stderr, "  newton %d |F| %g -> %g pairs %zu\n", k, std::sqrt(ff), std::sqrt(ff_trial), nw.pairs.size());
    if (!(ff_trial < ff)) {
      why = "residual did not fall";
      break;
    }
    // Energies are compared with a relative slack: near zero energy they are round-off.
    if (e_trial > energy + 1e-12 * std::abs(energy)) {
      why = "energy rose";
      break;
    }
    x.swap(x_trial), f.swap(f_trial);
    energy = e_trial, ff = ff_trial;
  }
  if (ff <= ftol2) return true;
  x = x_start, f = f_start, energy = e_start, ff = ff_start;
  return false;
}

}  // namespace

MinimizeResult minimize_newton(PairObjective& obj, double* x_out, const MinimizeOptions& o, MinimizeWorkspace& w) {
  if (!w.newton) w.newton = std::make_shared<NewtonWorkspace>();
  NewtonWorkspace& nw = *w.newton;
  const size_t n = obj.size();
  w.position.assign(x_out, x_out + n);
  for (auto* v : {&w.force, &w.trial_position, &w.trial_force}) v->resize(n);
  nw.rhs.resize((Eigen::Index)n);
  MinimizeResult r;
  long evaluations = 1, cg_iterations = 0;
  double energy = obj.energy_forces(w.position.data(), w.force.data());
  double ff = dot(w.force, w.force);
  const double ftol2 = o.ftol * o.ftol;
  std::string why;
  MinimizeOptions cg = o;
  cg.method = Method::cg;
  // Newton from the start (the linear-response predictor of the strain step), then
  // alternate: newton_cg_every CG iterations, which settle the contacts, and Newton.
  for (int attempt = 0; ff > ftol2; ++attempt) {
    if (newton_phase(obj, o, w, energy, ff, r, evaluations, why)) break;
    if (attempt >= o.newton_attempts || cg_iterations >= o.max_iterations) {
      r.fell_back = true;
      cg.max_iterations = o.max_iterations - cg_iterations;
    } else {
      cg.max_iterations = std::min(o.newton_cg_every, o.max_iterations - cg_iterations);
    }
    // CG works on its own vectors: hand it the current point.
    std::vector<double> xc = w.position;
    const MinimizeResult c = minimize(obj, xc.data(), cg, w);
    cg_iterations += c.iterations, evaluations += c.evaluations;
    w.position = xc;
    energy = obj.energy_forces(w.position.data(), w.force.data());
    ++evaluations;
    ff = dot(w.force, w.force);
    if (r.fell_back) {
      if (std::getenv("SJ_NEWTON_DEBUG")) std::fprintf(stderr, "newton: fell back (%s)\n", why.c_str());
      r.stopped = c.stopped + " (Newton: " + why + ", then CG)";
      break;
    }
  }
  r.converged = ff <= ftol2;
  if (r.converged && !r.fell_back) r.stopped = "force tolerance";
  if (!r.converged && r.stopped.empty()) r.stopped = "Newton and CG: " + why;
  r.iterations += cg_iterations;
  r.energy = energy;
  r.residual = std::sqrt(ff);
  r.max_force = max_norm3(w.force.data(), n);
  r.evaluations = evaluations;
  std::copy(w.position.begin(), w.position.end(), x_out);
  return r;
}

}  // namespace sj
