// Exact free volumes and surfaces (lib/free_volume): FCC crystals against an independent
// quadrature over directions, random fluids against a grid flood-fill that converges as
// the grid shrinks, s_f against -dv_f/dsigma, invariance under box flips and relabelling,
// open cavities at low density, tiny cavities near close packing, soft-sphere overlaps,
// and the geometric equation of state against Carnahan-Starling.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <deque>

#include "errors.hpp"
#include "free_volume.hpp"
#include "hard_sphere_fluid.hpp"
#include "neighbors.hpp"
#include "particle_io.hpp"
#include "random.hpp"

using namespace sj;

namespace {

struct Config {
  Box box;
  Positions pos;
  std::vector<double> diameter;
};

// FCC with nearest-neighbour distance r_nn, n^3 cubic cells, unit diameters.
Config fcc(int n, double r_nn) {
  const double a = r_nn * std::sqrt(2.0);
  Config c;
  c.box = Box::cubic(a * n);
  const double basis[4][3] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
  for (int x = 0; x < n; ++x)
    for (int y = 0; y < n; ++y)
      for (int z = 0; z < n; ++z)
        for (const auto& b : basis) c.pos.emplace_back((x + b[0]) * a, (y + b[1]) * a, (z + b[2]) * a);
  c.diameter.assign(c.pos.size(), 1.0);
  return c;
}

Config fluid(long n, double phi, uint64_t seed, long sweeps = 200) {
  FluidRequest req;
  req.n = n, req.phi = phi, req.phi_start = std::min(phi, 0.45), req.equil_sweeps = sweeps, req.sweeps = 0;
  req.seed = seed;
  const FluidResult r = generate_fluid(req, nullptr);
  return {r.box, r.position, r.diameter};
}

// The exclusion spheres near sphere i (centres relative to r_i, radius s).
struct Sphere {
  Vec3 r;
  double s;
};
std::vector<Sphere> neighbours(const Config& c, int i, double radius, double scale = 1) {
  std::vector<Sphere> out;
  CellGrid grid(c.box, radius);
  grid.assign(c.pos);
  grid.for_each_near(c.pos[(size_t)i], i, [&](int j, const Vec3& d, double) {
    out.push_back({d, scale * 0.5 * (c.diameter[(size_t)i] + c.diameter[(size_t)j])});
  });
  return out;
}

// Independent reference 1: the cavity as the set reached along straight rays from r_i
// (true for the small FCC cavities, which are star-shaped about the lattice site):
// v = int dOmega t^3 / 3, s = int dOmega t^2 / |u.n|, Gauss-Legendre in cos(theta),
// midpoints in phi.
std::pair<double, double> star_quadrature(const std::vector<Sphere>& nb, int n_theta) {
  // Gauss-Legendre nodes on [-1, 1] by Newton iteration.
  std::vector<double> x((size_t)n_theta), w((size_t)n_theta);
  for (int k = 0; k < n_theta; ++k) {
    double t = std::cos(M_PI * (k + 0.75) / (n_theta + 0.5)), dp = 0;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1, p1 = t;
      for (int m = 2; m <= n_theta; ++m) {
        const double p2 = ((2 * m - 1) * t * p1 - (m - 1) * p0) / m;
        p0 = p1, p1 = p2;
      }
      dp = n_theta * (t * p1 - p0) / (t * t - 1);
      t -= p1 / dp;
    }
    x[(size_t)k] = t, w[(size_t)k] = 2 / ((1 - t * t) * dp * dp);
  }
  const int n_phi = 2 * n_theta;
  double v = 0, s = 0;
  for (int a = 0; a < n_theta; ++a)
    for (int b = 0; b < n_phi; ++b) {
      const double ct = x[(size_t)a], st = std::sqrt(1 - ct * ct), ph = 2 * M_PI * (b + 0.5) / n_phi;
      const Vec3 u(st * std::cos(ph), st * std::sin(ph), ct);
      double t_min = 1e300, cos_n = 1;
      for (const Sphere& sp : nb) {
        const double ur = u.dot(sp.r), disc = ur * ur - sp.r.squaredNorm() + sp.s * sp.s;
        if (disc <= 0 || ur <= 0) continue;
        const double t = ur - std::sqrt(disc);
        if (t < t_min) t_min = t, cos_n = std::sqrt(disc) / sp.s;  // |u.n| at the hit
      }
      const double dw = w[(size_t)a] * 2 * M_PI / n_phi;
      v += dw * t_min * t_min * t_min / 3;
      s += dw * t_min * t_min / cos_n;
    }
  return {v, s};
}

