// GSD files (HOOMD-blue): the layout GSD's file layer 2.x specifies, a round trip that keeps the
// box, strain, diameters, steps, times and provenance exactly and positions to float32, every
// position inside HOOMD's box, stale log chunks ignored, and damaged files (bit flips, cuts)
// read or refused with a DataError, nothing else.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <tuple>

#include "errors.hpp"
#include "gsd.hpp"
#include "particle_io.hpp"
#include "random.hpp"

using namespace sj;

namespace {

using Bytes = std::vector<unsigned char>;

uint64_t le(const Bytes& b, size_t at, size_t n) {
  uint64_t v = 0;
  for (size_t k = 0; k < n; ++k) v |= (uint64_t)b[at + k] << (8 * k);
  return v;
}

// 50 spheres (two sizes, one not a float32) in a box sheared past a flip, unwrapped positions,
// velocities, three frames.
ParticleData sample() {
  ParticleData d;
  d.source = "test";
  Rng rng(29, "gsd");
  for (int i = 0; i < 50; ++i) d.diameter.push_back(i % 2 ? 1.0 : 1.4 + 1e-12);
  for (int f = 0; f < 3; ++f) {
    Frame fr;
    fr.box = Box(7, 7.5, 8);
    fr.box.set_shear_strain(0.3 + 0.4 * f);  // 0.7 and 1.1: past flips
    fr.step = 1000 * f + 3;
    fr.time = 0.1 * f + 1e-13;
    for (int i = 0; i < 50; ++i) {
      const Vec3 s(rng.uniform() * 1.5 - 0.25, rng.uniform(), rng.uniform());  // some outside the box
      fr.position.push_back(fr.box.cartesian(s));
      fr.velocity.push_back(Vec3(rng.normal(), rng.normal(), rng.normal()));
    }
    d.frames.push_back(fr);
  }
  d.provenance = json::array({json{{"tool", "gen-hs"}, {"result", {{"phi", 0.1 + 1e-17}}}}});
  return d;
}

// The index entries of an image: (frame, name) -> (location, N, M, type).
struct Entry {
  uint64_t frame, n, location;
  uint32_t m;
  uint16_t id;
  uint8_t type;
};
std::vector<Entry> index_of(const Bytes& b) {
  std::vector<Entry> out;
  const uint64_t at = le(b, 8, 8), count = le(b, 16, 8);
  for (uint64_t k = 0; k < count; ++k) {
    const size_t p = at + 32 * k;
    out.push_back({le(b, p, 8), le(b, p + 8, 8), le(b, p + 16, 8), (uint32_t)le(b, p + 24, 4),
                   (uint16_t)le(b, p + 28, 2), b[p + 30]});
  }
  return out;
}
std::vector<std::string> names_of(const Bytes& b) {
  std::vector<std::string> out;
  for (size_t p = le(b, 24, 8); b[p];) {
    out.emplace_back(reinterpret_cast<const char*>(&b[p]));
    p += out.back().size() + 1;
  }
  return out;
}
const Entry& chunk(const Bytes& b, uint64_t frame, const std::string& name) {
  static std::vector<Entry> entries;
  entries = index_of(b);
  const auto names = names_of(b);
  for (const Entry& e : entries)
    if (e.frame == frame && names[e.id] == name) return e;
  throw std::runtime_error("no chunk " + name);
}
float f32(const Bytes& b, size_t at) {
  const uint32_t u = (uint32_t)le(b, at, 4);
  float f;
  std::memcpy(&f, &u, 4);
  return f;
}

}  // namespace

