#include "percolation.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "errors.hpp"

namespace sj {

WrappingUnionFind::WrappingUnionFind(int n)
    : parent_((size_t)n), size_((size_t)n, 1), offset_((size_t)n, Int3::Zero()), wraps_((size_t)n) {
  for (int i = 0; i < n; ++i) parent_[(size_t)i] = i;
}

int WrappingUnionFind::find(int i) {
  // Iterative two-pass path compression (no recursion depth limit on long chains):
  // collect the path, then re-hang every node on the root with its total offset.
  path_.clear();
  int r = i;
  while (parent_[(size_t)r] != r) path_.push_back(r), r = parent_[(size_t)r];
  // Nodes nearest the root first: each one's parent already points at the root.
  for (size_t k = path_.size(); k-- > 0;) {
    const int node = path_[k], p = parent_[(size_t)node];
    if (p != r) offset_[(size_t)node] += offset_[(size_t)p];
    parent_[(size_t)node] = r;
  }
  return r;
}

std::vector<Int3> WrappingUnionFind::wraps(int i) {
  const WrapBasis& b = wraps_[(size_t)find(i)];
  return std::vector<Int3>(b.v.begin(), b.v.begin() + b.count);
}

void WrappingUnionFind::add_wrap(int root, const Int3& w) {
  WrapBasis& b = wraps_[(size_t)root];
  if (w.isZero() || b.count == 3) return;
  // Independence in exact integer arithmetic.
  using L3 = Eigen::Matrix<long long, 3, 1>;
  const L3 v = w.cast<long long>();
  bool independent = b.count == 0;
  if (b.count == 1) independent = !L3(b.v[0].cast<long long>()).cross(v).isZero();
  if (b.count == 2) independent = L3(b.v[0].cast<long long>()).cross(L3(b.v[1].cast<long long>())).dot(v) != 0;
  if (independent) b.v[(size_t)b.count++] = w;
}

void WrappingUnionFind::unite(int i, int j, const Int3& shift) {
  // After find() every node hangs directly on its root (whose own offset is zero).
  int ri = find(i);
  const Int3 oi = offset_[(size_t)i];
  int rj = find(j);
  const Int3 oj = offset_[(size_t)j];
  // In i's unwrapped picture, j sits at offset oi + shift.
  if (ri == rj) {
    add_wrap(ri, oi + shift - oj);
    return;
  }
  Int3 rel = oi + shift - oj;  // offset of rj when hung below ri
  if (size_[(size_t)ri] < size_[(size_t)rj]) std::swap(ri, rj), rel = -rel;
  parent_[(size_t)rj] = ri;
  offset_[(size_t)rj] = rel;
  size_[(size_t)ri] += size_[(size_t)rj];
  // Wrapping vectors are translation invariant: the smaller cluster's carry over.
  const WrapBasis moved = wraps_[(size_t)rj];
  for (int k = 0; k < moved.count; ++k) add_wrap(ri, moved.v[(size_t)k]);
  wraps_[(size_t)rj].count = 0;
}

SelectionRule parse_selection_rule(const std::string& name) {
  if (name == "z6") return SelectionRule::z6;
  if (name == "stable4") return SelectionRule::stable4;
  if (name == "stable4-nr") return SelectionRule::stable4_nr;
  throw UsageError("unknown selection rule '" + name + "' (z6, stable4 or stable4-nr)");
}

WrapRequirement parse_wrap_requirement(const std::string& name) {
  if (name == "any") return WrapRequirement::any;
  if (name == "x") return WrapRequirement::x;
  if (name == "y") return WrapRequirement::y;
  if (name == "z") return WrapRequirement::z;
  if (name == "all") return WrapRequirement::all;
  throw UsageError("unknown wrapping requirement '" + name + "' (any, x, y, z or all)");
}

std::vector<char> select_spheres(int n, const std::vector<Contact>& contacts, SelectionRule rule) {
  std::vector<char> sel((size_t)n, 0);
  if (rule == SelectionRule::z6) {
    const std::vector<int> z = contact_numbers(n, contacts);
    for (int i = 0; i < n; ++i) sel[(size_t)i] = z[(size_t)i] >= 6;
    return sel;
  }
  std::vector<std::vector<Vec3>> dirs((size_t)n);
  std::vector<int> z;
  if (rule == SelectionRule::stable4_nr) z = contact_numbers(n, contacts);
  const auto counted = [&](const Contact& c) {
    return rule != SelectionRule::stable4_nr || (z[(size_t)c.i] > 3 && z[(size_t)c.j] > 3);
  };
  for (const Contact& c : contacts)
    if (counted(c)) dirs[(size_t)c.i].push_back(c.u), dirs[(size_t)c.j].push_back(-c.u);
  for (int i = 0; i < n; ++i) sel[(size_t)i] = dirs[(size_t)i].size() >= 4 && !in_one_half_space(dirs[(size_t)i]);
  return sel;
}

std::array<bool, 3> unbounded_axes(const Box& box, const std::vector<Int3>& wraps) {
  std::array<bool, 3> out{{false, false, false}};
  const double scale = 1e-9 * std::max({box.lx(), box.ly(), box.lz()});
  for (const Int3& w : wraps) {
    const Vec3 v = box.image(w);
    for (int k = 0; k < 3; ++k) out[(size_t)k] = out[(size_t)k] || std::fabs(v[k]) > scale;
  }
  return out;
}

bool meets(WrapRequirement req, int rank, const std::array<bool, 3>& unbounded) {
  switch (req) {
    case WrapRequirement::any:
      return rank >= 1;
    case WrapRequirement::x:
      return unbounded[0];
    case WrapRequirement::y:
      return unbounded[1];
    case WrapRequirement::z:
      return unbounded[2];
    case WrapRequirement::all:
      return rank == 3;
  }
  return false;
}

PercolationResult analyse_clusters(const Box& box, int n, const std::vector<Contact>& contacts,
                                   const std::vector<char>& selected, WrapRequirement requirement) {
  PercolationResult r;
  r.n = n;
  WrappingUnionFind uf(n);
  for (const Contact& c : contacts)
    if (selected[(size_t)c.i] && selected[(size_t)c.j]) uf.unite(c.i, c.j, c.shift);
  std::map<int, int> roots;  // root -> size, for the selected spheres
  for (int i = 0; i < n; ++i)
    if (selected[(size_t)i]) ++r.selected, roots.emplace(uf.find(i), uf.size_of(i));
  r.clusters = (int)roots.size();
  for (const auto& [root, size] : roots) {
    ClusterReport c;
    c.size = size;
    c.wrap_rank = uf.wrap_rank(root);
    c.unbounded = unbounded_axes(box, uf.wraps(root));
    c.percolates = meets(requirement, c.wrap_rank, c.unbounded);
    r.wrap_rank = std::max(r.wrap_rank, c.wrap_rank);
    if (c.size > r.largest.size) r.largest = c;
    if (c.percolates) {
      r.percolates = true;
      for (int k = 0; k < 3; ++k) r.unbounded[(size_t)k] = r.unbounded[(size_t)k] || c.unbounded[(size_t)k];
      if (c.size > r.best.size) r.best = c;
    }
  }
  return r;
}

void PercolationGroup::add(const PercolationResult& r, double packing_fraction) {
  ++configurations;
  percolating += r.percolates;
  for (size_t a = 0; a < 3; ++a) unbounded[a] += r.unbounded[a];
  largest.push_back((double)r.largest.size / r.n);
  selected.push_back((double)r.selected / r.n);
  phi.push_back(packing_fraction);
}

}  // namespace sj