// Independent reference 2: flood fill on a cubic grid of spacing h through r_i
// (6-connected free nodes). The search cube starts at `half_width` and doubles whenever the
// fill reaches its edge; -1 if it still does at 8 times that.
double flood_fill(const std::vector<Sphere>& nb, double half_width, double h) {
  for (int attempt = 0; attempt < 4; ++attempt, half_width *= 2) {
    const int m = (int)std::ceil(half_width / h), side = 2 * m + 1;
    std::vector<char> state((size_t)side * side * side, 0);  // 0 unknown, 1 free, 2 blocked
    const auto index = [&](int a, int b, int c) { return ((size_t)(a + m) * side + (b + m)) * side + (c + m); };
    const auto is_free = [&](int a, int b, int c) {
      const Vec3 x(a * h, b * h, c * h);
      for (const Sphere& sp : nb)
        if ((x - sp.r).squaredNorm() < sp.s * sp.s) return false;
      return true;
    };
    std::deque<std::array<int, 3>> queue{{0, 0, 0}};
    state[index(0, 0, 0)] = 1;
    long count = 1;
    bool leaked = false;
    const int step[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    while (!queue.empty() && !leaked) {
      const auto p = queue.front();
      queue.pop_front();
      for (const auto& d : step) {
        const int a = p[0] + d[0], b = p[1] + d[1], c = p[2] + d[2];
        if (std::abs(a) > m || std::abs(b) > m || std::abs(c) > m) {
          leaked = true;
          break;
        }
        char& st = state[index(a, b, c)];
        if (st) continue;
        st = is_free(a, b, c) ? 1 : 2;
        if (st == 1) ++count, queue.push_back({a, b, c});
      }
    }
    if (!leaked) return (double)count * h * h * h;
  }
  return -1;
}

}  // namespace

TEST(FreeVolGeometry, FccCavityAgainstDirectionalQuadratureAtSeveralDensities) {
  for (double r_nn : {1.02, 1.05, 1.1, 1.2}) {
    const Config c = fcc(2, r_nn);
    FreeVolumeCalculator calc(c.box, c.pos, c.diameter, {});
    const auto ref = star_quadrature(neighbours(c, 0, 1.5 * r_nn), 600);
    for (int i : {0, 5, 31}) {
      const Cavity cav = calc.cavity(i);
      ASSERT_EQ(cav.status, CavityStatus::closed) << r_nn;
      EXPECT_NEAR(cav.volume / ref.first, 1, 2e-5) << "r_nn " << r_nn << " v " << cav.volume << " ref " << ref.first;
      EXPECT_NEAR(cav.surface / ref.second, 1, 2e-5)
          << "r_nn " << r_nn << " s " << cav.surface << " ref " << ref.second;
    }
    // A coarse flood fill agrees too (it does not assume a star-shaped cavity).
    const double size = std::cbrt(ref.first);
    const double grid = flood_fill(neighbours(c, 0, 1.5 * r_nn), size, size / 30);
    EXPECT_NEAR(grid / ref.first, 1, 0.05) << r_nn;  // grid error ~ h / size
  }
}

