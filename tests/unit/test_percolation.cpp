// Physics tests of wrapping clusters (lib/percolation, behind percolate): 3D site
// percolation on a simple cubic lattice (the full lattice wraps in x, y and z, a plane in its
// two directions, a line in one, nothing in none; the wrapping threshold p_c = 0.3116 from
// the crossing of two sizes), straddling clusters, sheared boxes, selection rules.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <numeric>
#include <random>

#include "contacts_fabric.hpp"
#include "lattices.hpp"
#include "percolation.hpp"

using namespace sj;
using namespace sj::fixtures;

// ---------------------------------------------------------------- percolation

namespace {
// Bonds of an L^3 simple cubic lattice with periodic wrap: the image shift is +-1 when a
// bond crosses the box (box vectors L, sites at integer positions).
struct ScLattice {
  int l;
  int index(int x, int y, int z) const { return (z * l + y) * l + x; }
};

// Occupation fraction at which the cluster of newly added sites first wraps, for one
// random order (Newman-Ziff).
double first_wrap_fraction(int l, std::mt19937_64& rng) {
  const ScLattice s{l};
  const int n = l * l * l;
  std::vector<int> order((size_t)n);
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), rng);
  std::vector<char> on((size_t)n, 0);
  WrappingUnionFind uf(n);
  for (int k = 0; k < n; ++k) {
    const int site = order[(size_t)k];
    on[(size_t)site] = 1;
    const int x = site % l, y = (site / l) % l, z = site / (l * l);
    const int c[3] = {x, y, z};
    for (int axis = 0; axis < 3; ++axis)
      for (int step : {-1, 1}) {
        int q[3] = {c[0], c[1], c[2]};
        q[axis] += step;
        Int3 shift = Int3::Zero();
        if (q[axis] < 0) q[axis] += l, shift[axis] = -1;
        if (q[axis] >= l) q[axis] -= l, shift[axis] = 1;
        const int j = s.index(q[0], q[1], q[2]);
        if (on[(size_t)j]) uf.unite(site, j, shift);
      }
    if (uf.wrap_rank(site) > 0) return (k + 1.0) / n;
  }
  return 1.0;
}
}  // namespace

