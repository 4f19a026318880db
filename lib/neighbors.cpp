#include "neighbors.hpp"

#include <algorithm>

#include "errors.hpp"

namespace sj {

CellGrid::CellGrid(const Box& box, double rc) : box_(box), rc_(rc), rc2_(rc * rc) {
  if (!(rc > 0) || !std::isfinite(rc)) throw InternalError("cell grid needs a positive cutoff");
  for (int k = 0; k < 3; ++k) n_[k] = 0, range_[k] = 0;  // laid out by assign, which knows N
}

void CellGrid::layout(size_t n) {
  const Vec3 w = box_.perpendicular_widths();
  // Cells at least rc wide, at most max(kMinCells, kCellsPerParticle N) of them: memory and
  // set-up O(N) for any box and cutoff (64 spheres in a box 400 wide with a cutoff of 1 would
  // otherwise have 6.4e7 cells, 12 GB of stencils). A capped grid has wider cells, so the
  // 27 adjacent cells still hold every neighbour; dense states (phi > 0.25, rc >= 1) never
  // reach the cap, and keep their cells and pair order.
  double ideal[3], total = 1;
  for (int k = 0; k < 3; ++k) {
    ideal[k] = std::min(1024.0, std::max(1.0, std::floor(w[k] / rc_)));
    total *= ideal[k];
  }
  const double cap = std::max((double)kMinCells, kCellsPerParticle * (double)n);
  const double shrink = total > cap ? std::cbrt(cap / total) : 1.0;
  long cells = 1;
  for (int k = 0; k < 3; ++k) {
    n_[k] = std::max(1, (int)std::floor(ideal[k] * shrink));
    const double cell_width = w[k] / n_[k];
    range_[k] = std::max(1, (int)std::ceil(rc_ / cell_width * (1 + 1e-12)));
    if (range_[k] > 100) throw UsageError("cutoff is more than 100 box widths: use fewer periodic images");
    cells *= n_[k];
  }
  laid_out_for_ = n;
  members_.assign((size_t)cells, {});
  stencil_.assign((size_t)cells, {});
  for (int z0 = 0; z0 < n_[2]; ++z0)
    for (int y0 = 0; y0 < n_[1]; ++y0)
      for (int x0 = 0; x0 < n_[0]; ++x0) {
        auto& st = stencil_[(size_t)cell_index(x0, y0, z0)];
        for (int oz = -range_[2]; oz <= range_[2]; ++oz)
          for (int oy = -range_[1]; oy <= range_[1]; ++oy)
            for (int ox = -range_[0]; ox <= range_[0]; ++ox) {
              const int x = x0 + ox, y = y0 + oy, z = z0 + oz;
              const int sx = (int)std::floor((double)x / n_[0]), sy = (int)std::floor((double)y / n_[1]),
                        sz = (int)std::floor((double)z / n_[2]);
              st.push_back(
                  {cell_index(x - sx * n_[0], y - sy * n_[1], z - sz * n_[2]), (int8_t)sx, (int8_t)sy, (int8_t)sz});
            }
      }
}

void CellGrid::locate(const Vec3& r, int c[3], Int3& wrap) const {
  const Vec3 s = box_.h_inv() * r;
  for (int k = 0; k < 3; ++k) {
    const double f = std::floor(s[k]);
    wrap[k] = (int)f;
    int ck = (int)std::floor((s[k] - f) * n_[k]);
    c[k] = std::min(std::max(ck, 0), n_[k] - 1);
  }
}

void CellGrid::assign(const Positions& pos) {
  const size_t n = pos.size();
  if (n != laid_out_for_) layout(n);
  for (auto& m : members_) m.clear();
  cell_of_.resize(n);
  slot_of_.resize(n);
  wrap_of_.resize(n);
  wrapped_.resize(n);
  for (size_t i = 0; i < n; ++i) {
    int c[3];
    locate(pos[i], c, wrap_of_[i]);
    wrapped_[i] = pos[i] - box_.image(wrap_of_[i]);
    const int cell = cell_index(c[0], c[1], c[2]);
    cell_of_[i] = cell;
    slot_of_[i] = (int)members_[cell].size();
    members_[cell].push_back((int)i);
  }
}

void CellGrid::update(int i, const Vec3& r) {
  int c[3];
  locate(r, c, wrap_of_[i]);
  wrapped_[i] = r - box_.image(wrap_of_[i]);
  const int cell = cell_index(c[0], c[1], c[2]);
  if (cell == cell_of_[i]) return;
  auto& old = members_[cell_of_[i]];
  const int last = old.back();
  old[slot_of_[i]] = last;
  slot_of_[last] = slot_of_[i];
  old.pop_back();
  cell_of_[i] = cell;
  slot_of_[i] = (int)members_[cell].size();
  members_[cell].push_back(i);
}

int CellGrid::add(const Vec3& r) {
  if (members_.empty()) layout(0);  // kMinCells: insertion into an empty grid
  const int i = (int)wrapped_.size();
  int c[3];
  Int3 w;
  locate(r, c, w);
  const int cell = cell_index(c[0], c[1], c[2]);
  wrap_of_.push_back(w);
  wrapped_.push_back(r - box_.image(w));
  cell_of_.push_back(cell);
  slot_of_.push_back((int)members_[cell].size());
  members_[cell].push_back(i);
  return i;
}

std::vector<PairImage> neighbor_pairs(const Box& box, const Positions& pos, double rc) {
  CellGrid grid(box, rc);
  grid.assign(pos);
  std::vector<PairImage> out;
  grid.for_each_pair([&](int i, int j, const Int3& s, const Vec3&, double) { out.push_back({i, j, s}); });
  return out;
}

std::vector<PairImage> neighbor_pairs_brute(const Box& box, const Positions& pos, double rc) {
  // Images n with |H n + d| < rc for some d inside the cell: bound |n_k| by the widths.
  const Vec3 w = box.perpendicular_widths();
  int m[3];
  for (int k = 0; k < 3; ++k) m[k] = (int)std::ceil(rc / w[k]) + 1;
  std::vector<PairImage> out;
  const int n = (int)pos.size();
  for (int i = 0; i < n; ++i)
    for (int j = i; j < n; ++j)
      for (int a = -m[0]; a <= m[0]; ++a)
        for (int b = -m[1]; b <= m[1]; ++b)
          for (int c = -m[2]; c <= m[2]; ++c) {
            const Int3 s(a, b, c);
            if (i == j && !(c > 0 || (c == 0 && (b > 0 || (b == 0 && a > 0))))) continue;
            if ((pos[j] - pos[i] + box.image(s)).squaredNorm() < rc * rc) out.push_back({i, j, s});
          }
  return out;
}

}  // namespace sj
