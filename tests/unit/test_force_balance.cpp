// Physics tests of static force balance with friction (lib/force_balance, behind
// force-balance), on configurations whose answer is known in closed form: straight chains
// (balanced without friction), zig-zag chains (mu_min = tan(beta), a two-force member),
// buckled layers of 3 and 4 contacts per sphere (mu_min = tan(alpha)),
// crystals at contact, a finite cluster (never balanced: it does not wrap the box), the
// polygon bracket and its 1/K^2 gap, the rattler rules and the backbone.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>
#include <stdexcept>

#include "errors.hpp"
#include "force_balance.hpp"
#include "force_witness.hpp"
#include "lattices.hpp"

using namespace sj;
using namespace sj::fixtures;

namespace {

constexpr double kPi = 3.14159265358979323846;

struct Config {
  Box box;
  Positions pos;
  std::vector<double> diameter;
  ContactNetwork network(double tol = 1e-9) const { return geometric_network(box, pos, diameter, tol); }
};

// N spheres in a straight line along the box vector `axis` (0: a, 2: c), touching, wrapping
// the box once: each has two opposite contacts. The other box lengths are 4.
Config straight_chain(int n, int axis = 0, double tilt_xz = 0) {
  Config c;
  const double lz = std::sqrt(n * n - tilt_xz * tilt_xz);  // |c| = n: spheres touch along c
  c.box = axis == 0 ? Box(n, 4, 4) : Box(4, 4, lz, 0, tilt_xz, 0);
  const Vec3 step = (axis == 0 ? Vec3(n, 0, 0) : Vec3(tilt_xz, 0, lz)) / n;
  for (int k = 0; k < n; ++k) c.pos.push_back(Vec3(0.3, 1.1, 0.7) + k * step);
  c.diameter.assign((size_t)n, 1.0);
  return c;
}

// A zig-zag chain along x wrapping the box: spheres alternate between +h and -h along the
// unit direction w (perpendicular to x), every bond at angle beta to the x axis. Diameters
// alternate d_a, d_b. Each sphere has two contacts, symmetric about its w axis: force and
// torque balance make it a two-force member, its two contact forces equal and opposite along
// the chord through the contact points, which is parallel to x. The chord makes the angle
// beta with each contact normal, so Coulomb's law needs mu >= tan(beta): mu_min = tan(beta).
Config zigzag(double beta, double phi, double d_a = 1, double d_b = 1, int n = 4) {
  Config c;
  const double sigma = 0.5 * (d_a + d_b);
  const double s = sigma * std::cos(beta), h = 0.5 * sigma * std::sin(beta);
  const Vec3 w(0, std::sin(phi), std::cos(phi));
  c.box = Box(n * s, 4, 4);
  for (int k = 0; k < n; ++k) {
    c.pos.push_back(Vec3(k * s, 2, 2) + (k % 2 ? h : -h) * w);
    c.diameter.push_back(k % 2 ? d_b : d_a);
  }
  return c;
}

// A buckled layer of unit spheres in the x-y plane, wrapping the box in x and y: a honeycomb
// (coordination 3; 2 x 1 rectangular cells of 4) or a square lattice (coordination 4; 2 x 2
// cells of 4), its two sublattices at heights +-sin(alpha)/2 about z = 2, so that every contact
// normal makes the angle alpha with the plane, pointing down from the upper sublattice and up
// from the lower. A sphere's contact normals then all lie on one side of the plane: their normal
// forces push it one way along z, and only the tangential forces can cancel that. Summing the z
// components, sum_c f_n sin(alpha) <= sum_c |f_t| cos(alpha) <= mu cos(alpha) sum_c f_n, so
// mu >= tan(alpha) whatever the network; the symmetric one (every contact force horizontal, along
// the projected bond, equal on every contact: its net force and torque vanish by the lattice's
// 3- or 4-fold symmetry) has |f_t| / f_n = tan(alpha) on every contact. mu_min = tan(alpha).
Config buckled_layer(int coordination, double alpha) {
  Config c;
  const double a = std::cos(alpha), h = 0.5 * std::sin(alpha);  // projected bond, half the rise
  auto add = [&](double x, double y, bool upper) { c.pos.push_back(Vec3(x, y, 2 + (upper ? h : -h))); };
  if (coordination == 3) {
    const double cx = std::sqrt(3.0) * a;  // the rectangular cell: sqrt(3) a x 3 a, 4 spheres
    c.box = Box(2 * cx, 3 * a, 4);
    for (int k = 0; k < 2; ++k) {
      add(k * cx, 0, true), add(k * cx, a, false);
      add(k * cx + 0.5 * cx, 1.5 * a, true), add(k * cx + 0.5 * cx, 2.5 * a, false);
    }
  } else {
    c.box = Box(4 * a, 4 * a, 4);
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) add(i * a, j * a, (i + j) % 2 == 0);
  }
  c.diameter.assign(c.pos.size(), 1.0);
  return c;
}

