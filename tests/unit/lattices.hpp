// Test fixtures shared by the structure-analysis tests (test_rdf, test_contacts_fabric,
// test_percolation): crystals and dimers with nearest-neighbour distance sigma = 1, the
// icosahedron, and reference values read from the shared reference README.
#pragma once
#include "box.hpp"
#include "vec.hpp"

#include <cmath>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace sj::fixtures {

// Reference values live in the shared reference README, not in code: read them there.
inline double reference_value(const std::string& pattern) {
  std::ifstream in("/work/shared/reference/README.md");
  std::stringstream text;
  text << in.rdbuf();
  std::smatch m;
  const std::string s = text.str();
  if (!std::regex_search(s, m, std::regex(pattern))) return NAN;
  return std::stod(m[1]);
}

struct Lattice {
  Box box;
  Positions pos;
  std::vector<double> diameter;
};

// Crystal from a cubic/orthorhombic cell (cell lengths, basis in fractions), repeated.
inline Lattice crystal(const Vec3& cell, const std::vector<Vec3>& basis, int nx, int ny, int nz) {
  Lattice l;
  l.box = Box(cell[0] * nx, cell[1] * ny, cell[2] * nz);
  for (int x = 0; x < nx; ++x)
    for (int y = 0; y < ny; ++y)
      for (int z = 0; z < nz; ++z)
        for (const Vec3& b : basis) l.pos.push_back(Vec3((x + b[0]) * cell[0], (y + b[1]) * cell[1], (z + b[2]) * cell[2]));
  l.diameter.assign(l.pos.size(), 1.0);
  return l;
}
// All with nearest-neighbour distance 1 = sigma.
inline Lattice fcc(int n) {
  const double a = std::sqrt(2.0);
  return crystal({a, a, a}, {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}}, n, n, n);
}
inline Lattice hcp(int nx, int ny, int nz) {
  const double c = std::sqrt(8.0 / 3.0), s3 = std::sqrt(3.0);
  return crystal({1, s3, c}, {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 1.0 / 6, 0.5}, {0, 2.0 / 3, 0.5}}, nx, ny, nz);
}
inline Lattice bcc(int n) {
  const double a = 2 / std::sqrt(3.0);
  return crystal({a, a, a}, {{0, 0, 0}, {0.5, 0.5, 0.5}}, n, n, n);
}
inline Lattice sc(int n) { return crystal({1, 1, 1}, {{0, 0, 0}}, n, n, n); }

// Isolated dimers on a coarse cubic grid (spacing 2.5 sigma), dimer k along dirs[k] with
// centre-to-centre distance 1 + gaps[k] <= 1.1: spheres of different dimers stay more
// than 1.4 sigma apart. (Kept dense: cell lists cost memory per cell, not per sphere.)
inline Lattice dimers(const std::vector<Vec3>& dirs, const std::vector<double>& gaps, double tilt_xz = 0) {
  const int m = (int)dirs.size();
  const int side = (int)std::ceil(std::cbrt((double)m) - 1e-9);
  const double spacing = 2.5;
  Lattice l;
  const double len = side * spacing;
  l.box = Box(len, len, len, 0, tilt_xz, 0);
  for (int k = 0; k < m; ++k) {
    const int x = k % side, y = (k / side) % side, z = k / (side * side);
    const Vec3 c = l.box.cartesian(Vec3((x + 0.5) / side, (y + 0.5) / side, (z + 0.5) / side));
    const Vec3 half = 0.5 * (1 + gaps[(size_t)k]) * dirs[(size_t)k].normalized();
    l.pos.push_back(c - half), l.pos.push_back(c + half);
  }
  l.diameter.assign(l.pos.size(), 1.0);
  return l;
}

// The 12 vertices of an icosahedron: a spherical 5-design, so sum u u^T = 4 I exactly.
inline std::vector<Vec3> icosahedron() {
  const double g = (1 + std::sqrt(5.0)) / 2;
  std::vector<Vec3> v;
  for (double s1 : {-1.0, 1.0})
    for (double s2 : {-1.0, 1.0}) {
      v.push_back(Vec3(0, s1, s2 * g).normalized());
      v.push_back(Vec3(s1, s2 * g, 0).normalized());
      v.push_back(Vec3(s2 * g, 0, s1).normalized());
    }
  return v;
}

}  // namespace sj::fixtures