TEST(Percolation, SimpleCubicLatticeWrapsInTheDirectionsItsSitesSpan) {
  // Sites of the L^3 simple cubic lattice (spacing sigma: every bond a contact), occupied by
  // a rule: the whole lattice is one cluster wrapping in x, y and z; an empty one has no
  // cluster; a plane wraps in its two directions and is bounded across; a line in one; a
  // plane cut by a missing row along y wraps along y only (touching both x faces is not
  // wrapping in x).
  const int l = 5;
  const Lattice s = sc(l);
  const int n = (int)s.pos.size();
  const std::vector<Contact> c = find_contacts(s.box, s.pos, s.diameter, 1e-6);
  ASSERT_EQ((int)c.size(), 3 * n);  // 6 bonds a site, each counted once
  using Site = std::array<int, 3>;  // integer coordinates
  auto site = [&](int i) {
    const Vec3& r = s.pos[(size_t)i];
    return Site{{(int)std::lround(r[0]), (int)std::lround(r[1]), (int)std::lround(r[2])}};
  };
  using Rule = std::function<bool(const Site&)>;
  const Rule all = [](const Site&) { return true; };
  const Rule none = [](const Site&) { return false; };
  const Rule plane_z2 = [](const Site& q) { return q[2] == 2; };
  const Rule plane_x3 = [](const Site& q) { return q[0] == 3; };
  const Rule line_y = [](const Site& q) { return q[0] == 1 && q[2] == 4; };
  const Rule cut_plane = [](const Site& q) { return q[2] == 2 && q[0] != 0; };
  struct Case {
    const char* name;
    Rule occupied;
    int clusters, size, rank;
    std::array<bool, 3> unbounded;
  };
  const std::vector<Case> cases = {
      {"full", all, 1, l * l * l, 3, {{true, true, true}}},
      {"empty", none, 0, 0, 0, {{false, false, false}}},
      {"plane z = 2", plane_z2, 1, l * l, 2, {{true, true, false}}},
      {"plane x = 3", plane_x3, 1, l * l, 2, {{false, true, true}}},
      {"line along y", line_y, 1, l, 1, {{false, true, false}}},
      {"plane z = 2 without the row x = 0", cut_plane, 1, l * (l - 1), 1, {{false, true, false}}},
  };
  for (const Case& k : cases) {
    std::vector<char> sel((size_t)n, 0);
    for (int i = 0; i < n; ++i) sel[(size_t)i] = k.occupied(site(i));
    const PercolationResult r = analyse_clusters(s.box, n, c, sel, WrapRequirement::any);
    EXPECT_EQ(r.clusters, k.clusters) << k.name;
    EXPECT_EQ(r.largest.size, k.size) << k.name;
    EXPECT_EQ(r.wrap_rank, k.rank) << k.name;
    EXPECT_EQ(r.percolates, k.rank > 0) << k.name;
    EXPECT_EQ(r.unbounded, k.unbounded) << k.name;
    EXPECT_EQ(r.largest.unbounded, k.unbounded) << k.name;
    // Each requirement asks for what it names.
    const std::array<WrapRequirement, 3> axis = {WrapRequirement::x, WrapRequirement::y, WrapRequirement::z};
    for (size_t a = 0; a < 3; ++a)
      EXPECT_EQ(analyse_clusters(s.box, n, c, sel, axis[a]).percolates, k.unbounded[a]) << k.name << " axis " << a;
    EXPECT_EQ(analyse_clusters(s.box, n, c, sel, WrapRequirement::all).percolates, k.rank == 3) << k.name;
  }
  // The Newman-Ziff helper of the threshold test on the same lattice: it finds the wrap
  // before the last site goes in (the lattice less one site still wraps; 1.0 means it never
  // saw one), and not before a path around the box has its l sites.
  std::mt19937_64 rng(5);
  for (int t = 0; t < 20; ++t) {
    const double f = first_wrap_fraction(l, rng);
    EXPECT_LT(f, 1.0);
    EXPECT_GE(f, (double)l / n);
  }
}

TEST(Percolation, SimpleCubicSiteThresholdFromCrossing) {
  // Wrapping probabilities R_L(p) of two sizes (8 and 16) cross near p_c = 0.3116 (Lorenz & Ziff).
  std::mt19937_64 rng(2024);
  const int samples = 3000;
  const std::vector<int> sizes = {8, 16};
  std::vector<std::vector<double>> wrap_at(sizes.size());
  for (size_t s = 0; s < sizes.size(); ++s) {
    for (int t = 0; t < samples; ++t) wrap_at[s].push_back(first_wrap_fraction(sizes[s], rng));
    std::sort(wrap_at[s].begin(), wrap_at[s].end());
  }
  auto r_of = [&](size_t s, double p) {
    return (double)(std::upper_bound(wrap_at[s].begin(), wrap_at[s].end(), p) - wrap_at[s].begin()) / samples;
  };
  // Least-squares line through D(p) = R_16 - R_8 in a window around the crossing (narrow:
  // D is curved further out); its root is p_c.
  double sp = 0, sd = 0, spp = 0, spd = 0;
  int pts = 0;
  for (double p = 0.300; p <= 0.3225; p += 0.0005) {
    const double d = r_of(1, p) - r_of(0, p);
    sp += p, sd += d, spp += p * p, spd += p * d, ++pts;
  }
  const double slope = (pts * spd - sp * sd) / (pts * spp - sp * sp), icept = (sd - slope * sp) / pts;
  const double p_c = -icept / slope;
  EXPECT_NEAR(p_c, 0.3116, 0.004) << "crossing at " << p_c;
  RecordProperty("p_c", std::to_string(p_c));
  EXPECT_GT(slope, 0);  // the larger system rises faster through p_c
}