// The 13-sphere cuboctahedron (a sphere and its 12 FCC neighbours, all at contact) alone in a
// large box: a finite cluster, 36 contacts, every sphere with at least 5.
Config cuboctahedron() {
  Config c;
  c.box = Box::cubic(10);
  const Vec3 centre(5, 5, 5);
  c.pos.push_back(centre);
  for (int a = 0; a < 3; ++a)
    for (double s1 : {-1.0, 1.0})
      for (double s2 : {-1.0, 1.0}) {
        Vec3 v = Vec3::Zero();
        v[(a + 1) % 3] = s1, v[(a + 2) % 3] = s2;
        c.pos.push_back(centre + v / std::sqrt(2.0));
      }
  c.diameter.assign(c.pos.size(), 1.0);
  return c;
}

// Feasibility at mu in one polygon, with the network checked for balance when feasible.
bool balances(const ContactNetwork& net, double mu, ConePolygon polygon = ConePolygon::inscribed, int facets = 16,
              ContactForces* out = nullptr, NetworkChoice choice = NetworkChoice::vertex) {
  const bool frictionless = mu == 0;
  const GeometricRattlers r = find_geometric_rattlers(net, frictionless);
  ForceBalanceLp lp(net, r, frictionless, facets);
  const bool ok = lp.solve(mu, polygon, choice);
  if (ok) {
    const BalanceResidual res = balance_residual(net, lp.forces());
    EXPECT_LT(res.force, 1e-9);
    EXPECT_LT(res.torque, 1e-9);
    // Inside the polygon, so inside the cone of radius mu rho.
    EXPECT_LE(res.friction_ratio, mu * polygon_radius_factor(polygon, facets) * (1 + 1e-9));
    EXPECT_GE(loaded_wrap_rank(net, lp.forces()), 1) << "a balanced network must wrap the box";
    if (out) *out = lp.forces();
  }
  return ok;
}

MuBracket mu_min(const ContactNetwork& net, int facets, ConePolygon polygon, double rtol) {
  const GeometricRattlers r0 = find_geometric_rattlers(net, true), r = find_geometric_rattlers(net, false);
  ForceBalanceLp lp0(net, r0, true, 0), lp(net, r, false, facets);
  MuSearchSettings s;
  s.polygon = polygon, s.rtol = rtol;
  return find_mu_min(&lp0, lp, s);
}

// The checks of a network whose mu_min is known in closed form, `exact`. The inscribed polygon
// lies in the disc of radius mu and holds the one of radius mu cos(pi/K): infeasible below
// exact, feasible above exact / cos(pi/K). The circumscribed one holds the disc of radius mu and
// lies in the one of radius mu / cos: feasible above exact, infeasible below exact cos(pi/K).
// The bisection brackets it, circumscribed lo <= mu_min <= inscribed hi, to rtol, and its
// network balances. Returns the bisection's bracket.
MuBracket expect_polygon_bracket(const ContactNetwork& net, double exact, int facets, double rtol) {
  const double shrink = std::cos(kPi / facets);
  EXPECT_FALSE(balances(net, exact * (1 - 1e-6), ConePolygon::inscribed, facets));
  EXPECT_TRUE(balances(net, exact / shrink * (1 + 1e-6), ConePolygon::inscribed, facets));
  EXPECT_TRUE(balances(net, exact * (1 + 1e-6), ConePolygon::circumscribed, facets));
  EXPECT_FALSE(balances(net, exact * shrink * (1 - 1e-6), ConePolygon::circumscribed, facets));
  const MuBracket b = mu_min(net, facets, ConePolygon::inscribed, rtol);
  EXPECT_FALSE(b.frictionless || b.unbounded || b.below_floor);
  EXPECT_LE(b.lo * shrink, exact * (1 + 1e-9));
  EXPECT_GE(b.hi, exact * (1 - 1e-9));
  EXPECT_LE(b.hi / b.lo, 1 + rtol + 1e-12);
  const BalanceResidual res = balance_residual(net, b.forces);
  EXPECT_LT(res.force, 1e-9);
  EXPECT_LT(res.torque, 1e-9);
  return b;
}

}  // namespace