TEST(Gsd, LayoutIsGsdFileLayer2WithTheHoomdSchema) {
  const Bytes b = gsd_image(sample());
  EXPECT_EQ(le(b, 0, 8), 0x65DF65DF65DF65DFull);
  EXPECT_EQ(le(b, 40, 4), (1u << 16) | 4);  // schema_version: hoomd 1.4
  EXPECT_EQ(le(b, 44, 4), 2u << 16);        // gsd_version 2.0
  EXPECT_EQ(std::string(reinterpret_cast<const char*>(&b[112])), "hoomd");
  EXPECT_EQ(std::string(reinterpret_cast<const char*>(&b[48])).rfind("shearjam ", 0), 0u);
  // The name list: whole 64-byte blocks at the end of the file, 0-terminated, an empty name last.
  const uint64_t names_at = le(b, 24, 8), blocks = le(b, 32, 8);
  EXPECT_EQ(names_at + 64 * blocks, b.size());
  EXPECT_EQ(b.back(), 0);
  // The index: every entry used (no spare), sorted by frame then name id, chunks inside the file.
  const auto index = index_of(b);
  EXPECT_EQ(le(b, 8, 8) + 32 * index.size(), names_at);
  for (size_t k = 1; k < index.size(); ++k)
    EXPECT_TRUE(std::tie(index[k - 1].frame, index[k - 1].id) < std::tie(index[k].frame, index[k].id));
  EXPECT_EQ(index.back().frame, 2u);
  const Entry& pos = chunk(b, 1, "particles/position");
  EXPECT_EQ(pos.n, 50u);
  EXPECT_EQ(pos.m, 3u);
  EXPECT_EQ(pos.type, 9);  // float32
  EXPECT_EQ(chunk(b, 0, "configuration/step").type, 4);
  EXPECT_EQ(le(b, chunk(b, 2, "configuration/step").location, 8), 2003u);
  EXPECT_EQ(chunk(b, 0, "particles/N").type, 3);
  EXPECT_EQ(chunk(b, 0, "particles/types").m, 2u);
  EXPECT_EQ(chunk(b, 0, "particles/image").type, 7);                  // int32: positions were outside the box
  EXPECT_THROW(chunk(b, 0, "particles/angmom"), std::runtime_error);  // not our angular velocity
  // HOOMD's box: tilt factors.
  const Entry& box = chunk(b, 2, "configuration/box");
  const Box& ours = sample().frames[2].box;
  EXPECT_FLOAT_EQ(f32(b, box.location), 7);
  EXPECT_FLOAT_EQ(f32(b, box.location + 16), (float)(ours.xz() / ours.lz()));
}

TEST(Gsd, RoundTripKeepsExactValuesAndPositionsToFloat32) {
  const ParticleData a = sample();
  std::vector<std::string> notes;
  const ParticleData b = gsd_parse(gsd_image(a), "t.gsd", notes);
  ASSERT_EQ(b.frames.size(), 3u);
  EXPECT_EQ(b.diameter, a.diameter);
  EXPECT_EQ(b.provenance, a.provenance);
  for (size_t k = 0; k < 3; ++k) {
    const Frame &x = a.frames[k], &y = b.frames[k];
    EXPECT_EQ(y.step, x.step);
    EXPECT_EQ(y.time, x.time);
    EXPECT_EQ(y.box.shear_strain(), x.box.shear_strain());
    EXPECT_EQ(y.box.edges(), x.box.edges());
    double worst = 0;
    for (size_t i = 0; i < 50; ++i) {
      worst = std::max(worst, x.box.minimum_image(y.position[i] - x.position[i]).norm());
      const Vec3 s = y.box.fractional(y.position[i]);
      EXPECT_TRUE(s.minCoeff() >= 0 && s.maxCoeff() < 1);  // wrapped into our box
      EXPECT_NEAR(y.velocity[i][0], x.velocity[i][0], 1e-6 * std::abs(x.velocity[i][0]) + 1e-12);
    }
    EXPECT_GT(worst, 0);  // float32 did round
    EXPECT_LT(worst, 1e-6 * x.box.lx());
  }
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_NE(notes[0].find("GSD float32"), std::string::npos);
}

