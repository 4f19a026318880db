// Particle files: H5MD and extended XYZ round trips are exact, bytes are reproducible,
// strain survives box flips, and damaged input is refused with a DataError.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>

#include "errors.hpp"
#include "extxyz.hpp"
#include "h5md.hpp"
#include "lammps_io.hpp"
#include "particle_io.hpp"
#include "particles.hpp"
#include "random.hpp"

using namespace sj;

namespace {
ParticleData sample(int n = 50, int frames = 2) {
  ParticleData d;
  d.source = "test";
  Rng rng(7, "io");
  d.diameter.assign(n, 1.0);
  d.diameter[3] = 1.4;
  for (int f = 0; f < frames; ++f) {
    Frame fr;
    fr.box = Box(6, 6, 6);
    fr.box.set_shear_strain(0.3 + 0.5 * f);  // frame 1 is past a flip
    fr.step = 10 * f;
    fr.time = 0.5 * f;
    for (int i = 0; i < n; ++i) {
      fr.position.push_back(fr.box.cartesian(Vec3(rng.uniform(), rng.uniform(), rng.uniform())));
      fr.velocity.push_back(Vec3(rng.normal(), rng.normal(), rng.normal()));
    }
    fr.scalars["z"] = std::vector<double>(n, 4.0 + f);
    d.frames.push_back(fr);
  }
  d.contacts.pairs = {{0, 1}, {2, 5}};
  d.contacts.data["force"] = {0.25, 1e-12};
  Series s;
  s.push(0, 0, 1.5), s.push(1, 0.1, -2.5);
  d.observables["shear_stress"] = s;
  d.provenance = json::array({json{{"tool", "test"}, {"seed", 5}}});
  return d;
}

void expect_equal(const ParticleData& a, const ParticleData& b) {
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(a.frames.size(), b.frames.size());
  EXPECT_EQ(a.diameter, b.diameter);
  for (size_t f = 0; f < a.frames.size(); ++f) {
    const Frame &x = a.frames[f], &y = b.frames[f];
    EXPECT_EQ(x.step, y.step);
    EXPECT_EQ(x.time, y.time);
    EXPECT_EQ(x.box.shear_strain(), y.box.shear_strain());
    EXPECT_EQ(x.box.edges(), y.box.edges());
    for (size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(x.position[i], y.position[i]);  // bit-exact
      EXPECT_EQ(x.velocity[i], y.velocity[i]);
    }
    EXPECT_EQ(x.scalars, y.scalars);
  }
}
}  // namespace

TEST(H5md, RoundTripIsExact) {
  const ParticleData d = sample();
  const ParticleData back = h5md_parse(h5md_image(d), "mem");
  expect_equal(d, back);
  EXPECT_EQ(back.contacts.pairs, d.contacts.pairs);
  EXPECT_EQ(back.contacts.data, d.contacts.data);
  EXPECT_EQ(back.observables.at("shear_stress").value, d.observables.at("shear_stress").value);
  EXPECT_EQ(back.provenance, d.provenance);
}

TEST(H5md, BytesAreReproducible) { EXPECT_EQ(h5md_image(sample()), h5md_image(sample())); }

TEST(H5md, TruncatedOrForeignBytesAreDataErrors) {
  auto img = h5md_image(sample());
  for (size_t cut : {img.size() / 2, (size_t)600, (size_t)64}) {
    std::vector<unsigned char> part(img.begin(), img.begin() + (long)cut);
    EXPECT_THROW(h5md_parse(part, "cut"), DataError) << cut;
  }
}

TEST(H5md, AngularVelocityIsOneElementAndReadsBackAsThreeScalars) {
  ParticleData d = sample();
  for (Frame& f : d.frames)
    for (const char* c : {"angular_velocity_x", "angular_velocity_y", "angular_velocity_z"})
      f.scalars[c] = std::vector<double>(d.size(), c[17] - 'x' + 0.25 + (double)f.step);
  expect_equal(d, h5md_parse(h5md_image(d), "mem"));
}

TEST(H5md, FlippedDataByteIsAChecksumError) {
  // Positions are the only values of this size in the file: find a run of their bytes.
  ParticleData d = sample(50, 1);
  const auto img = h5md_image(d);
  const double x = d.frames[0].position[20][1];
  unsigned char pattern[8];
  std::memcpy(pattern, &x, 8);
  auto at = std::search(img.begin(), img.end(), pattern, pattern + 8);
  ASSERT_NE(at, img.end());
  auto bad = img;
  bad[(size_t)(at - img.begin()) + 3] ^= 0x01;  // a change in the 6th significant digit or so
  try {
    h5md_parse(bad, "flip.h5");
    FAIL() << "a flipped position byte was read without error";
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("Fletcher32"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("position"), std::string::npos) << e.what();
  }
}