TEST(Percolation, StraddlingClusterIsNotWrapping) {
  // A chain of touching spheres along x in a box of length 10: 9 spheres from x = 5.5
  // across the boundary to x = 3.5 (via 9.5, 0.5, ...) touch both faces but leave a gap:
  // not percolating. The tenth sphere closes the ring around the box.
  const Box box(10, 6, 6, 0, 1.5, 0);
  Positions pos;
  for (int k = 0; k < 9; ++k) pos.push_back(Vec3(std::fmod(5.5 + k, 10.0), 3, 3));
  std::vector<double> d(pos.size(), 1.0);
  auto analyse = [&](const Positions& p, const std::vector<double>& dd) {
    const std::vector<Contact> c = find_contacts(box, p, dd, 1e-6);
    return analyse_clusters(box, (int)p.size(), c, std::vector<char>(p.size(), 1), WrapRequirement::any);
  };
  PercolationResult r = analyse(pos, d);
  EXPECT_EQ(r.clusters, 1);
  EXPECT_EQ(r.largest.size, 9);
  EXPECT_FALSE(r.percolates);
  EXPECT_EQ(r.wrap_rank, 0);
  pos.push_back(Vec3(4.5, 3, 3)), d.push_back(1.0);
  r = analyse(pos, d);
  EXPECT_TRUE(r.percolates);
  EXPECT_EQ(r.best.size, 10);
  EXPECT_EQ(r.wrap_rank, 1);
  EXPECT_TRUE(r.unbounded[0]);
  EXPECT_FALSE(r.unbounded[1] || r.unbounded[2]);
  EXPECT_FALSE(meets(WrapRequirement::z, r.best.wrap_rank, r.best.unbounded));
}

TEST(Percolation, ShearedBoxesMatchTheUnshearedEquivalent) {
  // A diluted simple cubic lattice (occupation 0.45, above p_c), in its orthorhombic box
  // and in boxes whose tilt is a whole number of box lengths (the same lattice, other
  // basis): identical clusters, ranks and unbounded axes. Then sheared affinely by a
  // strain small enough to keep every bond: the same clusters and ranks, and box flips
  // of the sheared box agree with it exactly.
  const int l = 10;
  std::mt19937_64 rng(77);
  std::bernoulli_distribution occupied(0.45);
  std::vector<Vec3> frac;
  for (int z = 0; z < l; ++z)
    for (int y = 0; y < l; ++y)
      for (int x = 0; x < l; ++x)
        if (occupied(rng)) frac.push_back(Vec3((x + 0.5) / l, (y + 0.5) / l, (z + 0.5) / l));
  const int n = (int)frac.size();
  const std::vector<double> d((size_t)n, 1.0);
  auto run = [&](const Box& box, const Positions& pos) {
    const std::vector<Contact> c = find_contacts(box, pos, d, 0.1);
    return analyse_clusters(box, n, c, std::vector<char>((size_t)n, 1), WrapRequirement::any);
  };
  const Box cube = Box::cubic(l);
  Positions pos;
  for (const Vec3& s : frac) pos.push_back(cube.cartesian(s));
  const PercolationResult ref = run(cube, pos);
  ASSERT_TRUE(ref.percolates);
  EXPECT_EQ(ref.wrap_rank, 3);
  for (double tilt : {(double)l, -(double)l, 2.0 * l}) {
    const PercolationResult r = run(Box(l, l, l, 0, tilt, 0), pos);
    EXPECT_EQ(r.clusters, ref.clusters) << tilt;
    EXPECT_EQ(r.largest.size, ref.largest.size) << tilt;
    EXPECT_EQ(r.wrap_rank, ref.wrap_rank) << tilt;
    EXPECT_EQ(r.unbounded, ref.unbounded) << tilt;
  }
  for (double gamma : {0.05, 0.2, -0.2}) {
    const Box sheared(l, l, l, 0, gamma * l, 0);
    Positions spos;
    for (const Vec3& s : frac) spos.push_back(sheared.cartesian(s));
    const PercolationResult r = run(sheared, spos);
    EXPECT_EQ(r.clusters, ref.clusters) << gamma;
    EXPECT_EQ(r.largest.size, ref.largest.size) << gamma;
    EXPECT_EQ(r.wrap_rank, ref.wrap_rank) << gamma;
    const PercolationResult flipped = run(Box(l, l, l, 0, gamma * l - l, 0), spos);
    EXPECT_EQ(flipped.clusters, r.clusters) << gamma;
    EXPECT_EQ(flipped.largest.size, r.largest.size) << gamma;
    EXPECT_EQ(flipped.unbounded, r.unbounded) << gamma;
  }
}