TEST(FreeVolGeometry, TinyCavitiesNearClosePackingScaleAsTheGapCubed) {
  // FCC at r_nn = 1 + g: the cavity shrinks self-similarly, v ~ c g^3 and s ~ c' g^2, and
  // the fan from a cavity vertex keeps full precision down to g = 1e-8 (v ~ 1e-25).
  const Config ref = fcc(2, 1 + 1e-3);
  const Cavity big = FreeVolumeCalculator(ref.box, ref.pos, ref.diameter, {}).cavity(3);
  for (double g : {1e-5, 1e-6, 1e-7, 1e-8}) {
    const Config c = fcc(2, 1 + g);
    FreeVolumeCalculator calc(c.box, c.pos, c.diameter, {});
    const Cavity cav = calc.cavity(3);
    ASSERT_EQ(cav.status, CavityStatus::closed);
    const double r = g / 1e-3;
    // Curvature corrections are O(g): 1e-3 relative at the reference gap.
    EXPECT_NEAR(cav.volume / (big.volume * r * r * r), 1, 3e-3) << g;
    EXPECT_NEAR(cav.surface / (big.surface * r * r), 1, 3e-3) << g;
    // s_f = -dv_f/dsigma, with a step of 1e-3 of the gap.
    const double rel = 1e-3 * g;
    const double dv = (calc.cavity_scaled(3, rel).volume - calc.cavity_scaled(3, -rel).volume) / (2 * rel);
    EXPECT_NEAR(-dv / cav.surface, 1, 1e-4) << g;
  }
}

TEST(FreeVolGeometry, RandomFluidAgainstConvergingFloodFill) {
  const Config c = fluid(108, 0.50, 5);
  FreeVolumeCalculator calc(c.box, c.pos, c.diameter, {});
  for (int i : {0, 17, 42, 77}) {
    const Cavity cav = calc.cavity(i);
    ASSERT_EQ(cav.status, CavityStatus::closed) << i;
    const std::vector<Sphere> nb = neighbours(c, i, 2.5);
    const double size = std::cbrt(cav.volume);
    std::vector<double> err;
    for (double cells : {8.0, 16.0, 32.0}) {
      const double grid = flood_fill(nb, size, size / cells);
      ASSERT_GT(grid, 0) << "flood fill left its search cube";
      err.push_back(std::abs(grid / cav.volume - 1));
      std::printf("flood fill, particle %d, h = v^(1/3)/%g: relative error %.2e\n", i, cells, err.back());
    }
    // Grid error ~ h: it must shrink with h and end within 2 % at v^(1/3) / 32.
    EXPECT_LT(err.back(), 0.02) << i << " v " << cav.volume;
    EXPECT_LT(err.back(), err.front() + 1e-3) << i;
  }
}

TEST(FreeVolGeometry, SurfaceIsMinusTheDerivativeOfVolumeWithSigma) {
  const Config c = fluid(108, 0.48, 7);
  FreeVolumeCalculator calc(c.box, c.pos, c.diameter, {});
  int checked = 0;
  for (int i = 0; i < 108; i += 9) {
    const Cavity cav = calc.cavity(i);
    if (cav.status != CavityStatus::closed) continue;
    const double rel = 1e-5 * std::cbrt(cav.volume);
    const Cavity up = calc.cavity_scaled(i, rel), down = calc.cavity_scaled(i, -rel);
    const double dv_dsigma = (up.volume - down.volume) / (2 * rel);
    EXPECT_NEAR(-dv_dsigma / cav.surface, 1, 1e-6) << i;
    EXPECT_DOUBLE_EQ(cav.surface_moment, cav.surface);  // unit diameters
    ++checked;
  }
  EXPECT_GE(checked, 10);
}