// ---------------------------------------------------------------- closed forms

TEST(ForceBalance, StraightChainBalancesWithoutFrictionAndItsForcesAreUnique) {
  // Along x, and along the tilted box vector c (contacts across the boundary by image shift).
  for (const Config& c : {straight_chain(4), straight_chain(5, 2, 1.5)}) {
    const ContactNetwork net = c.network();
    ASSERT_EQ(net.contacts.size(), c.pos.size());
    ContactForces f;
    ASSERT_TRUE(balances(net, 0, ConePolygon::inscribed, 16, &f));
    // The frictionless equilibrium matrix has a one-dimensional null space (all forces equal):
    // with mean normal force 1 every force is 1.
    for (double fn : f.normal) EXPECT_NEAR(fn, 1.0, 1e-12);
    EXPECT_EQ(loaded_wrap_rank(net, f), 1);
    EXPECT_TRUE(balances(net, 0.3));  // and with friction, which it does not need
  }
}

TEST(ForceBalance, ZigZagChainNeedsTanBetaInsideThePolygonBracket) {
  const int facets = 16;
  const double shrink = std::cos(kPi / facets);
  struct Case {
    double beta, phi, d_a, d_b;
  };
  // Generic orientations (the chord direction between polygon vertices), and bidisperse arms.
  for (const Case& k : {Case{0.4, 0.7, 1, 1}, Case{0.25, 2.1, 1, 1}, Case{0.55, 1.3, 1.0, 0.7}}) {
    const ContactNetwork net = zigzag(k.beta, k.phi, k.d_a, k.d_b).network();
    ASSERT_EQ(net.contacts.size(), 4u);
    const double exact = std::tan(k.beta);
    // Without friction a bent sphere with two contacts cannot balance: all rattlers.
    EXPECT_EQ(find_geometric_rattlers(net, true).count, 4);
    EXPECT_FALSE(balances(net, 0));
    // The polygons and the bisection bracket tan(beta).
    const double rtol = 1e-4;
    const MuBracket b = expect_polygon_bracket(net, exact, facets, rtol);
    EXPECT_LE(b.hi, exact / shrink * (1 + 2 * rtol));
    EXPECT_GT(b.solves, 3);
    // The returned network fits at hi, and is the two-force member: |f_t| / f_n = tan(beta).
    EXPECT_NEAR(balance_residual(net, b.forces).friction_ratio, exact, 1e-9);
  }
}

TEST(ForceBalance, BuckledLayersOfThreeAndFourContactsNeedTanAlpha) {
  const int facets = 16;
  const double shrink = std::cos(kPi / facets);
  for (int coordination : {3, 4})
    for (double alpha : {0.3, 0.6}) {
      SCOPED_TRACE("coordination " + std::to_string(coordination) + ", alpha " + std::to_string(alpha));
      const Config layer = buckled_layer(coordination, alpha);
      const ContactNetwork net = layer.network();
      ASSERT_EQ(net.contacts.size(), layer.pos.size() * (size_t)coordination / 2);
      const double exact = std::tan(alpha);
      // Without friction nothing cancels the normal forces' push along z.
      EXPECT_FALSE(balances(net, 0));
      // The polygons and the bisection bracket tan(alpha), as for the zig-zag chain.
      const MuBracket b = expect_polygon_bracket(net, exact, facets, 1e-4);
      // The network at hi: its most leaning contact needs at least tan(alpha), none more than hi.
      const BalanceResidual res = balance_residual(net, b.forces);
      EXPECT_GE(res.friction_ratio, exact * (1 - 1e-9));
      EXPECT_LE(res.friction_ratio, b.hi * (1 + 1e-9));
      ContactForces f;
      ASSERT_TRUE(balances(net, exact / shrink * (1 + 1e-6), ConePolygon::inscribed, facets, &f));
      // In the honeycomb a sphere cannot balance on 2 of its 3 contacts at this mu (their chord
      // makes more than 60 degrees with each normal), so every network loads the whole layer;
      // the square layer holds straight rows, each a zig-zag chain with the same tan(alpha), and
      // a vertex network may be one row.
      if (coordination == 3)
        EXPECT_EQ(loaded_wrap_rank(net, f), 2) << "the network spans the layer";
      else
        EXPECT_GE(loaded_wrap_rank(net, f), 1);
    }
}

