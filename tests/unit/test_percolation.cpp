// Physics tests of wrapping clusters (lib/percolation, behind percolate): 3D site
// percolation on a simple cubic lattice, straddling clusters, sheared boxes, selection rules.
#include "contacts_fabric.hpp"
#include "lattices.hpp"
#include "percolation.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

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
  for (SelectionRule rule : {SelectionRule::z6, SelectionRule::stable4}) {
    const std::vector<char> sel = select_spheres((int)f.pos.size(), cf, rule);
    EXPECT_EQ(std::count(sel.begin(), sel.end(), 1), (long)f.pos.size());
  }
  Lattice s = sc(5);
  s.pos.erase(s.pos.begin()), s.diameter.pop_back();
  const std::vector<Contact> cs = find_contacts(s.box, s.pos, s.diameter, 1e-6);
  for (SelectionRule rule : {SelectionRule::z6, SelectionRule::stable4}) {
    const std::vector<char> sel = select_spheres((int)s.pos.size(), cs, rule);
    EXPECT_EQ(std::count(sel.begin(), sel.end(), 1), (long)s.pos.size() - 6);
  }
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