// A position whose float32 rounds onto the upper face (or below the lower) is moved inside.
TEST(Gsd, EveryPositionInsideHoomdsBox) {
  ParticleData d;
  d.source = "edge";
  d.diameter = {1, 1, 1, 1};
  Frame f;
  f.box = Box(5, 5, 5);
  f.box.set_shear_strain(0.37);
  const double below = std::nextafter(1.0, 0.0);
  f.position = {f.box.cartesian(Vec3(below, below, below)), f.box.cartesian(Vec3(0.5 - 1e-12, 0.5, 0.5 + 1e-12)),
                f.box.cartesian(Vec3(0, 0.3, below)), f.box.cartesian(Vec3(0.75, 0.75, 0.2))};
  d.frames = {f};
  const Bytes b = gsd_image(d);
  const Entry& box = chunk(b, 0, "configuration/box");
  double h[6];
  for (int k = 0; k < 6; ++k) h[k] = f32(b, box.location + 4 * k);
  const Entry& pos = chunk(b, 0, "particles/position");
  for (size_t i = 0; i < 4; ++i) {
    const double x = f32(b, pos.location + 12 * i), y = f32(b, pos.location + 12 * i + 4),
                 z = f32(b, pos.location + 12 * i + 8);
    const double shift = (h[4] - h[3] * h[5]) * z + h[3] * y;  // HOOMD's schema, particles/position
    EXPECT_TRUE(-h[2] / 2 <= z && z < h[2] / 2) << i;
    EXPECT_TRUE(-h[1] / 2 + h[5] * z <= y && y < h[1] / 2 + h[5] * z) << i;
    EXPECT_TRUE(-h[0] / 2 + shift <= x && x < h[0] / 2 + shift) << i << " " << x;
  }
}

// A script that changed the HOOMD box but carried our log chunks over gets the box it wrote.
TEST(Gsd, StaleLogChunksAreNotUsed) {
  Bytes b = gsd_image(sample());
  const Entry& box = chunk(b, 1, "configuration/box");
  const float lx = 7.5f;  // was 7
  uint32_t u;
  std::memcpy(&u, &lx, 4);
  for (int k = 0; k < 4; ++k) b[box.location + k] = (unsigned char)(u >> (8 * k));
  std::vector<std::string> notes;
  const ParticleData d = gsd_parse(b, "stale.gsd", notes);
  EXPECT_EQ(d.frames[1].box.lx(), 7.5);
  EXPECT_EQ(d.frames[0].box.lx(), 7);  // other frames keep the exact box
  bool said = false;
  for (const auto& n : notes) said |= n.find("log/shearjam/box disagrees") != std::string::npos;
  EXPECT_TRUE(said);
}

TEST(Gsd, DamagedFilesAreReadOrRefusedWithDataError) {
  const Bytes good = gsd_image(sample());
  Rng rng(8, "gsd-fuzz");
  int read = 0, refused = 0;
  auto attempt = [&](const Bytes& bytes, const std::string& label) {
    std::vector<std::string> notes;
    try {
      gsd_parse(bytes, "fuzz.gsd", notes);
      ++read;
    } catch (const DataError& e) {
      EXPECT_EQ(e.where(), "fuzz.gsd") << label;
      ++refused;
    } catch (const std::exception& e) {
      ADD_FAILURE() << label << ": " << e.what();
    }
  };
  for (int k = 0; k < 400; ++k) {
    Bytes b = good;
    const size_t at = (size_t)(rng.uniform() * (double)b.size());
    b[at] ^= (unsigned char)(1u << (int)(rng.uniform() * 8));
    attempt(b, "flip at " + std::to_string(at));
  }
  for (int k = 0; k < 100; ++k) attempt(Bytes(good.begin(), good.begin() + (long)(rng.uniform() * good.size())), "cut");
  // Every cut is refused (the index and name list are at the end).
  EXPECT_GE(refused, 100);
  EXPECT_GT(read, 0);  // flips inside numbers are not seen: GSD has no checksums
}

TEST(Gsd, RecognisedByItsFirstBytes) {
  const Bytes b = gsd_image(sample());
  EXPECT_TRUE(looks_like_gsd(b));
  EXPECT_TRUE(begins_like_gsd(Bytes(b.begin(), b.begin() + 5)));
  EXPECT_FALSE(begins_like_gsd(b));  // a whole header: not "truncated"
  Bytes flipped = b;
  flipped[3] ^= 0x10;
  EXPECT_FALSE(looks_like_gsd(flipped));
}