TEST(ForceBalance, PolygonGapShrinksAsOneOverKSquaredAndTheCircumscribedBracketIsTheScaledOne) {
  const ContactNetwork net = zigzag(0.4, 0.7).network();
  const double rtol = 1e-5, exact = std::tan(0.4);
  double previous = 0;
  for (int facets : {4, 8, 16, 32, 64}) {
    const double shrink = std::cos(kPi / facets);
    const MuBracket insc = mu_min(net, facets, ConePolygon::inscribed, rtol);
    // The true mu_min lies in [cos(pi/K) lo, hi]; its relative width is 1 - cos(pi/K) plus
    // the bisection's rtol, ~ pi^2 / (2 K^2).
    const double gap = (insc.hi - shrink * insc.lo) / insc.hi;
    EXPECT_GE(gap, 1 - shrink - 1e-12) << facets;
    EXPECT_LE(gap, 1 - shrink + 2 * rtol) << facets;
    EXPECT_LE(shrink * insc.lo, exact * (1 + 1e-9));
    EXPECT_GE(insc.hi, exact * (1 - 1e-9));
    if (previous > 0) {
      EXPECT_NEAR(previous / gap, 4.0, 0.6) << facets;
    }
    previous = gap;
    // An independent bisection on the circumscribed polygon: the same bracket times cos(pi/K).
    const MuBracket circ = mu_min(net, facets, ConePolygon::circumscribed, rtol);
    EXPECT_NEAR(circ.hi / insc.hi, shrink, 2 * rtol * shrink) << facets;
  }
}

TEST(ForceBalance, CrystalsAtContactBalanceWithoutFriction) {
  struct Case {
    const char* name;
    Lattice l;
  };
  for (const Case& k : {Case{"fcc", fcc(3)}, Case{"sc", sc(4)}}) {
    const ContactNetwork net = geometric_network(k.l.box, k.l.pos, k.l.diameter, 1e-6);
    EXPECT_EQ(find_geometric_rattlers(net, true).count, 0) << k.name;
    EXPECT_TRUE(balances(net, 0)) << k.name;
    EXPECT_TRUE(balances(net, 0.5)) << k.name;
  }
  // With friction allowed, the least-friction network uses none (its objective reaches 0).
  const Lattice l = sc(3);
  const ContactNetwork net = geometric_network(l.box, l.pos, l.diameter, 1e-6);
  ContactForces f;
  ASSERT_TRUE(balances(net, 0.5, ConePolygon::inscribed, 8, &f, NetworkChoice::least_friction));
  double tangential = 0;
  for (const Vec3& t : f.tangential) tangential += t.norm();
  EXPECT_LT(tangential, 1e-7 * (double)net.contacts.size());
}

TEST(ForceBalance, AFiniteClusterNeverBalancesWhateverTheFriction) {
  // The virial argument: sum_c r_c . f_c = sum_i x_i . F_i = 0 for a finite cluster, yet every
  // loaded contact adds |r_c| f_n > 0. No sphere is a rattler by geometry: the LP decides.
  const ContactNetwork net = cuboctahedron().network();
  ASSERT_EQ(net.contacts.size(), 36u);
  EXPECT_EQ(find_geometric_rattlers(net, false).count, 0);
  EXPECT_FALSE(balances(net, 0));
  for (double mu : {0.1, 1.0, 1e3}) {
    EXPECT_FALSE(balances(net, mu)) << mu;
    EXPECT_FALSE(balances(net, mu, ConePolygon::circumscribed)) << mu;
  }
  const MuBracket b = mu_min(net, 16, ConePolygon::inscribed, 1e-2);
  EXPECT_TRUE(b.unbounded);
  EXPECT_EQ(b.lo, 1e3);
}

// ---------------------------------------------------------------- rattlers and backbone

