// Static force balance of a contact network with Coulomb friction, from geometry alone
// (tools/force-balance, issue 27; docs/force-balance.md has the derivations).
//
// The question: can the contacts of a sphere packing carry forces that hold every sphere in
// equilibrium? Per contact c = (i, j), with n the unit branch vector from i to (the image
// of) j: a normal force f_n >= 0 (repulsive: it pushes j along +n) and a tangential force
// f_t perpendicular to n with |f_t| <= mu f_n; per sphere zero net force and zero net torque
// (the contact point is on the surface, d_i/2 from the centre), and not every force zero.
// In a periodic box any such network wraps the box: for a finite cluster the virial
// sum_c r_c . f_c = sum_i x_i . F_i is 0, yet each loaded contact adds |r_c| f_n > 0
// (f_t is perpendicular to r_c). Feasible means a system-spanning load-bearing network.
//
// The linear programme (solved by COIN-OR CLP, whose headers stay in force_balance.cpp):
// the Coulomb cone is replaced by a polyhedral one with K generators per contact,
//   f_c = sum_k lambda_ck (n_c + mu rho v_k) + lambda_c0 n_c,  lambda >= 0,
// v_k = cos(2 pi k / K) e1 + sin(2 pi k / K) e2 for an orthonormal tangent frame (e1, e2)
// of n_c. rho = 1 is the polygon inscribed in the circle of radius mu (a network feasible in
// it is feasible in the true cone), rho = 1/cos(pi/K) the circumscribed one (infeasible in it
// means infeasible in the true cone). The pure normal generator lambda_c0 changes nothing
// about feasibility (it is inside the cone); it lets the returned solution be "the network
// that uses the least friction" (min sum_ck lambda_ck, ForceBalanceLp::solve). The balance
// rows are equalities: 3 force rows per sphere, and at mu > 0 3 torque rows (divided by the
// lever arm d_i/2, so every row is in units of force, and in the LP by mu rho as well, which
// keeps them O(1) at small mu); the zero network is excluded by the
// normalisation sum_c f_n = number of contacts (mean normal force 1). At mu = 0 a contact has
// the one column f_n and there are no torque rows: the frictionless problem exactly.
//
// The circumscribed polygon at mu is the inscribed one at mu / cos(pi/K) (same vertices, other
// radius), so mu_min(circumscribed) = cos(pi/K) mu_min(inscribed) exactly; the true mu_min lies
// between them.
#pragma once
#include <array>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "box.hpp"
#include "vec.hpp"

class CoinPackedMatrix;