TEST(Percolation, SelectionRules) {
  // FCC: everyone has 12 caged contacts, selected by both rules. SC: 6 contacts, z6
  // selects all and stable4 too (not in one half space); SC with a vacancy: the six
  // neighbours have 5 contacts in a closed half space, dropped by both.
  const Lattice f = fcc(3);
  const std::vector<Contact> cf = find_contacts(f.box, f.pos, f.diameter, 1e-6);
  for (int z : contact_numbers((int)f.pos.size(), cf)) ASSERT_EQ(z, 12);
  for (SelectionRule rule : {SelectionRule::z6, SelectionRule::stable4}) {
    const std::vector<char> sel = select_spheres((int)f.pos.size(), cf, rule);
    EXPECT_EQ(std::count(sel.begin(), sel.end(), 1), (long)f.pos.size());
  }
  const Lattice full = sc(5);
  const std::vector<Contact> cfull = find_contacts(full.box, full.pos, full.diameter, 1e-6);
  for (int z : contact_numbers((int)full.pos.size(), cfull)) ASSERT_EQ(z, 6);
  for (SelectionRule rule : {SelectionRule::z6, SelectionRule::stable4}) {
    const std::vector<char> sel = select_spheres((int)full.pos.size(), cfull, rule);
    EXPECT_EQ(std::count(sel.begin(), sel.end(), 1), (long)full.pos.size());
  }
  Lattice s = sc(5);
  const Vec3 vacancy = s.pos.front();
  s.pos.erase(s.pos.begin()), s.diameter.pop_back();
  const int n = (int)s.pos.size();
  const std::vector<Contact> cs = find_contacts(s.box, s.pos, s.diameter, 1e-6);
  const std::vector<int> zs = contact_numbers(n, cs);
  std::vector<char> neighbour((size_t)n, 0);  // the six sites one bond from the vacancy
  for (int i = 0; i < n; ++i)
    neighbour[(size_t)i] = std::abs(s.box.minimum_image(s.pos[(size_t)i] - vacancy).norm() - 1) < 1e-9;
  ASSERT_EQ(std::count(neighbour.begin(), neighbour.end(), 1), 6);
  for (int i = 0; i < n; ++i) EXPECT_EQ(zs[(size_t)i], neighbour[(size_t)i] ? 5 : 6) << i;
  for (SelectionRule rule : {SelectionRule::z6, SelectionRule::stable4}) {
    const std::vector<char> sel = select_spheres(n, cs, rule);
    EXPECT_EQ(std::count(sel.begin(), sel.end(), 1), (long)n - 6);
    for (int i = 0; i < n; ++i)
      EXPECT_EQ(sel[(size_t)i], !neighbour[(size_t)i]) << "sphere " << i;  // exactly the six dropped
  }
}