TEST(ForceBalance, GeometricRattlersAreRemovedRecursively) {
  // A wrapping chain with a dangling pair: a sphere touching chain sphere 0 from the side and
  // a second touching only the first. The end one has 1 contact; then its neighbour has 1.
  Config c = straight_chain(4);
  c.pos.push_back(c.pos[0] + Vec3(0, 1, 0));
  c.pos.push_back(c.pos[0] + Vec3(0, 2, 0));
  c.diameter.resize(6, 1.0);
  const ContactNetwork net = c.network();
  for (bool frictionless : {true, false}) {
    const GeometricRattlers r = find_geometric_rattlers(net, frictionless);
    EXPECT_EQ(r.count, 2) << frictionless;
    EXPECT_EQ(r.passes, 2) << frictionless;
    EXPECT_TRUE(r.removed[4] && r.removed[5] && !r.removed[0]);
    EXPECT_EQ(r.contacts_kept, 4);
  }
  EXPECT_TRUE(balances(net, 0));
}

TEST(ForceBalance, BackboneCountsTheSpheresSomeNetworkLoads) {
  // The wrapping chain (loadable) and, apart from it, a finite cluster (never loadable).
  Config c = straight_chain(4);
  const Config cluster = cuboctahedron();
  for (const Vec3& p : cluster.pos) c.pos.push_back(p + Vec3(0, 0, 0));
  c.box = Box(4, 10, 10);
  c.diameter.assign(c.pos.size(), 1.0);
  const ContactNetwork net = c.network();
  for (double mu : {0.0, 0.5}) {
    const GeometricRattlers r = find_geometric_rattlers(net, mu == 0);
    ForceBalanceLp lp(net, r, mu == 0, 16);
    const ForceBalanceLp::Backbone b = lp.backbone(mu, ConePolygon::inscribed);
    EXPECT_EQ(b.size, 4) << mu;
    for (int s = 0; s < 4; ++s) EXPECT_TRUE(b.loaded[(size_t)s]) << mu;
    EXPECT_EQ(b.wrap_rank, 1) << mu;
    ASSERT_TRUE(lp.solve(mu, ConePolygon::inscribed));
    for (size_t k = 4; k < net.contacts.size(); ++k) EXPECT_LT(lp.forces().normal[k], 1e-9);
  }
  // Nothing to load at all: an empty backbone, and the same verdict from the normalised LP.
  const ContactNetwork alone = cluster.network();
  ForceBalanceLp lp(alone, find_geometric_rattlers(alone, false), false, 16);
  EXPECT_EQ(lp.backbone(1.0, ConePolygon::inscribed).size, 0);
  EXPECT_FALSE(lp.solve(1.0, ConePolygon::inscribed));
}

// ---------------------------------------------------------------- contact lists

TEST(ForceBalance, ListedContactsFindTheirImagesAndRefuseNonsense) {
  // Two spheres in a box 2 long: they touch twice, across the two faces. Listed twice, the
  // pair is taken at its two nearest images: opposite normals, and a frictionless balance.
  const Config c = straight_chain(2);
  const ContactNetwork net = listed_network(c.box, c.pos, c.diameter, {{0, 1}, {0, 1}}, "two.h5");
  ASSERT_EQ(net.contacts.size(), 2u);
  EXPECT_NEAR(net.contacts[0].n.dot(net.contacts[1].n), -1.0, 1e-12);
  EXPECT_TRUE(balances(net, 0));
  // Listed once: one contact, a sphere with one contact each, nothing balances.
  EXPECT_FALSE(balances(listed_network(c.box, c.pos, c.diameter, {{0, 1}}, "two.h5"), 0));
  EXPECT_THROW(listed_network(c.box, c.pos, c.diameter, {{0, 2}}, "two.h5"), DataError);
  EXPECT_THROW(listed_network(c.box, c.pos, c.diameter, {{1, 1}}, "two.h5"), DataError);
  const Config far = straight_chain(4);
  try {
    listed_network(far.box, far.pos, far.diameter, {{0, 2}}, "far.h5");
    FAIL() << "a pair two diameters apart was taken as a contact";
  } catch (const DataError& e) {
    EXPECT_NE(e.line().find("far.h5"), std::string::npos);
  }
}

// ---------------------------------------------------------------- a witness near given forces

