// Energy minimisers for athermal states: FIRE 2.0 and nonlinear conjugate gradients, plain
// or preconditioned.
//
// Both stop on forces, never on energy: near jamming, or after a strain step of 5e-12,
// energies are ~1e-24 and energy differences are pure round-off. The stopping rule is
// the 2-norm of the 3N force vector, |F|_2 <= ftol (LAMMPS's ftol, so that runs can be
// compared at the same tolerance); the largest single-particle force is reported too.
//
// CG is Polak-Ribiere+ with a line search on the directional derivative only
// (g(a) = -F(x + a d) . d = 0, secant steps with a bracket, in the spirit of LAMMPS's
// `min_modify line forcezero`): it needs no energy differences, so it keeps working at
// zero energy. FIRE 2.0 follows Guenole et al., Comput. Mater. Sci. 175, 109584 (2020):
// semi-implicit Euler, initial delay, half-step back on uphill motion, unit masses.
//
// PCG (for jammed states) is the same CG on z = P^{-1} F with a block-diagonal P ~ the
// Hessian supplied by the objective, and each line search starts at the Newton step along
// d from the curvature d^T H d (the objective's, when it has one; otherwise the last step).
// Where the curvature is not positive (an unstable state) or the objective has no
// preconditioner, the search and the directions fall back to those of plain CG.
#pragma once
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

namespace sj {

// Something to minimise: U(x) and F = -grad U, with x of size() = 3N doubles.
class Objective {
 public:
  virtual ~Objective() = default;
  virtual size_t size() const = 0;
  virtual double energy_forces(const double* x, double* f) = 0;
  // Optional, for preconditioned CG: build at x a positive definite approximation P of
  // the Hessian that is cheap to invert; returns false if the objective has none (PCG is
  // then plain CG).
  virtual bool build_preconditioner(const double* /*x*/) { return false; }
  // z = P^{-1} f with the P of the last build_preconditioner.
  virtual void apply_preconditioner(const double* /*f*/, double* /*z*/) const {}
  // Optional: the curvature d^T H d of U along d at x, where x is the point of the last
  // energy_forces call (so that its contacts can be reused); false if not available.
  virtual bool curvature(const double* /*x*/, const double* /*d*/, double& /*c*/) const { return false; }
};

enum class Method { cg, fire, pcg };
Method parse_method(const std::string& name);  // "cg", "fire" or "pcg"; UsageError otherwise
const char* method_name(Method m);

struct MinimizeOptions {
  Method method = Method::cg;
  double ftol = 1e-10;            // on |F|_2, the 2-norm of the 3N force vector
  long max_iterations = 200000;   // iterations (CG line searches or FIRE steps)
  double max_displacement = 0.1;  // largest move of one particle per iteration
  double line_tol = 0.1;          // CG: accept |g(a)| <= line_tol |g(0)|
  // CG near jamming: when a minimisation is still going after this many iterations, the
  // landscape is nearly flat in some direction and conjugacy needs exact line searches:
  // the tolerance drops to tight_line_tol (0 keeps line_tol throughout).
  long tighten_after = 1000;
  double tight_line_tol = 0.01;
  double fire_dt = 0.1;                       // FIRE: initial time step (unit mass, eps = sigma = 1)
  double fire_dt_max = 1.0;                   // FIRE: largest time step
  int fire_n_delay = 5;                       // FIRE: steps before dt may grow, and without dt cuts at the start
  double fire_f_inc = 1.1, fire_f_dec = 0.5;  // FIRE: dt growth and cut factors
  double fire_alpha_start = 0.25, fire_f_alpha = 0.99;  // FIRE: mixing and its decay
  // CG: start each line search at the Newton step -F.d / (d^T H d) where the objective
  // gives the curvature (PCG always does): near a minimum the search then needs one force
  // evaluation instead of about 1.5.
  bool newton_trial = false;
  // PCG: the preconditioner P ~ H (the Hessian) is rebuilt every this many iterations.
  long precondition_every = 50;
  // PCG: plain CG until |F|_2 <= pcg_below, then PCG (infinity: PCG from the start; below
  // ftol: plain CG throughout). Not on the aqs-shear command line yet.
  double pcg_below = std::numeric_limits<double>::infinity();
};

struct MinimizeResult {
  bool converged = false;
  long iterations = 0, evaluations = 0;
  double energy = 0, residual = 0, max_force = 0;  // residual = |F|_2 at the end
  std::string stopped;                             // why it stopped
};

// Work vectors of the minimisers, kept between calls: AQS minimises every step, and
// allocating and freeing 5 x 3N doubles each time costs page faults at N >= 2000.
// CG uses all but velocity; FIRE uses force and velocity.
struct MinimizeWorkspace {
  std::vector<double> position, trial_position;  // current point and line-search trial
  std::vector<double> force, trial_force;        // forces there
  std::vector<double> direction;                 // CG search direction
  std::vector<double> preconditioned;            // PCG: P^{-1} F
  std::vector<double> velocity;                  // FIRE
};

// Minimises in place; x holds 3N doubles.
MinimizeResult minimize(Objective& objective, double* x, const MinimizeOptions& options);
MinimizeResult minimize(Objective& objective, double* x, const MinimizeOptions& options, MinimizeWorkspace& work);

}  // namespace sj
