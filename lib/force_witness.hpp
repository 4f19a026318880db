// A balanced force network found near given forces: the paper's "we solve the force balance
// equations for the steady state configurations using the DEM generated forces as initial
// guesses" (tools/force-balance --guess; docs/force-balance.md, "A witness from the file's
// forces").
//
// The guess (per contact, e.g. the forces a DEM run ends with) balances only approximately
// (to ~1e-6 of the mean force at rest, ~1e-2 after T = 200 of a sheared state) and may have
// sliding contacts exactly on the Coulomb cone. Sought: a point of
//   S: networks with zero net force and torque / radius on every sphere (3 force components
//      per contact in the LP); P_S(f) = f - A^T (A A^T)^-1 A f, the nearest such network, by one
//      sparse Cholesky factorisation of A A^T (A the 6 B x 3 C equilibrium matrix; CHOLMOD,
//      lib/sparse_cholesky), and
//   K: per contact the cone |f_t| <= rho (1 - margin) f_n: inside the true cone in |f_t|,
// by Douglas-Rachford splitting from z = guess: y = P_S(z), z += P_K(2 y - z) - y (the sequence of
// z Anderson-accelerated, lib/anderson_acceleration.hpp; WitnessSettings::anderson_memory), stopping at
// the first balanced y inside the cone |f_t| <= rho f_n, f_n >= 0 to 1e-10 of the mean normal
// force (then clipped into it and checked for balance to `accept`). It is a certificate, not a
// verdict: found means "feasible", checked in double (balance_residual); not found means
// nothing, and the LP decides. Balance is homogeneous, so the network is scaled to mean normal
// force 1 over the contacts in the LP, as the LP's.
//
// Where no network exists the same iterates give the opposite certificate (Farkas): where S'
// (S with the total normal force fixed) and K do not meet, Douglas-Rachford's step z_{k+1} - z_k
// tends to the gap vector v between them, and v = A^T y0 + t c (c the load row). From it
// y = -y0 / t is a virtual motion of the spheres (a displacement and a rotation times the radius
// per sphere; the relative motion at contact c is g_c = (A^T y)_c) with
//   g_c . n_c > rho |g_c - (g_c . n_c) n_c|   at every contact in the LP:
// every contact opens by more than rho times its slip. For a balanced network f in the cones,
// sum_c g_c . f_c = y . (A f) = 0, while each term is >= f_n (g_n - rho |g_t|) >= 0 and one is
// positive unless f = 0: no network exists. The test is made on g = A^T y computed from y, in
// double, with a margin of 1e-9 of max |g_c| (rounding is ~1e-16 of it); it is a verdict
// ("infeasible"), not a search result, and the LP is not needed. It is tried every
// `certificate_every` rounds and where the search stops without a network (skipped, with no
// solve, where the step's own margin is below -0.05: it is certify's once DR has converged).
// Each round's projection onto S' is refined from the last round's (P_S is linear, and what a
// solve leaves lies in the range of A^T, which the next projection removes): about one solve a
// round.
#pragma once
#include <functional>
#include <memory>
#include <string>

#include "force_balance.hpp"

