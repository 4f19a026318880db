// Neighbour search in periodic boxes of any tilt: cell lists and Verlet lists.
//
// Cells are parallelepipeds in fractional coordinates, n_k = floor(w_k / rc) along each
// axis, where w_k is the perpendicular width of the box. Two points whose cells are not
// adjacent along axis k are then at least one cell width apart along the normal of that
// axis, so the 27 adjacent cells hold every neighbour within rc at any tilt. Small boxes
// (w_k < rc, a few spheres) widen the search to ceil(rc / cell width) cells, so every
// periodic image within rc is found, self-images included.
//
// A pair is reported with its integer image shift n: d = r_j - r_i + H n. Positions need
// not be wrapped; shifts stay valid while the particles move continuously, which is
// what makes Verlet lists work under affine shear.
#pragma once
#include <cmath>
#include <cstdint>
#include <vector>

#include "box.hpp"
#include "vec.hpp"

namespace sj {

struct PairImage {
  int i, j;    // i <= j (i == j only for a sphere and its own periodic image)
  Int3 shift;  // image of j: d = r_j - r_i + box.image(shift)
};

// The grid's cells are laid out by assign(), which knows N: at most
// max(kMinCells, kCellsPerParticle N) cells, so memory is O(N) for any box and cutoff.
constexpr long kMinCells = 4096;
constexpr double kCellsPerParticle = 8;

class CellGrid {
 public:
  CellGrid(const Box& box, double rc);
  // Bin every particle (copies wrapped positions; call again after the box changes). Lays
  // the cells out when N differs from the last call's.
  void assign(const Positions& pos);
  // Re-bin particle i after it moved to r (MC moves).
  void update(int i, const Vec3& r);
  // Add one more particle at r (random sequential insertion); returns its index.
  int add(const Vec3& r);

  // f(j, d, r2) for every particle image within rc of point r, d = image of j - r.
  // `skip` (a particle index or -1) is left out, with all its images.
  template <class F>
  void for_each_near(const Vec3& r, int skip, F&& f) const;
  // f(i, j, shift, d, r2) for every pair image within rc, each once.
  template <class F>
  void for_each_pair(F&& f) const;

  double cutoff() const { return rc_; }
  const Box& box() const { return box_; }

 private:
  int cell_index(int cx, int cy, int cz) const { return (cz * n_[1] + cy) * n_[0] + cx; }
  void layout(size_t n);  // the cells and their stencils for n particles
  void locate(const Vec3& r, int c[3], Int3& wrap) const;

  // For each cell, the cells to search and the lattice shift of each (precomputed once:
  // the inner loop of an MC move is then additions only).
  // Kept compact (8 bytes): dilute boxes have many cells per particle.
  struct Stencil {
    int cell;
    int8_t sx, sy, sz;
  };
  std::vector<std::vector<Stencil>> stencil_;
  Box box_;
  double rc_, rc2_;
  int n_[3], range_[3];
  size_t laid_out_for_ = (size_t)-1;       // the N of the current layout
  std::vector<std::vector<int>> members_;  // particle indices per cell
  std::vector<int> cell_of_, slot_of_;     // cell of particle, index inside that cell
  std::vector<Int3> wrap_of_;              // r_i = wrapped_i + H wrap_i
  Positions wrapped_;
};

// All pair images within rc (i < j, plus self-images), found with a cell list.
std::vector<PairImage> neighbor_pairs(const Box& box, const Positions& pos, double rc);
// The same by brute force over every pair and every image that can be within rc.
// O(N^2): the reference for tests.
std::vector<PairImage> neighbor_pairs_brute(const Box& box, const Positions& pos, double rc);

// ---- template implementations ----

template <class F>
void CellGrid::for_each_near(const Vec3& r, int skip, F&& f) const {
  int c[3];
  Int3 w;
  locate(r, c, w);
  const Vec3 rw = r - box_.image(w);
  const int cell = cell_index(c[0], c[1], c[2]);
  for (const Stencil& s : stencil_[(size_t)cell]) {
    const Vec3 offset = box_.image(Int3(s.sx, s.sy, s.sz)) - rw;
    for (int j : members_[(size_t)s.cell]) {
      if (j == skip) continue;
      const Vec3 d = wrapped_[(size_t)j] + offset;
      const double r2 = d.squaredNorm();
      if (r2 < rc2_) f(j, d, r2);
    }
  }
}

template <class F>
void CellGrid::for_each_pair(F&& f) const {
  const int n = (int)wrapped_.size();
  for (int i = 0; i < n; ++i) {
    const int cell = cell_of_[i];
    const int c[3] = {cell % n_[0], (cell / n_[0]) % n_[1], cell / (n_[0] * n_[1])};
    for (int oz = -range_[2]; oz <= range_[2]; ++oz) {
      const int z = c[2] + oz, sz = (int)std::floor((double)z / n_[2]), cz = z - sz * n_[2];
      for (int oy = -range_[1]; oy <= range_[1]; ++oy) {
        const int y = c[1] + oy, sy = (int)std::floor((double)y / n_[1]), cy = y - sy * n_[1];
        for (int ox = -range_[0]; ox <= range_[0]; ++ox) {
          const int x = c[0] + ox, sx = (int)std::floor((double)x / n_[0]), cx = x - sx * n_[0];
          const Int3 s(sx, sy, sz);
          const Vec3 offset = box_.image(s) - wrapped_[i];
          for (int j : members_[cell_index(cx, cy, cz)]) {
            if (j < i) continue;
            // A sphere meets its own images in pairs +s and -s: keep one of them.
            if (j == i && !(s[2] > 0 || (s[2] == 0 && (s[1] > 0 || (s[1] == 0 && s[0] > 0))))) continue;
            const Vec3 d = wrapped_[j] + offset;
            const double r2 = d.squaredNorm();
            if (r2 < rc2_) f(i, j, Int3(s - wrap_of_[j] + wrap_of_[i]), d, r2);
          }
        }
      }
    }
  }
}

}  // namespace sj