namespace sj {

// ---------------------------------------------------------------- the contact network

// A contact as the balance sees it: spheres i != j, the image of j (d = r_j - r_i + H shift),
// the unit branch vector n from i's centre towards it and the lever arms d_i/2, d_j/2.
struct BranchContact {
  int i = 0, j = 0;
  Int3 shift = Int3::Zero();
  Vec3 n = Vec3::UnitX();
  double arm_i = 0.5, arm_j = 0.5;
};

struct ContactNetwork {
  int spheres = 0;
  std::vector<BranchContact> contacts;
  long self_contacts_dropped = 0;  // a sphere touching its own image carries no net force: left out
};

// Geometric contacts, r < (d_i + d_j)/2 + tol (find_contacts in contacts_fabric).
ContactNetwork geometric_network(const Box& box, const Positions& pos, const std::vector<double>& diameter, double tol);
// The pairs listed in a file (/connectivity/contacts, written by aqs-shear --contacts and
// dem-friction), in their order: each at the nearest image of j; a pair listed m times at its
// m nearest images (a box less than two diameters wide has pairs touching twice). DataError
// naming `where` for an index out of range or a pair (i, i).
ContactNetwork listed_network(const Box& box, const Positions& pos, const std::vector<double>& diameter,
                              const std::vector<std::array<int, 2>>& pairs, const std::string& where);

// ---------------------------------------------------------------- rattlers by geometry

// Spheres that no balanced network can load, found from the contact geometry alone and
// removed before the LP (recursively: a removed sphere's contacts go with it). The rule:
// fewer than 2 contacts (one contact force alone cannot balance, whatever mu); at mu = 0 also
// 2 or 3 contacts whose unit normals have no positive combination that vanishes (the origin is
// farther than 1e-9 from their convex hull). Generically that is "fewer than 4 contacts at
// mu = 0"; the hull test keeps the degenerate networks that do balance (a straight chain, a
// planar layer). hull_test false leaves it out (an approximate balance, --balance-tol > 0, can
// load spheres whose normals miss the origin by more than 1e-9).
struct GeometricRattlers {
  std::vector<char> removed;       // per sphere
  std::vector<char> contact_kept;  // per contact of the network
  long count = 0;                  // removed spheres
  long contacts_kept = 0;
  int passes = 0;
};
GeometricRattlers find_geometric_rattlers(const ContactNetwork& net, bool frictionless, bool hull_test = true);

// ---------------------------------------------------------------- the cone and the forces

enum class ConePolygon { inscribed, circumscribed };
ConePolygon parse_cone_polygon(const std::string& name);  // "inscribed" or "circumscribed"
const char* cone_polygon_name(ConePolygon p);
// rho: 1 for the inscribed polygon, 1 / cos(pi/K) for the circumscribed one.
double polygon_radius_factor(ConePolygon p, int facets);

// One solution: per contact of the network (zero for contacts not in the LP), the normal
// force and the tangential force vector, both the force on j from i, in units of the mean
// normal force over the contacts in the LP.
struct ContactForces {
  std::vector<double> normal;
  std::vector<Vec3> tangential;
};

// How well a solution balances, recomputed in double from the forces (not from the LP's own
// residuals): the largest net force on a sphere and the largest net torque divided by the
// sphere's radius, both over the mean normal force of the loaded contacts; and max |f_t| / f_n.
struct BalanceResidual {
  double force = 0, torque = 0;
  double friction_ratio = 0;  // max over loaded contacts of |f_t| / f_n
};
BalanceResidual balance_residual(const ContactNetwork& net, const ContactForces& f);
// The wrapping dimension (0..3, lib/percolation) of the contacts that carry load (f_n above
// 1e-9 of the largest): >= 1 for every balanced network (the virial argument above).
int loaded_wrap_rank(const ContactNetwork& net, const ContactForces& f);

// The LP's bill: solves, simplex iterations, seconds in the LP (building the matrix included),
// and retries (a solve CLP stopped without a verdict, repeated from the slack basis).
struct LpWork {
  long solves = 0, iterations = 0, retries = 0;
  double seconds = 0;
  LpWork& operator+=(const LpWork& o) {
    solves += o.solves, iterations += o.iterations, retries += o.retries, seconds += o.seconds;
    return *this;
  }
};

// How CLP is driven; performance only (the verdicts do not depend on it). Measured
// (docs/force-balance.md): the dual simplex from the last basis, no presolve, is fastest.
// CLP's scaling and cost perturbation are always off here: both cost 1.3-100x in iterations
// and accuracy on these LPs, whose entries are O(1) and whose only non-zero right-hand side
// is the normalisation.
struct LpStrategy {
  enum Method { dual, primal } method = dual;
  bool presolve = false;   // cold starts only (presolve throws a basis away)
  bool warm_start = true;  // each solve from the last basis of the same LP
  double time_limit = 0;   // seconds of LP solving per network (frame; 0: none); beyond, NotDoneError
};
LpStrategy::Method parse_lp_method(const std::string& name);  // "dual" or "primal"

// Which of the many balanced networks a feasible solve returns.
enum class NetworkChoice {
  // The basic feasible solution the simplex stops at: a vertex of the polytope of normalised
  // networks. Its loaded generators are linearly independent, so it is a minimal network (no
  // loaded generator can be dropped and the rest rebalanced on the same support). Free: it is
  // what the feasibility solve ends with.
  vertex,
  // The vertex minimising sum_ck lambda_ck over the rim generators: see ForceBalanceLp::solve.
  // One more solve, from the feasible basis; 3-10x the iterations of the feasibility test.
  least_friction
};
NetworkChoice parse_network_choice(const std::string& name);  // "vertex" or "least-friction"

// ---------------------------------------------------------------- the LPs

// The balance LPs of one network, kept between solves so that a new mu starts from the last
// basis (the matrix changes, its pattern does not). frictionless: one column per contact and
// force rows only (mu = 0); otherwise K + 1 columns per contact and torque rows. balance_tol:
// each balance row may be off by that much, in units of the mean normal force (for states
// balanced only approximately, e.g. a DEM state at small but finite kinetic energy).
class ForceBalanceLp {
 public:
  ForceBalanceLp(const ContactNetwork& net, const GeometricRattlers& rattlers, bool frictionless, int facets,
                 const LpStrategy& strategy = LpStrategy(), double balance_tol = 0);
  ~ForceBalanceLp();
  ForceBalanceLp(const ForceBalanceLp&) = delete;
  ForceBalanceLp& operator=(const ForceBalanceLp&) = delete;

  // The normalised LP: is there a balanced network at friction coefficient mu in `polygon`?
  // One solve with no objective (phase 1 only); with NetworkChoice::least_friction a feasible
  // answer is followed by a second solve from that basis minimising sum_ck lambda_ck over the
  // rim generators: the total tangential force in the polygon's norm (sum_c |f_t,c| / (mu rho)
  // to within the polygon's shape), i.e. the network that leans least on friction (frictionless
  // wherever the geometry allows). NotDoneError when CLP stops without a verdict.
  bool solve(double mu, ConePolygon polygon, NetworkChoice choice = NetworkChoice::vertex);
  // The last feasible solve's forces (per contact of the network, zero outside the LP), and
  // the smallest mu' <= mu at which they stay in the polygon (f_t,c in the polygon of radius
  // mu' rho f_n,c): an upper bound on mu_min.
  const ContactForces& forces() const { return forces_; }
  double forces_mu_bound() const { return forces_mu_bound_; }

