// The DEM contact law of a block (lib/dem_contact_law.hpp), checked against itself where the
// code promises equal bits: the fast law against the full one for every contact the fast law
// keeps, and a whole block against the same contacts one at a time (lane width and position in
// the block must not matter), for every variant a model runs (history or not, the spring
// advanced or only re-evaluated, capped or LAMMPS sliding).
#include <gtest/gtest.h>

#include <climits>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "dem_contact_law.hpp"

using namespace sj;

namespace {

// Contacts of unit spheres: overlaps up to 1e-3, velocities ~1e-4, springs in the tangent
// plane of the previous normal, most of them well inside Coulomb's cone and a few beyond it
// (which slide) or turned by a large angle (both left to the full law by the fast one).
BlockIn random_block(unsigned seed, size_t m) {
  std::mt19937_64 g(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  BlockIn in{};
  for (size_t b = 0; b < m; ++b) {
    double nx = u(g), ny = u(g), nz = u(g);
    const double len = std::sqrt(nx * nx + ny * ny + nz * nz);
    nx /= len, ny /= len, nz /= len;
    const double r = 1 - 1e-3 * (0.5 + 0.5 * u(g));
    in.dx[b] = r * nx, in.dy[b] = r * ny, in.dz[b] = r * nz;
    in.sigma[b] = 1, in.ri[b] = 0.5, in.rj[b] = 0.5;
    in.vx[b] = 1e-4 * u(g), in.vy[b] = 1e-4 * u(g), in.vz[b] = 1e-4 * u(g);
    in.ax[b] = 1e-4 * u(g), in.ay[b] = 1e-4 * u(g), in.az[b] = 1e-4 * u(g);
    in.ux[b] = 1e-4 * u(g), in.uy[b] = 1e-4 * u(g), in.uz[b] = 1e-4 * u(g);
    in.bx[b] = 1e-4 * u(g), in.by[b] = 1e-4 * u(g), in.bz[b] = 1e-4 * u(g);
    // a spring in the plane of a normal tilted by a small angle (every 8th: a large one)
    const double tilt = b % 8 == 7 ? 0.2 : 1e-4;
    const double mx = nx + tilt * u(g), my = ny + tilt * u(g), mz = nz + tilt * u(g);
    double sx = u(g), sy = u(g), sz = u(g);
    const double mm = mx * mx + my * my + mz * mz, sm = (sx * mx + sy * my + sz * mz) / mm;
    sx -= sm * mx, sy -= sm * my, sz -= sm * mz;
    const double size = b % 5 == 4 ? 5e-3 : 1e-5;  // every 5th: far beyond mu |F_n| / kt
    in.sx[b] = size * sx, in.sy[b] = size * sy, in.sz[b] = size * sz;
  }
  return in;
}

const Law kLaw{1.0, 2.0 / 7.0, 0.5, 1e-3, 0.05, 0.02, true};

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// The output rows of contact a of `x` and contact b of `y`, bit for bit.
void expect_same_row(const BlockOut& x, size_t a, const BlockOut& y, size_t b, const char* what) {
  for (auto row : kOutRows) EXPECT_TRUE(same_bits((x.*row)[a], (y.*row)[b])) << what << ": contact " << a;
}

template <bool kHistory, bool kAdvance, bool kLammpsRule>
void fast_agrees_with_full(unsigned seed) {
  const size_t m = kBlock;
  const BlockIn in = random_block(seed, m);
  BlockOut fast{}, full{};
  contact_law<true, kHistory, kAdvance, kLammpsRule, true>(kLaw, in, m, fast);
  contact_law<true, kHistory, kAdvance, kLammpsRule, false>(kLaw, in, m, full);
  size_t kept = 0, slid = 0;
  for (size_t b = 0; b < m; ++b) {
    slid += full.sliding[b] != 0;
    if (fast.redo[b] != 0) continue;  // left to the full law
    ++kept;
    EXPECT_EQ(full.sliding[b], 0) << "the fast law kept a contact that slides: " << b;
    expect_same_row(fast, b, full, b, "fast against full");
  }
  // Both kinds of contact are in the block: the check covers the fast law and its hand-off
  // (without a spring, velocities of 1e-4 slide nowhere: the dashpot alone is far below mu F_n).
  EXPECT_GT(kept, m / 2);
  if (kHistory) {
    EXPECT_GT(slid, 0u);
  }
}

template <bool kTangential, bool kHistory, bool kAdvance, bool kLammpsRule>
void block_agrees_with_one_at_a_time(unsigned seed) {
  const size_t m = kBlock;
  const BlockIn in = random_block(seed, m);
  BlockOut whole{};
  contact_law<kTangential, kHistory, kAdvance, kLammpsRule, false>(kLaw, in, m, whole);
  for (size_t b = 0; b < m; ++b) {
    BlockIn one{};
    for (auto row : kInRows) (one.*row)[0] = (in.*row)[b];
    BlockOut out{};
    contact_law<kTangential, kHistory, kAdvance, kLammpsRule, false>(kLaw, one, 1, out);
    expect_same_row(out, 0, whole, b, "one contact against the block");
  }
}

}  // namespace

TEST(DemLaw, FastLawGivesTheFullLawsBitsWhereItHolds) {
  for (unsigned seed : {1u, 2u, 3u}) {
    fast_agrees_with_full<true, true, false>(seed);   // capped spring, advanced
    fast_agrees_with_full<true, true, true>(seed);    // LAMMPS sliding, advanced
    fast_agrees_with_full<true, false, false>(seed);  // re-evaluation without a step
    fast_agrees_with_full<true, false, true>(seed);
    fast_agrees_with_full<false, false, false>(seed);  // tangential dashpot, no history
  }
}

TEST(DemLaw, ABlockGivesTheBitsOfItsContactsOneAtATime) {
  for (unsigned seed : {4u, 5u}) {
    block_agrees_with_one_at_a_time<false, false, false, false>(seed);  // normal force only
    block_agrees_with_one_at_a_time<true, false, false, false>(seed);
    block_agrees_with_one_at_a_time<true, true, true, false>(seed);
    block_agrees_with_one_at_a_time<true, true, true, true>(seed);
    block_agrees_with_one_at_a_time<true, true, false, false>(seed);
  }
}

TEST(DemLaw, ASlidingContactIsAtTheCoulombLimitAndItsSpringCapped) {
  // The physics the bit checks rely on: where the full law says "sliding", |F_t| = mu |F_n|
  // (to round-off) and, capped, kt |s| <= mu |F_n|.
  const BlockIn in = random_block(6, kBlock);
  BlockOut out{};
  contact_law<true, true, true, false, false>(kLaw, in, kBlock, out);
  size_t slid = 0;
  for (size_t b = 0; b < kBlock; ++b) {
    const double ft = std::sqrt(out.ftx[b] * out.ftx[b] + out.fty[b] * out.fty[b] + out.ftz[b] * out.ftz[b]);
    const double limit = kLaw.mu * std::fabs(out.fn[b]);
    const double s = std::sqrt(out.sx[b] * out.sx[b] + out.sy[b] * out.sy[b] + out.sz[b] * out.sz[b]);
    EXPECT_LE(ft, limit * (1 + 1e-12)) << b;
    if (out.sliding[b] != 0) {
      ++slid;
      EXPECT_NEAR(ft, limit, 1e-12 * limit) << b;
      EXPECT_LE(kLaw.kt * s, limit * (1 + 1e-12)) << b;
    }
  }
  EXPECT_GT(slid, 0u);
}

// A golden file of the law, as LAMMPS's force-style tests keep one per pair style
// (unittest/force-styles/tests/*.yaml): twelve contacts chosen for what they exercise, their
// inputs and every output row (forces, torques, springs, energies, the sliding flag) of the
// six full-law variants the models run, stored as hexadecimal floats (exact). The inputs are
// read from the file, so the check does not depend on the random numbers of a standard
// library. A change of the law's arithmetic shows as the rows that moved and by how many ulps;
// a change meant to move them rewrites the file:
//   SJ_WRITE_GOLDEN=1 bin/unit-tests --gtest_filter='DemLaw.Golden*'
namespace {

const char* const kGoldenPath = "tests/data/dem_law_golden.txt";
constexpr size_t kGoldenContacts = 12;

// The contacts: 0-5 ordinary (overlap up to 1e-3, velocities ~1e-4, a spring of ~1e-5 in the
// tangent plane of a normal turned by ~1e-4), 6 turned by a large angle (0.2), 7 a spring far
// beyond mu F_n / kt (slides), 8 head-on (the spring along the normal: dropped), 9 no spring
// and a tangential velocity whose dashpot alone exceeds mu F_n (LAMMPS: slides without force),
// 10 separating fast (the normal dashpot pulls: clipped to 0), 11 unequal radii.
BlockIn golden_contacts() {
  BlockIn in = random_block(11, kGoldenContacts);
  for (size_t b : {7u}) {
    in.sx[b] *= 500, in.sy[b] *= 500, in.sz[b] *= 500;
  }
  auto normal = [&](size_t b, double& nx, double& ny, double& nz) {
    const double r = std::sqrt(in.dx[b] * in.dx[b] + in.dy[b] * in.dy[b] + in.dz[b] * in.dz[b]);
    nx = in.dx[b] / r, ny = in.dy[b] / r, nz = in.dz[b] / r;
  };
  double nx, ny, nz;
  normal(6, nx, ny, nz);
  {  // spring of 6 in the plane of a normal turned by 0.2
    const double mx = nx + 0.2, my = ny - 0.1, mz = nz;
    double sx = 1e-5, sy = 2e-5, sz = -1e-5;
    const double mm = mx * mx + my * my + mz * mz, sm = (sx * mx + sy * my + sz * mz) / mm;
    in.sx[6] = sx - sm * mx, in.sy[6] = sy - sm * my, in.sz[6] = sz - sm * mz;
  }
  normal(8, nx, ny, nz);
  in.sx[8] = 1e-22 * nx, in.sy[8] = 1e-22 * ny, in.sz[8] = 1e-22 * nz;
  normal(9, nx, ny, nz);
  in.sx[9] = in.sy[9] = in.sz[9] = 0;
  {  // a tangential velocity of 0.1: ct |v_t| = 2e-3 > mu F_n ~ 5e-4
    double tx = -ny, ty = nx, tz = 0;
    const double t = std::sqrt(tx * tx + ty * ty);
    in.vx[9] = 0.1 * tx / t, in.vy[9] = 0.1 * ty / t, in.vz[9] = tz;
    in.ux[9] = in.vx[9], in.uy[9] = in.vy[9], in.uz[9] = 0;
  }
  normal(10, nx, ny, nz);
  in.vx[10] = -0.1 * nx, in.vy[10] = -0.1 * ny, in.vz[10] = -0.1 * nz;
  in.ri[11] = 0.6, in.rj[11] = 0.4;
  return in;
}

struct GoldenVariant {
  const char* name;
  void (*law)(const Law&, const BlockIn&, size_t, BlockOut&);
};
const GoldenVariant kGoldenVariants[] = {
    {"normal-only", contact_law<false, false, false, false, false>},
    {"tangential-dashpot", contact_law<true, false, false, false, false>},
    {"history-capped-reevaluated", contact_law<true, true, false, false, false>},
    {"history-lammps-reevaluated", contact_law<true, true, false, true, false>},
    {"history-capped-advanced", contact_law<true, true, true, false, false>},
    {"history-lammps-advanced", contact_law<true, true, true, true, false>},
};

std::string hex(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%a", x);
  return buf;
}

// ulps between two doubles of the same sign (a large number otherwise).
long long ulps(double a, double b) {
  long long ia, ib;
  std::memcpy(&ia, &a, 8), std::memcpy(&ib, &b, 8);
  if ((ia < 0) != (ib < 0)) return a == b ? 0 : LLONG_MAX;
  return ia > ib ? ia - ib : ib - ia;
}

}  // namespace

TEST(DemLaw, GoldenFileOfForcesTorquesAndSprings) {
  if (std::getenv("SJ_WRITE_GOLDEN")) {
    const BlockIn in = golden_contacts();
    std::ofstream f(kGoldenPath);
    f << "# The DEM contact law on 12 contacts (tests/unit/test_dem_law.cpp, DemLaw.Golden*): the law's\n"
         "# constants, the inputs (one BlockIn row a line) and every output row of six variants,\n"
         "# hexadecimal floats. Rewritten only by SJ_WRITE_GOLDEN=1, when the law is meant to change.\n";
    f << "law " << hex(kLaw.kn) << " " << hex(kLaw.kt) << " " << hex(kLaw.mu) << " " << hex(kLaw.h) << " "
      << hex(kLaw.cn) << " " << hex(kLaw.ct) << " " << kLaw.clip << "\n";
    for (size_t r = 0; r < std::size(kInRows); ++r) {
      f << "in " << r;
      for (size_t b = 0; b < kGoldenContacts; ++b) f << " " << hex((in.*kInRows[r])[b]);
      f << "\n";
    }
    for (const GoldenVariant& v : kGoldenVariants) {
      BlockOut out{};
      v.law(kLaw, in, kGoldenContacts, out);
      for (size_t r = 0; r < std::size(kOutRows); ++r) {
        f << "out " << v.name << " " << r;
        for (size_t b = 0; b < kGoldenContacts; ++b) f << " " << hex((out.*kOutRows[r])[b]);
        f << "\n";
      }
    }
    ASSERT_TRUE(f.good()) << kGoldenPath;
    GTEST_SKIP() << "wrote " << kGoldenPath;
  }
  std::ifstream f(kGoldenPath);
  ASSERT_TRUE(f.good()) << "cannot read " << kGoldenPath << " (run the unit tests from the repository root)";
  Law law{};
  BlockIn in{};
  std::map<std::string, std::vector<std::vector<double>>> expected;
  std::string line;
  size_t in_rows = 0;
  while (std::getline(f, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream s(line);
    std::string kind, word;
    s >> kind;
    auto read = [&](size_t count) {
      std::vector<double> v;
      for (size_t k = 0; k < count && s >> word; ++k) v.push_back(std::strtod(word.c_str(), nullptr));
      return v;
    };
    if (kind == "law") {
      const std::vector<double> c = read(6);
      int clip = 0;
      s >> clip;
      ASSERT_EQ(c.size(), 6u);
      law = Law{c[0], c[1], c[2], c[3], c[4], c[5], clip != 0};
    } else if (kind == "in") {
      size_t r = 0;
      s >> r;
      const std::vector<double> v = read(kGoldenContacts);
      ASSERT_LT(r, std::size(kInRows));
      ASSERT_EQ(v.size(), kGoldenContacts) << line;
      for (size_t b = 0; b < kGoldenContacts; ++b) (in.*kInRows[r])[b] = v[b];
      ++in_rows;
    } else if (kind == "out") {
      std::string name;
      size_t r = 0;
      s >> name >> r;
      auto& rows = expected[name];
      rows.resize(std::size(kOutRows));
      ASSERT_LT(r, rows.size());
      rows[r] = read(kGoldenContacts);
      ASSERT_EQ(rows[r].size(), kGoldenContacts) << line;
    }
  }
  ASSERT_EQ(in_rows, std::size(kInRows));
  // The file has the cases it promises: one contact slides (capped), the head-on spring is
  // dropped, the separating contact is clipped.
  size_t checked = 0;
  for (const GoldenVariant& v : kGoldenVariants) {
    ASSERT_TRUE(expected.count(v.name)) << v.name << " missing from " << kGoldenPath;
    BlockOut out{};
    v.law(law, in, kGoldenContacts, out);
    for (size_t r = 0; r < std::size(kOutRows); ++r)
      for (size_t b = 0; b < kGoldenContacts; ++b) {
        const double got = (out.*kOutRows[r])[b], want = expected[v.name][r][b];
        EXPECT_TRUE(same_bits(got, want)) << v.name << ", output row " << r << ", contact " << b << ": " << hex(got)
                                          << " against " << hex(want) << " (" << ulps(got, want) << " ulps)";
        ++checked;
      }
  }
  EXPECT_EQ(checked, std::size(kGoldenVariants) * std::size(kOutRows) * kGoldenContacts);
  const auto& capped = expected["history-capped-advanced"];
  const size_t sliding_row = std::size(kOutRows) - 1, fn_row = std::size(kOutRows) - 5;
  EXPECT_EQ(capped[sliding_row][7], 1.0) << "contact 7 should slide";
  EXPECT_EQ(capped[sliding_row][0], 0.0) << "contact 0 should stick";
  EXPECT_EQ(capped[fn_row][10], 0.0) << "contact 10 should be clipped";
  const auto& lammps = expected["history-lammps-reevaluated"];  // (advanced, the step gives it a spring)
  EXPECT_EQ(lammps[sliding_row][9], 1.0) << "contact 9 should slide on its dashpot";
  for (size_t r = fn_row + 1; r <= fn_row + 3; ++r) EXPECT_EQ(lammps[r][9], 0.0) << "contact 9: no tangential force";
  EXPECT_GT(capped[fn_row - 1][8], 0.0) << "contact 8: the head-on spring's energy is booked as lost";
}