// A sphere caged by six neighbours on the axes at distances 1 + g_k (an octahedral cage,
// each gap its own), in a periodic box of 3.2 (the cages' images bound every power cell; the
// space between cages percolates): the central cavity is the star-shaped region about the
// centre bounded by the six exclusion spheres.
Config octahedral_cage(const double (&gap)[6]) {
  Config c;
  c.box = Box::cubic(3.2);
  const Vec3 centre(1.6, 1.6, 1.6);
  c.pos.push_back(centre);
  const Vec3 axis[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (int k = 0; k < 6; ++k) c.pos.push_back(centre + (1 + gap[k]) * axis[k]);
  c.diameter.assign(c.pos.size(), 1.0);
  return c;
}

TEST(FreeVolGeometry, CavityCagedAtContactTo1e9AgainstClosedFormAndQuadrature) {
  // The sheared states' smallest cavities: a centre within 1e-9 of its neighbours'
  // exclusion spheres. To first order in the gaps (the spheres' curvature adds O(g) = 1e-9
  // relative), the cavity is the rectangular box with sides g_+x + g_-x, ...: v = abc,
  // s = 2 (ab + bc + ca). Equal gaps (a cube) and unequal ones; v also against the
  // directional quadrature (whose surface integrand jumps at the box's edges, so it checks v only).
  const double equal[6] = {1e-9, 1e-9, 1e-9, 1e-9, 1e-9, 1e-9};
  const double unequal[6] = {1e-9, 3e-9, 2e-9, 5e-10, 1.5e-9, 4e-9};
  for (const auto* gap : {&equal, &unequal}) {
    const Config c = octahedral_cage(*gap);
    FreeVolumeCalculator calc(c.box, c.pos, c.diameter, {});
    const Cavity cav = calc.cavity(0);
    ASSERT_EQ(cav.status, CavityStatus::closed);
    const double a = (*gap)[0] + (*gap)[1], b = (*gap)[2] + (*gap)[3], h = (*gap)[4] + (*gap)[5];
    EXPECT_NEAR(cav.volume / (a * b * h), 1, 1e-6) << "v " << cav.volume;
    EXPECT_NEAR(cav.surface / (2 * (a * b + b * h + h * a)), 1, 1e-6) << "s " << cav.surface;
    EXPECT_NEAR(cav.volume / star_quadrature(neighbours(c, 0, 2.0), 600).first, 1, 1e-4);
    const CavityCheck check = check_cavity(calc, 0, cav);
    EXPECT_EQ(check.outcome, CheckOutcome::checked);
    EXPECT_LT(check.error, 1e-6);
  }
}

TEST(FreeVolCheck, RetriesWithSmallerStepsAcrossAWindowThatOpens) {
  // The cage's eight triangular windows close when the circumradius of three neighbours,
  // sqrt(2/3) (1 + g), falls below the exclusion radius 1: at g_c = sqrt(3/2) - 1. Just
  // below g_c the cavity is closed, but shrinking the radii by more than the window's
  // margin, sqrt(2/3) (g_c - g), opens it to the space outside the cage: v_f jumps there.
  const double g_c = std::sqrt(1.5) - 1;
  for (const double margin : {1e-7, 1e-14}) {
    const double g = g_c - margin / std::sqrt(2.0 / 3.0);
    const double gap[6] = {g, g, g, g, g, g};
    const Config c = octahedral_cage(gap);
    FreeVolumeCalculator calc(c.box, c.pos, c.diameter, {});
    const Cavity cav = calc.cavity(0);
    ASSERT_EQ(cav.status, CavityStatus::closed) << margin;
    // The first step (1e-4 of the cavity size, ~4e-5) opens the windows.
    EXPECT_EQ(calc.cavity_shrunk(0, calc.radius_step(kCheckStep * std::cbrt(cav.volume))).status, CavityStatus::open);
    const CavityCheck check = check_cavity(calc, 0, cav);
    if (margin > 1e-10) {
      // A smaller step stays below the margin: checked, and accurate.
      EXPECT_EQ(check.outcome, CheckOutcome::checked) << margin;
      EXPECT_LT(2 * check.step, margin);
      EXPECT_LT(check.error, 1e-5);
    } else {
      // No step the check tries stays below 1e-14: the cavity is at a transition.
      EXPECT_EQ(check.outcome, CheckOutcome::at_transition) << margin;
    }
  }
}

TEST(FreeVolCheck, ShearedStateWithNearContactsHasPositiveSurfacesAndPassesTheCheck) {
  // A sheared unjammed state (N = 256, phi = 0.45, strain 1 at 5e-5; the default study's
  // seed 3): its near-contacts (gaps ~1e-9) put short but resolved chords on faces with two
  // free corners, where the closing arc's orientation was once guessed from the far side
  // of the circle: 3 cavities of 256 came out 1e3..1e17 times too large, with negative s_f.
  const ParticleData data = read_particles("tests/data/sheared-phi045-near-contacts.xyz");
  const Frame& f = data.last();
  FreeVolumeRequest req;
  req.diameter_scale = frame_diameter_scale(closest_pair_ratio(f.box, f.position, data.diameter), 0, false, "f");
  FreeVolumeCalculator calc(f.box, f.position, data.diameter, req);
  int checked = 0;
  for (int i = 0; i < (int)data.size(); ++i) {
    const Cavity cav = calc.cavity(i);
    if (cav.status != CavityStatus::closed) continue;
    EXPECT_GT(cav.surface, 0) << i;
    EXPECT_GT(cav.volume, 0) << i;
    const CavityCheck check = check_cavity(calc, i, cav);
    EXPECT_NE(check.outcome, CheckOutcome::unresolved) << i;
    if (check.outcome != CheckOutcome::checked) continue;
    EXPECT_LT(check.error, 1e-4) << i << " v " << cav.volume << " s " << cav.surface;
    ++checked;
  }
  EXPECT_GE(checked, 200);
  // Sphere 31's cavity against a flood fill (grid 0.0031, half width 1: 2.7798e-3); the
  // wrong arc gave 3.698e-2.
  EXPECT_NEAR(calc.cavity(31).volume, 2.7798e-3, 2e-5);
}

TEST(FreeVolGeometry, InvariantUnderBoxFlipsAndRelabelling) {
  Config c = fluid(108, 0.50, 9);
  // A sheared box: tilt xz = 0.3 lx (the same particles, their images sheared).
  const Box tilted(c.box.lx(), c.box.ly(), c.box.lz(), 0, 0.3 * c.box.lx(), 0);
  // Map positions affinely so the configuration stays valid in the tilted box.
  Config t{tilted, {}, c.diameter};
  for (const Vec3& r : c.pos) t.pos.push_back(tilted.cartesian(c.box.fractional(r)));
  const double scale = non_overlapping_scale(t.box, t.pos, t.diameter);
  FreeVolumeRequest req;
  req.diameter_scale = std::min(1.0, scale);
  // The same lattice with tilt xz - lx: a box flip.
  const Box flipped(tilted.lx(), tilted.ly(), tilted.lz(), 0, tilted.xz() - tilted.lx(), 0);
  FreeVolumeCalculator a(t.box, t.pos, t.diameter, req), b(flipped, t.pos, t.diameter, req);
  // Relabelled: reversed order.
  Positions rev(t.pos.rbegin(), t.pos.rend());
  FreeVolumeCalculator r(t.box, rev, t.diameter, req);
  const int n = (int)t.pos.size();
  for (int i = 0; i < n; i += 5) {
    const Cavity ca = a.cavity(i), cb = b.cavity(i), cr = r.cavity(n - 1 - i);
    ASSERT_EQ(ca.status, cb.status);
    ASSERT_EQ(ca.status, cr.status);
    if (ca.status != CavityStatus::closed) continue;
    EXPECT_NEAR(cb.volume / ca.volume, 1, 1e-10) << i;
    EXPECT_NEAR(cb.surface / ca.surface, 1, 1e-10) << i;
    EXPECT_NEAR(cr.volume / ca.volume, 1, 1e-10) << i;
  }
}

TEST(FreeVolGeometry, OpenCavitiesAtLowDensityAreNeverNumbers) {
  const Config c = fluid(64, 0.15, 3, 50);
  FreeVolumeCalculator calc(c.box, c.pos, c.diameter, {});
  int open = 0;
  for (int i = 0; i < 64; ++i) {
    const Cavity cav = calc.cavity(i);
    if (cav.status == CavityStatus::open) {
      ++open;
      EXPECT_TRUE(std::isinf(cav.volume));
      EXPECT_TRUE(std::isinf(cav.surface));
    }
  }
  // At phi = 0.15 the exclusion spheres (radius sigma, 8 phi = 1.2 reduced density) leave a
  // percolating void: every cavity is open.
  EXPECT_EQ(open, 64);
  // A single sphere in a box: its cavity is the whole box minus its own images' nothing.
  Config one{Box::cubic(5), {Vec3(1, 1, 1), Vec3(3.5, 3.5, 3.5)}, {1, 1}};
  EXPECT_EQ(FreeVolumeCalculator(one.box, one.pos, one.diameter, {}).cavity(0).status, CavityStatus::open);
}

TEST(FreeVolGeometry, SoftSphereOverlapsShrinkTheExclusionDiameter) {
  Config c = fcc(2, 1.0);
  // Push sphere 1 towards sphere 0 so that they overlap by 1e-6 of a diameter.
  const Vec3 d = c.pos[1] - c.pos[0];
  c.pos[1] = c.pos[0] + d * (1 - 1e-6) / d.norm();
  const double scale = non_overlapping_scale(c.box, c.pos, c.diameter);
  EXPECT_NEAR(scale, (1 - 1e-6) * (1 - kOverlapMargin), 1e-15);
  EXPECT_THROW(FreeVolumeCalculator(c.box, c.pos, c.diameter, {}).cavity(0), DataError);
  FreeVolumeRequest req;
  req.diameter_scale = scale;
  FreeVolumeCalculator calc(c.box, c.pos, c.diameter, req);
  const Cavity a = calc.cavity(0), b = calc.cavity(2);
  EXPECT_EQ(a.status, CavityStatus::closed);
  EXPECT_GT(a.volume, 0);
  EXPECT_LT(a.volume, 1e-16);  // pinned by its closest neighbour at a gap of 1e-9
  EXPECT_GT(b.volume, 0);
  // Non-overlapping spheres keep scale 1.
  const Config ok = fcc(2, 1.01);
  EXPECT_EQ(non_overlapping_scale(ok.box, ok.pos, ok.diameter), 1.0);
}

TEST(FreeVolGeometry, PolydisperseAgainstFloodFill) {
  Config c = fluid(108, 0.45, 11);
  // Shrink every other sphere by 10 %: still no overlaps, cavities grow.
  for (size_t k = 0; k < c.diameter.size(); k += 2) c.diameter[k] = 0.9;
  FreeVolumeCalculator calc(c.box, c.pos, c.diameter, {});
  for (int i : {0, 1, 30, 31}) {
    const Cavity cav = calc.cavity(i);
    if (cav.status != CavityStatus::closed) continue;
    const double size = std::cbrt(cav.volume);
    const double grid = flood_fill(neighbours(c, i, 2.5), size, size / 32);
    ASSERT_GT(grid, 0);
    EXPECT_NEAR(grid / cav.volume, 1, 0.02) << i;
  }
}

TEST(FreeVolPhysics, GeometricEquationOfStateMatchesCarnahanStarling) {
  // P/(rho kT) = 1 + (sigma/6) <s_f/v_f> (Speedy & Reiss), exact for hard spheres in
  // equilibrium when every cavity is closed (true at phi = 0.5).
  const double phi = 0.50;
  std::vector<double> samples;
  for (uint64_t seed : {1, 2, 3}) {
    const Config c = fluid(256, phi, seed, 1500);
    FreeVolumeCalculator calc(c.box, c.pos, c.diameter, {});
    double sum = 0;
    for (int i = 0; i < 256; ++i) {
      const Cavity cav = calc.cavity(i);
      ASSERT_EQ(cav.status, CavityStatus::closed);
      sum += cav.surface / cav.volume;
    }
    samples.push_back(1 + sum / 256 / 6);
  }
  double mean = 0, var = 0;
  for (double x : samples) mean += x / 3;
  for (double x : samples) var += (x - mean) * (x - mean) / 2;
  const double cs = carnahan_starling(phi), err = std::sqrt(var / 3);
  // Within 5 % (finite N, short runs, heavy tail of s/v) and 4 standard errors.
  std::printf("geometric EOS %.4f +- %.4f, Carnahan-Starling %.4f\n", mean, err, cs);
  EXPECT_NEAR(mean / cs, 1, 0.05);
  EXPECT_LT(std::abs(mean - cs), 4 * err + 0.02 * cs);
}

TEST(FreeVolHistogram, LogBinsNormalisedPerParticle) {
  VolumeHistogram h(1e-6, 1, 2);
  ASSERT_EQ(h.lo.size(), 12u);
  std::vector<Cavity> cav(4);
  cav[0].volume = 2e-6, cav[1].volume = 5e-1, cav[2].volume = 1e-9;
  cav[3].status = CavityStatus::open, cav[3].volume = INFINITY;
  h.add_sample(cav);
  EXPECT_NEAR(h.density[0][0] * (h.hi[0] - h.lo[0]), 0.25, 1e-12);
  EXPECT_NEAR(h.density[0][11] * (h.hi[11] - h.lo[11]), 0.25, 1e-12);
  EXPECT_EQ(h.below[0], 1);
  EXPECT_EQ(h.above[0], 0);
}

TEST(FreeVolFrame, FrameAnalysisMeansAndDerivativeCheck) {
  const Config c = fluid(108, 0.48, 7);
  FreeVolumeCalculator calc(c.box, c.pos, c.diameter, {});
  std::vector<int> sel(108);
  for (int i = 0; i < 108; ++i) sel[(size_t)i] = i;
  const FreeVolumeFrame fr = analyse_free_volumes(calc, sel, 8, 1.0);
  ASSERT_EQ(fr.cavities.size(), 108u);
  long closed = 0;
  double sum_v = 0;
  for (int i = 0; i < 108; ++i) {
    const Cavity cav = calc.cavity(i);
    EXPECT_EQ(cav.volume, fr.cavities[(size_t)i].volume);  // the same cavities, bit for bit
    if (cav.status == CavityStatus::closed) ++closed, sum_v += cav.volume;
  }
  EXPECT_EQ(fr.closed, closed);
  EXPECT_DOUBLE_EQ(fr.mean_volume, sum_v / (double)closed);
  EXPECT_EQ(fr.checked, 8);
  EXPECT_GT(fr.check_error, 0);
  EXPECT_LT(fr.check_error, 1e-5);  // s_f = -dv_f/dsigma on a fluid
  EXPECT_EQ(analyse_free_volumes(calc, sel, 0, 1.0).checked, 0);
}

TEST(FreeVolFrame, DiameterScaleSelectionAndBins) {
  EXPECT_EQ(frame_diameter_scale(1.2, 0, false, "f"), 1.0);
  EXPECT_DOUBLE_EQ(frame_diameter_scale(0.9, 0, false, "f"), 0.9 * (1 - kOverlapMargin));
  EXPECT_EQ(frame_diameter_scale(1.2, 0.5, false, "f"), 0.5);
  EXPECT_THROW(frame_diameter_scale(0.9, 0, true, "f"), DataError);
  EXPECT_THROW(frame_diameter_scale(1.2, 1.3, false, "f"), DataError);
  EXPECT_EQ(parse_selection("3,0-2,2", 5), (std::vector<int>{0, 1, 2, 3}));
  EXPECT_THROW(parse_selection("0-5", 5), UsageError);
  EXPECT_THROW(parse_selection("a", 5), UsageError);
  // Bin counts that overflow (issue 12: --per-decade 1e9 crashed) are refused up front.
  try {
    VolumeHistogram h(1e-27, 1, 1000000000L);
    FAIL() << "2.7e10 bins accepted";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("--per-decade 1000000000"), std::string::npos) << e.what();
  }
  VolumeHistogram h(1e-6, 1, 1);
  std::vector<Cavity> a(2), b(2);
  a[0].volume = 2e-6, a[1].volume = 2e-6, b[0].volume = 2e-6, b[1].volume = 0.5;
  h.add_sample(a), h.add_sample(b);
  const std::vector<Estimate> m = h.mean_density();
  ASSERT_EQ(m.size(), 6u);
  const double w0 = h.hi[0] - h.lo[0];
  EXPECT_NEAR(m[0].mean * w0, 0.75, 1e-12);
  EXPECT_NEAR(m[0].error * w0, 0.25, 1e-12);  // sqrt(((1 - .75)^2 + (.5 - .75)^2) / 1 / 2)
  EXPECT_EQ(h.total_below() + h.total_above(), 0);
}