namespace {

// The zig-zag chain's only balanced network: f on j along the chord (x), pushing j away from i.
ContactForces zigzag_forces(const ContactNetwork& net) {
  ContactForces f;
  for (const BranchContact& c : net.contacts) {
    const Vec3 force = (c.n[0] > 0 ? 1.0 : -1.0) * Vec3::UnitX();
    f.normal.push_back(force.dot(c.n));
    f.tangential.push_back(force - force.dot(c.n) * c.n);
  }
  return f;
}

// A guess off by up to `noise` (relative, uniform, per component), as a DEM state at finite
// kinetic energy is. A fixed generator and a hand-rolled map to [-1, 1): the same numbers on
// every standard library.
ContactForces perturbed(ContactForces f, double noise, unsigned seed) {
  std::mt19937_64 gen(seed);
  auto u = [&]() { return 2.0 * (double)(gen() >> 11) * 0x1.0p-53 - 1.0; };
  for (size_t c = 0; c < f.normal.size(); ++c) {
    f.normal[c] *= 1 + noise * u();
    for (int a = 0; a < 3; ++a) f.tangential[c][a] += noise * u();
  }
  return f;
}

Witness witness(const ContactNetwork& net, const ContactForces& guess, double rho) {
  const Witness w = balanced_network_near(net, find_geometric_rattlers(net, rho == 0), guess, rho);
  EXPECT_FALSE(w.found && w.infeasible);
  if (w.found) {  // a certificate: balanced in double, inside the cone, mean normal force 1, wrapping
    const BalanceResidual r = balance_residual(net, w.forces);
    EXPECT_LT(r.force, 1e-9);
    EXPECT_LT(r.torque, 1e-9);
    EXPECT_LE(r.friction_ratio, rho * (1 + 1e-12));
    double mean = 0;
    for (double fn : w.forces.normal) {
      EXPECT_GE(fn, 0.0);
      mean += fn;
    }
    EXPECT_NEAR(mean / (double)w.contacts, 1.0, 1e-12);
    EXPECT_GE(loaded_wrap_rank(net, w.forces), 1);
  }
  return w;
}

}  // namespace

TEST(ForceWitness, ZigZagIsFoundJustAboveTanBetaAndNeverBelow) {
  // Its balanced networks are one ray (a two-force member per sphere), so the projection of a
  // noisy guess on the balance equations is that network: |f_t| / f_n = tan(beta) exactly.
  for (double beta : {0.25, 0.4, 0.55}) {
    const ContactNetwork net = zigzag(beta, 0.7, 1.0, 0.8).network();
    const ContactForces guess = perturbed(zigzag_forces(net), 0.1, 7);
    const Witness above = witness(net, guess, 1.01 * std::tan(beta));
    ASSERT_TRUE(above.found) << beta << ": " << above.stopped;
    EXPECT_LE(above.rounds, 2);
    for (size_t c = 0; c < net.contacts.size(); ++c) {
      EXPECT_NEAR(above.forces.normal[c], 1.0, 1e-12);
      EXPECT_NEAR(above.forces.tangential[c].norm(), std::tan(beta), 1e-12);
    }
    EXPECT_GT(above.guess_residual_force, 0.01);  // the guess itself was not balanced
    // Below tan(beta) no network exists: whatever the guess, none is found, and the search's
    // steps certify it (a virtual motion opening every contact by more than mu |slip|).
    for (unsigned seed : {1u, 2u, 3u}) {
      for (double below : {0.99, 0.5}) {
        const Witness w = witness(net, perturbed(guess, 0.3, seed), below * std::tan(beta));
        EXPECT_FALSE(w.found);
        EXPECT_TRUE(w.infeasible) << beta << " " << below << ": " << w.stopped << ", margin " << w.certificate_margin;
        // The motion certifies every radius up to certified_mu: never past mu_min = tan(beta).
        EXPECT_GE(w.certified_mu, below * std::tan(beta));
        EXPECT_LE(w.certified_mu, std::tan(beta) * (1 + 1e-9)) << beta << " " << below;
      }
    }
    EXPECT_FALSE(above.infeasible);
    // Without friction every sphere is a rattler: nothing to balance.
    EXPECT_FALSE(witness(net, guess, 0).found);
  }
}