TEST(H5md, CompletenessOfTheStateIsExposed) {
  ParticleData d = sample();
  EXPECT_EQ(state_status(d).completeness, Completeness::not_recorded);
  d.provenance.push_back(
      json{{"tool", "aqs-shear"}, {"result", {{"state", {{"complete", false}, {"stopped", "checkpoint"}}}}}});
  d.provenance.push_back(json{{"tool", "sj-convert"}, {"result", {{"work", {{"n", 50}}}}}});
  const StateStatus st = state_status(h5md_parse(h5md_image(d), "mem"));
  EXPECT_EQ(st.completeness, Completeness::incomplete);
  EXPECT_FALSE(st.complete());
  EXPECT_EQ(st.tool, "aqs-shear");
  EXPECT_EQ(st.stopped, "checkpoint");
  d.provenance.push_back(json{{"tool", "aqs-shear"}, {"result", {{"state", {{"complete", true}}}}}});
  EXPECT_EQ(state_status(d).completeness, Completeness::complete);
}

TEST(Lammps, DataFileRoundTripIsExactAndKeepsTheStrain) {
  ParticleData d = sample(50, 1);  // strain 0.3: triclinic
  for (Vec3& r : d.frames[0].position) r = d.frames[0].box.wrap(r);
  std::vector<std::string> notes;
  const std::string text = lammps_data_text(d);
  ASSERT_TRUE(looks_like_lammps_data(text));
  const ParticleData back = lammps_data_parse(text, "mem.data", notes);
  EXPECT_TRUE(notes.empty());
  EXPECT_EQ(back.diameter, d.diameter);
  EXPECT_EQ(back.last().box.edges(), d.last().box.edges());
  EXPECT_EQ(back.last().box.shear_strain(), 0.3);
  for (size_t i = 0; i < d.size(); ++i) {
    EXPECT_EQ(back.last().position[i], d.last().position[i]);
    EXPECT_EQ(back.last().velocity[i], d.last().velocity[i]);
  }
}

TEST(Lammps, TriclinicDumpBoundsGiveTheCell) {
  // LAMMPS writes the bounding box: xlo_bound = xlo + min(0, xy, xz, xy + xz), etc.
  const double xlo = 0.5, lx = 5, ly = 4, lz = 3, xy = -1, xz = 1.5, yz = 0.75;
  const double bxlo = xlo + std::min({0.0, xy, xz, xy + xz}), bxhi = xlo + lx + std::max({0.0, xy, xz, xy + xz});
  char text[1024];
  std::snprintf(text, sizeof text,
                "ITEM: TIMESTEP\n7\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS xy xz yz pp pp pp\n"
                "%.17g %.17g %.17g\n%.17g %.17g %.17g\n0 %.17g %.17g\nITEM: ATOMS id xs ys zs diameter\n"
                "2 0.5 0.5 0.5 1.2\n1 0 0 0 1\n",
                bxlo, bxhi, xy, 0.0 + std::min(0.0, yz), ly + std::max(0.0, yz), xz, lz, yz);
  std::vector<std::string> notes;
  ASSERT_TRUE(looks_like_lammps_dump(text));
  const ParticleData d = lammps_dump_parse(text, "mem.dump", notes);
  const Box& b = d.last().box;
  EXPECT_DOUBLE_EQ(b.lx(), lx);
  EXPECT_DOUBLE_EQ(b.ly(), ly);
  EXPECT_DOUBLE_EQ(b.lz(), lz);
  EXPECT_EQ(b.xy(), xy);
  EXPECT_EQ(b.xz(), xz);
  EXPECT_EQ(b.yz(), yz);
  EXPECT_EQ(d.last().step, 7);
  EXPECT_EQ(d.diameter, (std::vector<double>{1, 1.2}));  // sorted by id
  // scaled (0.5, 0.5, 0.5) is the cell's centre: H (1/2, 1/2, 1/2) from our origin
  EXPECT_NEAR((d.last().position[1] - b.cartesian(Vec3(0.5, 0.5, 0.5))).norm(), 0, 1e-12);
  EXPECT_TRUE(notes.empty());
}

TEST(Extxyz, RoundTripIsExact) {
  ParticleData d = sample();
  const ParticleData back = extxyz_parse(extxyz_text(d), "mem");
  expect_equal(d, back);
}

TEST(Extxyz, GeneralLatticeIsRotatedToRestrictedForm) {
  // A cubic box of side 2 rotated by 30 degrees about z, one sphere at its centre and
  // one at a corner: distances must survive the rotation.
  const double c = std::cos(M_PI / 6), s = std::sin(M_PI / 6);
  std::string text = "2\nLattice=\"" + std::to_string(2 * c) + " " + std::to_string(2 * s) + " 0 " +
                     std::to_string(-2 * s) + " " + std::to_string(2 * c) +
                     " 0 0 0 2\" Properties=species:S:1:pos:R:3\n" + "X 0 0 0\nX " + std::to_string(c - s) + " " +
                     std::to_string(s + c) + " 1\n";
  const ParticleData d = extxyz_parse(text, "rot");
  const Box& b = d.last().box;
  EXPECT_NEAR(b.lx(), 2, 1e-5);
  EXPECT_NEAR(b.xy(), 0, 1e-5);
  EXPECT_NEAR((d.last().position[1] - d.last().position[0]).norm(), std::sqrt(3.0), 1e-5);
}

