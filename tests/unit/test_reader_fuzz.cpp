// Fuzz of the particle readers in one process (issue 12): single-bit flips and truncations of
// a valid H5MD file and of a valid extended XYZ file, read through read_particles (the format
// dispatch included). Each case is either read or refused with DataError (exit 65 in a tool);
// nothing else may escape (an internal error, bad_alloc: exit 70), and a crash or hang fails
// the whole binary. An H5MD case that is read must give exactly the original data: every
// array is checksummed (Fletcher32), so a flip that is accepted may only have hit padding,
// metadata or provenance, never a number a tool computes with.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <optional>

#include "errors.hpp"
#include "extxyz.hpp"
#include "h5md.hpp"
#include "particle_io.hpp"
#include "random.hpp"

using namespace sj;

namespace {

// 64 unit spheres on a jittered simple cubic lattice (no overlaps) in a sheared box, with
// velocities, a per-particle scalar, contacts, a series and provenance: every part a tool reads.
ParticleData state() {
  ParticleData d;
  d.source = "fuzz";
  Rng rng(12, "fuzz");
  Frame f;
  f.box = Box(6.4, 6.4, 6.4);
  f.box.set_shear_strain(0.2);
  for (int i = 0; i < 64; ++i) {
    const Vec3 cell((i % 4 + 0.5) / 4, (i / 4 % 4 + 0.5) / 4, (i / 16 + 0.5) / 4);
    const Vec3 jitter(rng.uniform() - 0.5, rng.uniform() - 0.5, rng.uniform() - 0.5);
    f.position.push_back(f.box.cartesian(cell) + 0.1 * jitter);
    f.velocity.push_back(Vec3(rng.normal(), rng.normal(), rng.normal()));
    d.diameter.push_back(1.0 + 0.01 * (i % 3));
  }
  f.scalars["z"] = std::vector<double>(64, 6.0);
  f.step = 40;
  f.time = 0.2;
  d.frames.push_back(f);
  d.contacts.pairs = {{0, 1}, {1, 2}, {5, 21}};
  d.contacts.data["gap"] = {1e-3, 2e-3, 5e-4};
  Series s;
  for (int k = 0; k < 5; ++k) s.push(k, 0.05 * k, 0.1 * k * k);
  d.observables["shear_stress_before"] = s;
  d.provenance = json::array({json{{"tool", "gen-hs"}, {"result", {{"work", {{"n", 64}}}}}}});
  return d;
}

// Everything a tool computes with (not provenance, source or notes).
bool same_data(const ParticleData& a, const ParticleData& b) {
  if (a.diameter != b.diameter || a.frames.size() != b.frames.size()) return false;
  for (size_t k = 0; k < a.frames.size(); ++k) {
    const Frame &x = a.frames[k], &y = b.frames[k];
    if (x.position != y.position || x.velocity != y.velocity || x.scalars != y.scalars || x.step != y.step ||
        x.time != y.time || x.box.edges() != y.box.edges() || x.box.shear_strain() != y.box.shear_strain())
      return false;
  }
  if (a.contacts.pairs != b.contacts.pairs || a.contacts.data != b.contacts.data) return false;
  if (a.observables.size() != b.observables.size()) return false;
  for (const auto& [name, s] : a.observables) {
    auto it = b.observables.find(name);
    if (it == b.observables.end() || it->second.value != s.value || it->second.step != s.step ||
        it->second.time != s.time)
      return false;
  }
  return true;
}

struct Tally {
  int read = 0, refused = 0;
};

// Reads `bytes` through a file (read_particles, as every tool does). Returns the data when
// read; counts a refusal; fails the test on anything but DataError.
std::optional<ParticleData> read_case(const std::string& bytes, const std::string& path, const std::string& label,
                                      Tally& tally) {
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), (std::streamsize)bytes.size());
  }
  try {
    ParticleData d = read_particles(path);
    ++tally.read;
    return d;
  } catch (const DataError& e) {
    ++tally.refused;
    EXPECT_EQ(e.where(), path) << label;
  } catch (const std::exception& e) {
    ADD_FAILURE() << label << ": not a DataError: " << e.what();
  }
  return std::nullopt;
}

struct Fuzz {
  int flips, cuts;
};

Tally fuzz(const std::string& valid, const std::string& ext, Fuzz n, uint64_t seed, const ParticleData* exact) {
  const std::string path = ::testing::TempDir() + "fuzz-" + std::to_string(::getpid()) + "." + ext;
  Rng rng(seed, "reader fuzz " + ext);
  Tally tally;
  for (int k = 0; k < n.flips; ++k) {
    std::string b = valid;
    const size_t pos = (size_t)(rng.uniform() * (double)b.size());
    const int bit = (int)(rng.uniform() * 8);
    b[pos] = (char)(b[pos] ^ (1 << bit));
    const std::string label = ext + " flip of bit " + std::to_string(bit) + " at byte " + std::to_string(pos);
    const auto d = read_case(b, path, label, tally);
    if (d && exact) {
      EXPECT_TRUE(same_data(*d, *exact)) << label << ": read without error, but the data changed";
    }
  }
  for (int k = 0; k < n.cuts; ++k) {
    const size_t keep = 1 + (size_t)(rng.uniform() * (double)(valid.size() - 1));
    const auto d = read_case(valid.substr(0, keep), path, ext + " cut to " + std::to_string(keep) + " bytes", tally);
    if (d && exact) {
      EXPECT_TRUE(same_data(*d, *exact)) << "cut to " << keep << " bytes: read, but the data changed";
    }
  }
  std::remove(path.c_str());
  return tally;
}

}  // namespace

TEST(ReaderFuzz, FlippedOrCutH5mdIsRefusedOrReadUnchanged) {
  const ParticleData d = state();
  const auto image = h5md_image(d);
  const std::string valid(image.begin(), image.end());
  const ParticleData back = h5md_parse(image, "valid");
  ASSERT_TRUE(same_data(back, d));
  const Tally t = fuzz(valid, "h5", {400, 100}, 12, &back);
  EXPECT_EQ(t.read + t.refused, 500);
  // Most of the file is checksummed data and headers: most flips are found.
  EXPECT_GT(t.refused, 250) << t.read << " read";
}

TEST(ReaderFuzz, FlippedOrCutExtendedXyzIsReadOrRefused) {
  const std::string valid = extxyz_text(state());
  const Tally t = fuzz(valid, "xyz", {300, 100}, 12, nullptr);
  EXPECT_EQ(t.read + t.refused, 400);
  EXPECT_GT(t.refused, 50) << t.read << " read";  // cuts mid-file and flips in the header
}