TEST(ForceWitness, CrystalsFromNoisyGuessesWithAndWithoutFriction) {
  // FCC at contact, hyperstatic: uniform normal forces balance; the guess is them with 20 %
  // noise on f_n and tangential forces up to 0.2 (frictional) or none (frictionless).
  const Lattice l = fcc(3);
  const ContactNetwork net = geometric_network(l.box, l.pos, l.diameter, 1e-6);
  ContactForces uniform;
  uniform.normal.assign(net.contacts.size(), 1.0);
  uniform.tangential.assign(net.contacts.size(), Vec3::Zero());
  const Witness f = witness(net, perturbed(uniform, 0.2, 11), 0.5);
  EXPECT_TRUE(f.found) << f.stopped;
  ContactForces normal_only = perturbed(uniform, 0.2, 12);
  for (Vec3& t : normal_only.tangential) t = Vec3::Zero();
  const Witness f0 = witness(net, normal_only, 0);
  EXPECT_TRUE(f0.found) << f0.stopped;
  // The straight chain without friction: its one network, all f_n = 1.
  const ContactNetwork chain = straight_chain(5, 2, 1.5).network();
  ContactForces g;
  for (size_t c = 0; c < chain.contacts.size(); ++c)
    g.normal.push_back(1 + 0.3 * (double)c), g.tangential.push_back(Vec3::Zero());
  const Witness w = witness(chain, g, 0);
  ASSERT_TRUE(w.found) << w.stopped;
  for (double fn : w.forces.normal) EXPECT_NEAR(fn, 1.0, 1e-12);
}

TEST(ForceWitness, AFiniteClusterHasNoWitnessAtAnyFriction) {
  const ContactNetwork net = cuboctahedron().network();
  ContactForces g;
  g.normal.assign(net.contacts.size(), 1.0);
  g.tangential.assign(net.contacts.size(), Vec3::Zero());
  for (double rho : {0.0, 1.0, 1e3}) {
    const Witness w = witness(net, perturbed(g, 0.2, 5), rho);
    EXPECT_FALSE(w.found) << rho;
    // Its balanced networks all pull somewhere (self-stresses with f_n < 0; at mu = 0 there is
    // none at all). More: in a finite cluster the virial of a balanced network vanishes, sum
    // f_n |r_ij| = 0, and all its contacts have one length, so no balanced network carries a
    // load (sum f_n > 0): the search says so before its first round, and proves it: the load
    // row is then A^T y, a motion (here the cluster's expansion) opening every contact by 1.
    EXPECT_EQ(w.stopped, "infeasible: no balanced network carries a load") << rho;
    EXPECT_TRUE(w.infeasible) << rho;
    EXPECT_GT(w.certificate_margin, 0.5) << rho;
    EXPECT_LT(w.rounds, 2) << rho;
  }
}

// ---------------------------------------------------------------- mu_min from witnesses

TEST(MuSearch, BisectionAroundAnUndecidedBandHoldsTheBandAndStops) {
  // A synthetic test with mu_min = 0.3 that cannot decide within 5 % of it (as a witness near
  // mu_min): the bracket must hold mu_min, come to the band's edges within rtol, and say stalled.
  const double exact = 0.3, band = 0.05;
  MuSearchSettings s;
  s.rtol = 1e-2;
  int calls = 0;
  auto test = [&](double mu, bool undecided_band) {
    ++calls;
    MuTest t;
    if (undecided_band && std::abs(std::log(mu / exact)) < band) return t;
    if (mu >= exact)
      t.feasible_at = std::max(exact, mu * 0.999);  // a network needing a little less than mu
    else
      t.infeasible_to = mu;
    t.forces.normal.assign(1, mu);
    return t;
  };
  const MuBracket b = bracket_mu_min([&](double mu) { return test(mu, true); }, s);
  EXPECT_TRUE(b.stalled);
  EXPECT_LE(b.lo, exact);
  EXPECT_GE(b.hi, exact);
  EXPECT_GE(b.lo, exact * std::exp(-band) / (1 + s.rtol));
  EXPECT_LE(b.hi, exact * std::exp(band) * (1 + s.rtol));
  EXPECT_EQ(b.tests, calls);
  ASSERT_EQ(b.forces.normal.size(), 1u);
  // Every test decided: to rtol, not stalled (find_mu_min's LP search is this case).
  calls = 0;
  const MuBracket d = bracket_mu_min([&](double mu) { return test(mu, false); }, s);
  EXPECT_FALSE(d.stalled);
  EXPECT_LE(d.lo, exact);
  EXPECT_GE(d.hi, exact);
  EXPECT_LE(d.hi / d.lo, 1 + s.rtol);
  EXPECT_LT(calls, 20);
}