TEST(Extxyz, BadInputIsRefused) {
  const std::string lat = "Lattice=\"3 0 0 0 3 0 0 0 3\" Properties=species:S:1:pos:R:3\n";
  EXPECT_THROW(extxyz_parse("3\n" + lat + "X 0 0 0\nX 1 1 1\n", "t"), DataError);              // truncated
  EXPECT_THROW(extxyz_parse("1\n" + lat + "X nan 0 0\n", "t"), DataError);                     // NaN
  EXPECT_THROW(extxyz_parse("1\n" + lat + "X inf 0 0\n", "t"), DataError);                     // infinite
  EXPECT_THROW(extxyz_parse("-2\n" + lat, "t"), DataError);                                    // negative count
  EXPECT_THROW(extxyz_parse("1\nProperties=species:S:1:pos:R:3\nX 0 0 0\n", "t"), DataError);  // no box
  EXPECT_THROW(extxyz_parse("1\n" + lat + "X 0 zero 0\n", "t"), DataError);
}

TEST(Extxyz, ACountTheFileCannotHoldIsRefusedBeforeAnyAllocation) {
  const std::string lat = "Lattice=\"4 0 0 0 4 0 0 0 4\" Properties=species:S:1:pos:R:3\n";
  try {
    extxyz_parse("1000000000\n" + lat + "X 0 0 0\n", "big.xyz");  // was bad_alloc: exit 70
    FAIL() << "a count of 1e9 in a 3-line file was accepted";
  } catch (const DataError& e) {
    EXPECT_EQ(e.where(), "big.xyz");
    EXPECT_STREQ(e.what(),
                 "line 1: the particle count 1000000000 cannot be right (a wrong count, or the file is "
                 "truncated): 1000000000 lines of 4 columns "
                 "need at least 7999999999 bytes, and the file has 8 left");
  }
  // The smallest lines that can hold the count (the last without its newline) are enough.
  EXPECT_EQ(extxyz_parse("2\n" + lat + "X 0 0 0\nX 2 2 2", "t").size(), 2u);
}

TEST(Extxyz, AFrameWithOtherDiametersOrCountIsRefused) {
  const std::string lat = "Lattice=\"4 0 0 0 4 0 0 0 4\" Properties=species:S:1:pos:R:3:radius:R:1\n";
  const std::string first = "2\n" + lat + "X 0 0 0 0.5\nX 2 2 2 0.5\n";
  EXPECT_EQ(extxyz_parse(first + first, "t").frames.size(), 2u);
  try {
    extxyz_parse(first + "2\n" + lat + "X 0 0 0 0.5\nX 2 2 2 0.6\n", "two.xyz");
    FAIL() << "a second frame with other radii was read with the first frame's";
  } catch (const DataError& e) {
    EXPECT_EQ(e.where(), "two.xyz");
    EXPECT_STREQ(e.what(), "frame 1 (line 5) has other diameters than frame 0: one set of diameters per file");
  }
  try {
    extxyz_parse(first + "1\n" + lat + "X 0 0 0 0.5\n", "two.xyz");
    FAIL() << "a second frame with another particle count was accepted";
  } catch (const DataError& e) {
    EXPECT_STREQ(e.what(), "frame 1 (line 5) has 1 particles, frame 0 has 2: one set of particles per file");
  }
}

TEST(Validate, ImpossibleGeometryIsRefusedByTheSharedCheck) {
  ParticleData d = sample(50, 1);
  EXPECT_NO_THROW(validate(d, "f"));
  // A box thinner than a sphere diameter (issue 12: fabric reported Z = 52 there).
  ParticleData thin = d;
  thin.frames[0].box = Box(6, 6, 1.3);
  try {
    validate(thin, "f");
    FAIL() << "a box 1.3 wide accepted for a sphere of diameter 1.4";
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("not wider than the largest sphere diameter 1.4"), std::string::npos)
        << e.what();
    EXPECT_EQ(e.where(), "f");
  }
  // A coordinate of 1e17 cannot be placed in a box of 6: refused, not relocated.
  ParticleData far = d;
  far.frames[0].position[2][0] = 1e17;
  EXPECT_THROW(validate(far, "f"), DataError);
  // Unwrapped coordinates 128 box lengths out are fine.
  ParticleData unwrapped = d;
  unwrapped.frames[0].position[2][0] += 128 * 6;
  EXPECT_NO_THROW(validate(unwrapped, "f"));
}

TEST(Validate, UnfinishedStatesAreNamed) {
  ParticleData d = sample(50, 1);
  EXPECT_EQ(incomplete_state(d), "");
  d.provenance.push_back(json{
      {"tool", "aqs-shear"},
      {"result", {{"state", {{"complete", false}, {"stopped", "signal"}, {"steps_done", 10}, {"steps_total", 40}}}}}});
  EXPECT_EQ(incomplete_state(d), "an unfinished aqs-shear state (marked incomplete; stopped: signal; step 10 of 40)");
  d.provenance.back()["result"]["state"]["complete"] = true;
  EXPECT_EQ(incomplete_state(d), "");
}