TEST(Percolation, Stable4NrDropsTheContactsOfRattlersOnceBeforeTheTest) {
  // Sphere 0 at the centre of a tetrahedron of spheres 1-4 (4 contacts, no closed half
  // space): stable4 selects it. Spheres 1-4 touch only sphere 0 and 2, 3, 4 are rattlers
  // (Z = 1). Built from the contact list alone (select_spheres reads the directions, not the
  // positions).
  const double a = 1 / std::sqrt(3.0);
  const Vec3 tet[4] = {Vec3(a, a, a), Vec3(a, -a, -a), Vec3(-a, a, -a), Vec3(-a, -a, a)};
  std::vector<Contact> c;
  for (int k = 0; k < 4; ++k) c.push_back({0, 1 + k, Int3(0, 0, 0), tet[k], 0.0});
  const std::vector<char> s4 = select_spheres(5, c, SelectionRule::stable4);
  const std::vector<char> nr = select_spheres(5, c, SelectionRule::stable4_nr);
  EXPECT_EQ(s4[0], 1);  // four contacts spanning every direction
  EXPECT_EQ(nr[0], 0);  // all four are with rattlers (Z = 1): none counts
  // Give three of the four neighbours three more contacts each (Z = 4, with directions that
  // span): sphere 0 keeps 3 counted contacts, below D + 1: still not selected; the fourth
  // neighbour too, and it is selected again. Only one pass: the neighbours' own rattler
  // contacts do not make them rattlers after the drop.
  int next = 5;
  // Neighbour 1 + k sees sphere 0 along -tet[k]; its other three contacts along -tet[m],
  // m != k, complete a tetrahedron of directions.
  auto cage = [&](int k) {
    for (int m = 0; m < 4; ++m)
      if (m != k) c.push_back({1 + k, next++, Int3(0, 0, 0), -tet[m], 0.0});
  };
  for (int k = 0; k < 3; ++k) cage(k);
  std::vector<char> sel = select_spheres(next, c, SelectionRule::stable4_nr);
  EXPECT_EQ(sel[0], 0);
  cage(3);
  sel = select_spheres(next, c, SelectionRule::stable4_nr);
  EXPECT_EQ(sel[0], 1);
  EXPECT_EQ(sel[1], 0);  // sphere 1: contacts to 0 (Z = 4) and three rattlers (Z = 1): one counted
  EXPECT_EQ(select_spheres(next, c, SelectionRule::stable4)[1], 1);
  EXPECT_EQ(parse_selection_rule("stable4-nr"), SelectionRule::stable4_nr);
}

TEST(Percolation, GroupsByNReduceToProbabilityAndMeans) {
  PercolationByN groups;
  PercolationResult yes, no;
  yes.n = no.n = 10;
  yes.percolates = true, yes.selected = 8, yes.largest.size = 6, yes.unbounded = {true, false, true};
  no.selected = 4, no.largest.size = 2;
  groups[10].add(yes, 0.6), groups[10].add(no, 0.62), groups[10].add(yes, 0.64), groups[10].add(no, 0.6);
  PercolationResult big = yes;
  big.n = 20;
  groups[20].add(big, 0.7);
  ASSERT_EQ(groups.size(), 2u);
  EXPECT_EQ(groups.begin()->first, 10);  // increasing N
  const PercolationGroup& g = groups.at(10);
  EXPECT_EQ(g.configurations, 4);
  EXPECT_DOUBLE_EQ(g.probability().mean, 0.5);
  EXPECT_DOUBLE_EQ(g.probability().error, std::sqrt(0.25 / 4));
  EXPECT_DOUBLE_EQ(g.largest_fraction().mean, 0.4);
  EXPECT_DOUBLE_EQ(g.selected_fraction().mean, 0.6);
  EXPECT_DOUBLE_EQ(g.mean_phi().mean, 0.615);
  EXPECT_DOUBLE_EQ(g.unbounded_fraction(0), 0.5);
  EXPECT_DOUBLE_EQ(g.unbounded_fraction(1), 0.0);
  EXPECT_DOUBLE_EQ(groups.at(20).probability().mean, 1.0);
}