namespace sj {

struct WitnessSettings {
  int max_rounds = 3000;              // Douglas-Rachford rounds (~6 ms each at N = 2000)
  double margin = 1e-3;               // K: radius rho (1 - margin)
  double accept = 1e-9;               // largest net force and torque / radius accepted, over the mean normal force
  int certificate_every = 25;         // rounds between tries of the infeasibility certificate (0: never)
  bool stop_without_progress = true;  // stop when the cone violation no longer falls (below), not at max_rounds
  int dual_rounds = 0;  // then, undecided: rounds of the search for the opposite certificate itself (0: none)
  double certificate_margin = 1e-9;  // min_c (g_n - rho |g_t|) required, over max_c |g_c|
  int anderson_memory = 5;  // Anderson acceleration of both searches' rounds from this many past steps (0: plain)
};

struct Witness {
  bool found = false;
  bool infeasible = false;         // a virtual motion opening every contact by more than rho |slip|: no network
  double certified_mu = 0;         // infeasible: the same motion holds for every radius up to this (>= rho)
  double certificate_margin = -1;  // the best certificate tried: min_c (g_n - rho |g_t|) / max_c |g_c|
  int certificate_tries = 0;       // certifications computed (three solves each)
  ContactForces forces;            // per contact of the network (zero outside the LP), mean f_n 1; zero unless found
  int rounds = 0;                  // Douglas-Rachford rounds (projections onto S) made
  int rejected = 0;                // Anderson steps rejected (their round's residual rose; the plain step taken)
  int dual_rounds = 0;             // of the search for a certificate (WitnessSettings::dual_rounds)
  long solves = 0;                 // sparse triangular solve pairs (A A^T y = r) of both searches and the certificates
  double guess_residual_force = 0, guess_residual_torque = 0;  // of the guess on the LP's spheres, over its mean f_n
  double cone_violation = 0;  // last balanced iterate: max over contacts of (|f_t| - rho f_n)+ over the mean f_n
  BalanceResidual residual;   // of the returned network (found) or the last balanced iterate
  long spheres = 0, contacts = 0;
  double seconds = 0;
  std::string stopped = "no contacts in the LP";  // why the search ended ("found", or "infeasible ..." when certified)
};

// The parts of the search that do not depend on the guess or on rho: the contacts in the LP,
// the equilibrium matrix A and the factorisation of A A^T (~1 s at N = 2000), made once and
// used by every search on the network (a search over mu, `find-mu`, tries many rho).
class WitnessSearch {
 public:
  WitnessSearch(const ContactNetwork& net, const GeometricRattlers& rattlers, bool frictionless);
  ~WitnessSearch();
  WitnessSearch(const WitnessSearch&) = delete;
  WitnessSearch& operator=(const WitnessSearch&) = delete;
  // As balanced_network_near, on this network; rho = 0 exactly when the search is frictionless.
  Witness near(const ContactForces& guess, double rho, const WitnessSettings& s = WitnessSettings()) const;
  double setup_seconds() const { return setup_seconds_; }

 private:
  struct Problem;
  std::unique_ptr<Problem> p_;
  double setup_seconds_ = 0;
};

// rho = 0: the frictionless problem (normal forces only, force rows only); otherwise the cone
// |f_t| <= rho f_n (the true Coulomb cone at rho = mu, the disc inside the inscribed K-gon at
// rho = mu cos(pi/K)). `rattlers` as for the LP (find_geometric_rattlers): their contacts
// are left out and their spheres carry no balance rows.
Witness balanced_network_near(const ContactNetwork& net, const GeometricRattlers& rattlers, const ContactForces& guess,
                              double rho, const WitnessSettings& s = WitnessSettings());

// mu_min from witnesses (force-balance --find-mu with the file's forces): find_mu_min's
// search (bracket_mu_min) with every test made first by a witness search in the true cone at mu,
// from the guess or the last network found: found, hi falls to that network's own largest
// |f_t| / f_n; certified infeasible, lo rises to the largest radius its motion certifies. Where
// neither is reached (near mu_min, where Douglas-Rachford creeps) the test is undecided and the
// bisection works around it (bracket_mu_min), unless `lp_fallback`: then the LP tests mu, on the
// inscribed polygon (feasible: its network,
// which is in the cone) and then on the circumscribed one (infeasible: none in the cone at mu;
// feasible: none in the cone of radius mu cos(pi / K), the polygons' resolution). mu = 0 first,
// the same way (frictionless witness, then the frictionless LP). The bracket is the true cone's:
// no network at any mu <= lo, one at hi; one factorisation per network serves every test.
struct GuessedMuSearch {
  MuBracket bracket;
  long witness_tests = 0, found = 0, certified = 0, lp_tests = 0, rounds = 0, dual_rounds = 0;
  long solves = 0, rejected = 0;  // the witnesses' solves (Witness::solves) and rejected Anderson steps
  double witness_seconds = 0;     // the searches and the factorisations
};
GuessedMuSearch find_mu_min_from_guess(const ContactNetwork& net, const GeometricRattlers& frictionless_rattlers,
                                       const GeometricRattlers& rattlers,
                                       const std::function<ForceBalanceLp&()>& frictionless_lp,
                                       const std::function<ForceBalanceLp&()>& lp, int facets,
                                       const ContactForces& guess, const MuSearchSettings& s, const WitnessSettings& w,
                                       bool lp_fallback, const std::function<void(const std::string&)>& log = nullptr);

}  // namespace sj
