// Newton's method on the sparse Hessian, for minimisations that start close to a minimum:
// AQS steps near and above jamming, where nonlinear CG needs thousands of force
// evaluations because the Hessian's condition number is large (soft modes ~ 1e-4 of the
// contact stiffness), while a factorised Hessian does not care about conditioning.
//
// From the affinely sheared state x0 (forces F ~ d_gamma), each Newton step solves
//   (H + mu I) dx = F,  x <- x + dx,
// with H the Hessian of the pair potential over the force-bearing contacts. The first
// step is the linear-response predictor of the strain step (H dx_na = dF/dgamma dgamma);
// the next ones correct it (new contacts, the nonlinearity of r = |d|), converging
// quadratically. Zero modes are handled so that the solve is well posed:
//  - the three global translations: the mean force is taken out of F and the mean
//    displacement out of dx, so the net translation stays exactly as CG leaves it (none);
//  - rattlers (fewer than 4 force-bearing contacts to non-rattlers, found iteratively) and
//    free particles: their contacts keep only the normal stiffness v'' n n^T (no negative
//    prestress term), and mu = 1e-10 (relative to the mean diagonal) regularises the
//    directions nothing holds. Their forces lie along their contacts, so they are
//    still relaxed exactly.
//
// Falls back to the existing CG (lib/minimize.hpp) from x0 when Newton is not the right
// tool: the factorisation finds a non-positive pivot (an unstable direction: the plastic
// event of the step), a step would move a particle by more than max_displacement, the
// residual |F|_2 does not fall, the energy rises, or newton_max_steps steps do not reach
// ftol. A fallen-back step gives exactly what CG alone gives from x0. Everything depends
// only on x0 (the symbolic factorisation is reused only for an identical sparsity
// pattern), so --resume stays bit-identical.
#pragma once
#include "minimize.hpp"

namespace sj {

MinimizeResult minimize_newton(PairObjective& objective, double* x, const MinimizeOptions& options,
                               MinimizeWorkspace& work);

}  // namespace sj
