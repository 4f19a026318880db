#include "minimize.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "errors.hpp"
#include "simd.hpp"

namespace sj {

Method parse_method(const std::string& name) {
  if (name == "cg") return Method::cg;
  if (name == "fire") return Method::fire;
  if (name == "pcg") return Method::pcg;
  throw UsageError("--min must be cg, pcg or fire, not '" + name + "'");
}

const char* method_name(Method m) { return m == Method::cg ? "cg" : m == Method::pcg ? "pcg" : "fire"; }

namespace {

// The vector operations of CG run in four lanes (lib/simd.hpp): the four lanes are the four
// partial sums of a dot product in every clone, so results are bitwise those of scalar code.
using v4 = Lanes4;

// Dot product with four partial sums (the lanes): a single running sum is a chain of
// dependent additions (4 cycles each), the slowest part of a CG iteration at N = 2000. The
// order of summation is fixed, so results stay deterministic.
SJ_VECTOR_CLONES double dot(const double* a, const double* b, size_t n) {
  v4 s = {0, 0, 0, 0}, va, vb;
  size_t k = 0;
  for (; k + 4 <= n; k += 4) {
    load4(a + k, va), load4(b + k, vb);
    s += va * vb;
  }
  double s0 = s[0], s1 = s[1], s2 = s[2], s3 = s[3];
  for (; k < n; ++k) s0 += a[k] * b[k];
  return fixed_sum(s0, s1, s2, s3);
}
double dot(const std::vector<double>& a, const std::vector<double>& b) { return dot(a.data(), b.data(), a.size()); }

// The three products a line-search trial needs of its force t: t.d (the slope), t.t and t.f (f
// the force at the start: Polak-Ribiere's numerator), in one pass that reads t once. Each sum
// keeps dot()'s four partial sums and their order, so the values are bitwise dot()'s.
struct TrialDots {
  double td = 0, tt = 0, tf = 0;
};
SJ_VECTOR_CLONES TrialDots trial_dots(const double* t, const double* d, const double* f, size_t n) {
  v4 a = {0, 0, 0, 0}, b = {0, 0, 0, 0}, c = {0, 0, 0, 0}, vt, vd, vf;
  size_t k = 0;
  for (; k + 4 <= n; k += 4) {
    load4(t + k, vt), load4(d + k, vd), load4(f + k, vf);
    a += vt * vd, b += vt * vt, c += vt * vf;
  }
  double a0 = a[0], a1 = a[1], a2 = a[2], a3 = a[3];
  double b0 = b[0], b1 = b[1], b2 = b[2], b3 = b[3];
  double c0 = c[0], c1 = c[1], c2 = c[2], c3 = c[3];
  for (; k < n; ++k) a0 += t[k] * d[k], b0 += t[k] * t[k], c0 += t[k] * f[k];
  return {fixed_sum(a0, a1, a2, a3), fixed_sum(b0, b1, b2, b3), fixed_sum(c0, c1, c2, c3)};
}

// The new CG direction d = s + beta d, and in the same pass -f.d (the next line search's
// initial slope, in dot()'s order: bitwise dot()) and the largest per-particle |d| (the
// displacement cap). Chunks of 12 numbers are 4 particles and 3 rounds of dot()'s 4 lanes.
SJ_VECTOR_CLONES double update_direction(const double* s, double beta, double* d, const double* f, size_t n,
                                         double& dmax) {
  v4 sum = {0, 0, 0, 0}, vs, vd, vf;
  double m = 0;
  const v4 b = {beta, beta, beta, beta};
  auto norm2 = [&](size_t k) { return d[k] * d[k] + d[k + 1] * d[k + 1] + d[k + 2] * d[k + 2]; };
  const size_t n12 = n - n % 12;
  size_t k = 0;
  for (; k < n12; k += 12) {
    for (size_t u = 0; u < 12; u += 4) {
      load4(s + k + u, vs), load4(d + k + u, vd), load4(f + k + u, vf);
      vd = vs + b * vd;
      store4(d + k + u, vd);
      sum += vf * vd;
    }
    m = std::max(std::max(std::max(m, norm2(k)), norm2(k + 3)), std::max(norm2(k + 6), norm2(k + 9)));
  }
  double s0 = sum[0], s1 = sum[1], s2 = sum[2], s3 = sum[3];
  for (size_t q = k; q < n; ++q) d[q] = s[q] + beta * d[q];
  for (size_t q = k; q + 3 <= n; q += 3) m = std::max(m, norm2(q));
  for (; k + 4 <= n; k += 4) {
    s0 += f[k] * d[k];
    s1 += f[k + 1] * d[k + 1];
    s2 += f[k + 2] * d[k + 2];
    s3 += f[k + 3] * d[k + 3];
  }
  for (; k < n; ++k) s0 += f[k] * d[k];
  dmax = std::sqrt(m);
  return -fixed_sum(s0, s1, s2, s3);
}

// y = x + a d.
SJ_VECTOR_CLONES void axpy(const double* x, double a, const double* d, double* y, size_t n) {
  const v4 av = {a, a, a, a};
  v4 vx, vd;
  size_t k = 0;
  for (; k + 4 <= n; k += 4) {
    load4(x + k, vx), load4(d + k, vd);
    store4(y + k, vx + av * vd);
  }
  for (; k < n; ++k) y[k] = x[k] + a * d[k];
}

// Largest per-particle norm of a 3N vector.
double max_norm3(const std::vector<double>& v) {
  double m = 0;
  for (size_t k = 0; k < v.size(); k += 3) m = std::max(m, v[k] * v[k] + v[k + 1] * v[k + 1] + v[k + 2] * v[k + 2]);
  return std::sqrt(m);
}

struct Evaluator {
  Objective& obj;
  long evaluations = 0;
  double operator()(const double* x, std::vector<double>& f) {
    ++evaluations;
    return obj.energy_forces(x, f.data());
  }
};

void finish(MinimizeResult& r, double energy, const std::vector<double>& f, long evaluations) {
  r.energy = energy;
  r.residual = std::sqrt(dot(f, f));
  r.max_force = max_norm3(f);
  r.evaluations = evaluations;
}

// ---- nonlinear conjugate gradients (Polak-Ribiere+) ----
//
// The line search is split the way LAMMPS keeps its linemin_* apart: the bracket it keeps,
// the choice of the next trial step, and the search loop; minimize_cg only chooses
// directions.

// The bracket of the force-only line search on g(a) = -F(x + a d) . d: g(lo) < 0 always;
// once a trial went uphill, hi >= 0 with g(hi) > 0 and the root lies in (lo, hi).
struct LineBracket {
  double lo, g_lo, hi = -1, g_hi = 0;
  bool closed() const { return hi >= 0; }
  double secant() const { return lo - g_lo * (hi - lo) / (g_hi - g_lo); }
};

enum class LineStep { trial, accept_capped, give_up };

// After the trial a (with g(a) not yet small): narrows the bracket and sets `next`, the
// next trial step. Returns accept_capped when a downhill trial already sits at the
// displacement cap, give_up when the steps stall.
LineStep linemin_next(LineBracket& b, double a, double g, double alpha_cap, double& next) {
  if (g < 0) {
    // Still downhill: extrapolate by a secant through (lo, a), at most 4x further.
    const double prev_a = b.lo, prev_g = b.g_lo;
    b.lo = a, b.g_lo = g;
    if (b.closed()) {
      next = b.secant();
    } else {
      next = (g > prev_g) ? a - g * (a - prev_a) / (g - prev_g) : 4 * a;
      next = std::min(next, 4 * a);
      if (a >= alpha_cap) return LineStep::accept_capped;  // capped: take it and go on
      next = std::min(next, alpha_cap);
    }
  } else {
    b.hi = a, b.g_hi = g;
    next = b.secant();
  }
  // Keep strictly inside a bracket (secant steps can stall at an end).
  if (b.closed()) {
    const double width = b.hi - b.lo;
    next = std::min(std::max(next, b.lo + 0.01 * width), b.hi - 0.01 * width);
  }
  if (!(next > 0) || next == a) return LineStep::give_up;
  return LineStep::trial;
}

// The last trial of a line search: step a and g(a) there; x_trial / f_trial hold the
// point and its forces, energy its energy.
struct LineResult {
  bool accepted = false;
  double a = 0, g = 0, energy = 0;
  double tt = 0, tf = 0;  // F(x + a d) . F(x + a d) and F(x + a d) . F(x) of the last trial
};

// Secant search along d from x for |g(a)| <= line_tol |g0| (at most 40 trials), starting
// at a_start <= alpha_cap.
LineResult linemin_secant(Evaluator& eval, const std::vector<double>& x, const std::vector<double>& f,
                          const std::vector<double>& d, double g0, double a_start, double alpha_cap, double line_tol,
                          std::vector<double>& x_trial, std::vector<double>& f_trial) {
  const size_t n = x.size();
  LineBracket bracket{0, g0};
  LineResult r;
  double a = a_start;
  for (int ls = 0; ls < 40; ++ls) {
    axpy(x.data(), a, d.data(), x_trial.data(), n);
    r.energy = eval(x_trial.data(), f_trial);
    r.a = a;
    const TrialDots t = trial_dots(f_trial.data(), d.data(), f.data(), n);
    r.g = -t.td, r.tt = t.tt, r.tf = t.tf;
    if (std::abs(r.g) <= line_tol * std::abs(g0)) {
      r.accepted = true;
      break;
    }
    double next;
    const LineStep s = linemin_next(bracket, a, r.g, alpha_cap, next);
    if (s == LineStep::accept_capped) {
      r.accepted = true;
      break;
    }
    if (s == LineStep::give_up) break;
    a = next;
  }
  return r;
}

MinimizeResult minimize_cg(Objective& obj, double* x_out, const MinimizeOptions& o, MinimizeWorkspace& w) {
  // Vectors: x / f at the current point, the trial point of the line search and its
  // forces (swapped on acceptance, never copied), d the search direction. The loops are
  // fused so that an iteration makes about five passes over the 3N numbers besides the
  // force evaluations.
  //
  // Preconditioned (Method::pcg): z = P^{-1} F replaces F in the directions and in
  // Polak-Ribiere's beta = z.(F - F_old) / z_old.F_old, with P ~ the Hessian rebuilt every
  // precondition_every iterations; the line search is the same.
  const size_t n = obj.size();
  Evaluator eval{obj};
  std::vector<double>& x = w.position;
  std::vector<double>& x_trial = w.trial_position;
  std::vector<double>& f = w.force;
  std::vector<double>& f_trial = w.trial_force;
  std::vector<double>& d = w.direction;
  std::vector<double>& z = w.preconditioned;
  x.assign(x_out, x_out + n);
  for (auto* v : {&x_trial, &f, &f_trial, &d}) v->resize(n);
  MinimizeResult r;
  double energy = eval(x.data(), f);
  // PCG starts as plain CG while |F|_2 > pcg_below (so that the path towards the basin is
  // CG's: where the affine step opens contacts, the two paths can end in different minima),
  // then switches once.
  const double ftol2 = o.ftol * o.ftol;
  bool pcg_pending = o.method == Method::pcg;
  bool pc = false, newton_trial = o.newton_trial;
  auto switch_to_pcg = [&]() {
    pcg_pending = false;
    newton_trial = true;
    pc = obj.build_preconditioner(x.data());
    if (pc) z.resize(n);
  };
  if (pcg_pending && dot(f, f) <= o.pcg_below * o.pcg_below) switch_to_pcg();
  // zf = z.F (F.F without a preconditioner): the denominator of the next beta.
  auto precondition = [&](const std::vector<double>& force) {
    if (!pc) return dot(force, force);
    obj.apply_preconditioner(force.data(), z.data());
    return dot(z, force);
  };
  double ff = dot(f, f), zf = precondition(f);
  auto steepest = [&]() {  // d = P^{-1} F (F without a preconditioner)
    d = pc ? z : f;
  };
  steepest();
  double g0 = -zf, dmax = max_norm3(d);
  // Harmonic contacts have unit stiffness: a ~ 1 / (contacts) along F, ~1 along P^{-1} F.
  double alpha_guess = pc ? 1.0 : 0.1;
  int failures = 0;
  while (ff > ftol2) {
    if (r.iterations >= o.max_iterations) {
      r.stopped = "iteration limit";
      break;
    }
    ++r.iterations;
    const double line_tol =
        (o.tighten_after > 0 && r.iterations > o.tighten_after) ? std::min(o.line_tol, o.tight_line_tol) : o.line_tol;
    if (!(g0 < 0)) {  // not a descent direction: restart along the (preconditioned) force
      steepest();
      g0 = -zf, dmax = max_norm3(d);
    }
    const double alpha_cap = o.max_displacement / dmax;
    // The first trial: the Newton step -g0 / (d^T H d) along d where the curvature is
    // known and positive (exact for a quadratic), otherwise the last accepted step.
    double a_start = alpha_guess, curv = 0;
    if (newton_trial && obj.curvature(x.data(), d.data(), curv) && curv > 0) a_start = -g0 / curv;
    const LineResult line =
        linemin_secant(eval, x, f, d, g0, std::min(a_start, alpha_cap), alpha_cap, line_tol, x_trial, f_trial);
    if (!line.accepted && !(std::abs(line.g) < std::abs(g0))) {
      // No progress along d: restart along the (preconditioned) force. Three times in a row means
      // round-off has the last word.
      steepest();
      g0 = -zf, dmax = max_norm3(d);
      alpha_guess = pc ? 1.0 : 0.1;
      if (++failures >= 3) {
        r.stopped = "line search made no progress (round-off floor of the forces)";
        break;
      }
      continue;
    }
    failures = 0;
    alpha_guess = line.a;
    energy = line.energy;
    x.swap(x_trial);
    if (pc && o.precondition_every > 0 && r.iterations % o.precondition_every == 0) obj.build_preconditioner(x.data());
    if (pcg_pending && line.tt <= o.pcg_below * o.pcg_below) {
      // Switch: restart along P^{-1} F at the new point.
      f.swap(f_trial);
      switch_to_pcg();
      ff = dot(f, f), zf = precondition(f);
      steepest();
      g0 = -zf, dmax = max_norm3(d);
      alpha_guess = 1.0;
      continue;
    }
    // Polak-Ribiere+: beta = max(0, z.(F - F_old) / z_old.F_old); f_trial is the new force.
    const double ff_new = line.tt;
    // zf_new = z.F and z_fold = z.F_old with the new z (z = F without a preconditioner).
    double zf_new, z_fold;
    if (pc) {
      zf_new = precondition(f_trial);
      z_fold = dot(z, f);
    } else {
      zf_new = ff_new, z_fold = line.tf;
    }
    const double beta = (r.iterations % (long)n == 0) ? 0.0 : std::max(0.0, (zf_new - z_fold) / zf);
    ff = ff_new, zf = zf_new;
    f.swap(f_trial);
    g0 = update_direction((pc ? z : f).data(), beta, d.data(), f.data(), n, dmax);
  }
  r.converged = ff <= ftol2;
  if (r.converged) r.stopped = "force tolerance";
  std::copy(x.begin(), x.end(), x_out);
  finish(r, energy, f, eval.evaluations);
  return r;
}

// ---- FIRE 2.0 ----

MinimizeResult minimize_fire(Objective& obj, double* x, const MinimizeOptions& o, MinimizeWorkspace& w) {
  const size_t n = obj.size();
  Evaluator eval{obj};
  std::vector<double>& f = w.force;
  std::vector<double>& v = w.velocity;
  f.resize(n);
  v.assign(n, 0.0);
  MinimizeResult r;
  double energy = eval(x, f);
  const double ftol2 = o.ftol * o.ftol;
  const int n_delay = o.fire_n_delay;
  const double f_inc = o.fire_f_inc, f_dec = o.fire_f_dec, alpha_start = o.fire_alpha_start, f_alpha = o.fire_f_alpha;
  const double dt_min = 0.02 * o.fire_dt;
  double dt = o.fire_dt, alpha = alpha_start, ff = dot(f, f);
  long positive = 0;
  while (ff > ftol2) {
    if (r.iterations >= o.max_iterations) {
      r.stopped = "iteration limit";
      break;
    }
    ++r.iterations;
    const double power = dot(f, v);
    if (power > 0) {
      if (++positive > n_delay) {
        dt = std::min(dt * f_inc, o.fire_dt_max);
        alpha *= f_alpha;
      }
    } else {
      positive = 0;
      if (r.iterations > n_delay) {  // initial delay: no dt cut in the first steps
        dt = std::max(dt * f_dec, dt_min);
        alpha = alpha_start;
      }
      for (size_t k = 0; k < n; ++k) x[k] -= 0.5 * dt * v[k];  // half step back
      std::fill(v.begin(), v.end(), 0.0);
    }
    // Semi-implicit Euler, then the FIRE mixing of v towards the force direction.
    for (size_t k = 0; k < n; ++k) v[k] += dt * f[k];
    const double vnorm = std::sqrt(dot(v, v)), fnorm = std::sqrt(ff);
    if (fnorm > 0)
      for (size_t k = 0; k < n; ++k) v[k] = (1 - alpha) * v[k] + alpha * vnorm * f[k] / fnorm;
    // Cap the largest single move.
    const double vmax = max_norm3(v);
    const double scale = vmax * dt > o.max_displacement ? o.max_displacement / (vmax * dt) : 1.0;
    for (size_t k = 0; k < n; ++k) x[k] += scale * dt * v[k];
    energy = eval(x, f);
    ff = dot(f, f);
    if (!std::isfinite(ff)) throw NotDoneError("FIRE diverged (non-finite forces): lower --fire-dt");
  }
  r.converged = ff <= ftol2;
  if (r.converged) r.stopped = "force tolerance";
  finish(r, energy, f, eval.evaluations);
  return r;
}

}  // namespace

MinimizeResult minimize(Objective& objective, double* x, const MinimizeOptions& options, MinimizeWorkspace& work) {
  if (!(options.ftol > 0)) throw UsageError("the force tolerance must be positive");
  return options.method == Method::fire ? minimize_fire(objective, x, options, work)
                                        : minimize_cg(objective, x, options, work);
}

MinimizeResult minimize(Objective& objective, double* x, const MinimizeOptions& options) {
  MinimizeWorkspace work;
  return minimize(objective, x, options, work);
}

}  // namespace sj