  // The load-bearing backbone at mu: maximise sum_i u_i, 0 <= u_i <= 1, u_i <= sum of f_n on
  // sphere i, under the balance equations without normalisation. Balanced networks form a
  // convex cone, so the optimum is the number of spheres that some balanced network loads
  // (add the networks loading each and scale until every load is >= 1): feasible <=> the
  // backbone is not empty. Exact balance only (UsageError with balance_tol > 0: without a
  // scale the tolerance has no meaning).
  struct Backbone {
    std::vector<char> loaded;  // per sphere
    long size = 0;
    int wrap_rank = 0;  // of the loaded contacts of the optimal basic solution
  };
  Backbone backbone(double mu, ConePolygon polygon);

  bool frictionless() const { return frictionless_; }
  int facets() const { return facets_; }
  long spheres() const { return blocks_; }  // spheres in the LP (not geometric rattlers)
  long contacts() const { return (long)lp_contacts_.size(); }
  long rows() const;     // of the normalised LP
  long columns() const;  // of the normalised LP
  const LpWork& work() const { return work_; }

 private:
  struct Solver;  // CLP lives here
  enum class Closure { mean_force, backbone };
  CoinPackedMatrix matrix(double rim, Closure closure) const;
  int run(Solver& s, double mu, bool primal);
  [[noreturn]] void throw_time_limit(double mu) const;
  void extract(const double* lambda, double mu, ConePolygon polygon);
  const ContactNetwork& net_;
  bool frictionless_;
  int facets_;
  LpStrategy strategy_;
  double balance_tol_;
  int blocks_ = 0;
  std::vector<int> lp_contacts_;            // network indices of the contacts in the LP
  std::vector<int> sphere_block_;           // per sphere its block in the LP, -1 if not in it
  std::vector<std::array<Vec3, 2>> frame_;  // per LP contact, its tangent frame (e1, e2)
  std::unique_ptr<Solver> normalised_, backbone_;
  ContactForces forces_;
  double forces_mu_bound_ = 0;
  LpWork work_;
};

// ---------------------------------------------------------------- mu_min

// Bisection for the least mu at which `polygon` admits a balanced network, in log mu on
// [mu_floor, mu_ceiling], to hi / lo <= 1 + rtol. mu = 0 is tried first on the frictionless
// LP, when given (feasible: mu_min = 0, exactly); then mu = 1, then decades down (or up) until
// the answer is bracketed. Each feasible solve lowers hi to the mu its forces need (forces_mu_bound), and
// every solve starts from the previous basis; the returned network is `choice` at mu = hi
// (least_friction: one more solve).
struct MuSearchSettings {
  ConePolygon polygon = ConePolygon::inscribed;
  double rtol = 1e-2, mu_floor = 1e-4, mu_ceiling = 1e3;
  NetworkChoice choice = NetworkChoice::vertex;
};
struct MuBracket {
  double lo = 0, hi = 0;      // infeasible at every mu <= lo (but see below_floor), feasible at hi
  bool frictionless = false;  // feasible at mu = 0: lo = hi = 0, forces from the frictionless LP
  bool below_floor = false;   // feasible at mu_floor, not at 0: lo = 0, hi <= mu_floor
  bool unbounded = false;     // infeasible at mu_ceiling: lo = mu_ceiling, hi = infinity, no forces
  bool stalled = false;       // a test decided nothing new: the bracket [lo, hi] is left wider than rtol
  ContactForces forces;       // the network at hi (zero when unbounded, or no test was feasible)
  long solves = 0;            // LP solves of this search
  long tests = 0;             // feasibility tests (an LP solve, or a witness search and its fallback)
};
MuBracket find_mu_min(ForceBalanceLp* frictionless_lp, ForceBalanceLp& frictional_lp, const MuSearchSettings& s);

// One test of a search over mu, at mu: what it shows about the least mu. No network exists at
// any mu' <= `infeasible_to` (an LP infeasible at mu: mu; a certificate that holds beyond mu:
// more), and one exists at `feasible_at` (an LP feasible at mu: the least mu its forces need,
// <= mu), with its forces. A test may show both (polygons on either side of the cone) or neither.
struct MuTest {
  double infeasible_to = 0, feasible_at = std::numeric_limits<double>::infinity();
  ContactForces forces;  // the network at feasible_at
};
// The bracketing and bisection of find_mu_min (mu = 1, decades, then log bisection to rtol) over
// any test; no frictionless step (the caller's). A test that moves neither end (undecided) is
// worked around: undecided at mu = 1, decades up until a network is found and down until a
// certificate holds; in the bisection, each side of the undecided band is bisected. Stalled:
// the bracket is left wider than rtol (undecided up to the ceiling or down to the floor, or the
// band itself wider than rtol).
MuBracket bracket_mu_min(const std::function<MuTest(double)>& test, const MuSearchSettings& s);

}  // namespace sj