TEST(MuSearch, AnUndecidedFirstTestSendsTheDecadeWalksOnBothSides) {
  // mu_min = 0.8 with the tests undecided within a factor 1.35 of it, so the first test (mu = 1)
  // decides nothing, as a witness on an N = 2000 steady state at 0.57 did (session 24). The
  // search must walk up a decade (found at 10) and down one (certified at 0.1), then bisect both
  // sides of the band to rtol: the bracket holds mu_min and the band, and says stalled.
  const double exact = 0.8, band = 0.3;
  MuSearchSettings s;
  s.rtol = 0.05;
  std::vector<double> tried;
  auto test = [&](double mu) {
    tried.push_back(mu);
    MuTest t;
    if (std::abs(std::log(mu / exact)) < band) return t;
    if (mu >= exact)
      t.feasible_at = mu;
    else
      t.infeasible_to = mu;
    t.forces.normal.assign(1, mu);
    return t;
  };
  const MuBracket b = bracket_mu_min(test, s);
  ASSERT_GE(tried.size(), 3u);
  EXPECT_EQ(tried[0], 1.0);
  EXPECT_EQ(tried[1], 10.0);
  EXPECT_DOUBLE_EQ(tried[2], 0.1);
  EXPECT_TRUE(b.stalled);
  EXPECT_FALSE(b.unbounded);
  EXPECT_LE(b.lo, exact * std::exp(-band));
  EXPECT_GE(b.hi, exact * std::exp(band));
  EXPECT_GE(b.lo, exact * std::exp(-band) / (1 + s.rtol));
  EXPECT_LE(b.hi, exact * std::exp(band) * (1 + s.rtol));
  EXPECT_LT(tried.size(), 20u);
  // Undecided from mu_min up to the ceiling (no network is ever found): the walk up stops at the
  // ceiling without calling it unbounded (nothing certified there), hi stays infinite.
  tried.clear();
  const MuBracket u = bracket_mu_min(
      [&](double mu) {
        tried.push_back(mu);
        MuTest t;
        if (mu < exact) t.infeasible_to = mu;
        return t;
      },
      s);
  EXPECT_TRUE(u.stalled);
  EXPECT_FALSE(u.unbounded);
  EXPECT_TRUE(std::isinf(u.hi));
  EXPECT_EQ(tried.back(), s.mu_ceiling);
}

TEST(MuSearch, WitnessesBracketTheZigZagsTanBetaWithoutTheLp) {
  // Found just above tan(beta), certified just below, each test's bound its own: hi the
  // network's |f_t| / f_n (= tan(beta) exactly, a two-force member), lo the motion's reach.
  // No LP is built (lp_fallback off; the frictionless step is certified: every sphere a rattler).
  for (double beta : {0.25, 0.4}) {
    const ContactNetwork net = zigzag(beta, 0.7, 1.0, 0.8).network();
    const GeometricRattlers r0 = find_geometric_rattlers(net, true), r = find_geometric_rattlers(net, false);
    const std::function<ForceBalanceLp&()> no_lp = []() -> ForceBalanceLp& {
      throw std::logic_error("the LP was asked for");
    };
    MuSearchSettings s;
    s.rtol = 1e-3;
    WitnessSettings w;
    w.dual_rounds = 100;
    const GuessedMuSearch g =
        find_mu_min_from_guess(net, r0, r, no_lp, no_lp, 16, perturbed(zigzag_forces(net), 0.1, 3), s, w, false);
    const MuBracket& b = g.bracket;
    ASSERT_FALSE(b.frictionless || b.unbounded || b.below_floor) << beta;
    EXPECT_LE(b.lo, std::tan(beta) * (1 + 1e-9)) << beta;
    EXPECT_GE(b.hi, std::tan(beta) * (1 - 1e-9)) << beta;
    EXPECT_LE(b.hi / b.lo, 1 + s.rtol + 1e-12) << beta;
    EXPECT_EQ(g.lp_tests, 0);
    EXPECT_EQ(b.solves, 0);
    EXPECT_GE(g.found, 1);
    EXPECT_GE(g.certified, 2);  // the frictionless step and at least one below tan(beta)
    EXPECT_LE(b.tests, 8) << beta;
    EXPECT_NEAR(balance_residual(net, b.forces).friction_ratio, std::tan(beta), 1e-9);
  }
}
