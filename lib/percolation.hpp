// Percolation of contact clusters in a periodic box: a cluster percolates when it wraps
// the box, i.e. when following its bonds leads from a sphere to one of its own periodic
// images. Touching two opposite faces is not enough: a compact cluster sitting across the
// boundary touches both and is finite in the periodic tiling.
//
// Union-find with image offsets (Newman & Ziff, PRE 64, 016706 (2001)): each sphere keeps
// the lattice vector from its periodic copy to its place in the cluster's unwrapped
// picture. A bond inside one cluster whose offsets disagree closes a loop around the box;
// that lattice vector (in units of the box vectors) is a wrapping vector. A cluster keeps
// a maximal independent set of them: its wrapping dimension (rank 0..3) and the Cartesian
// axes along which it is unbounded do not depend on which lattice basis describes the
// box, so a box flip (tilt xz -> xz - lx) gives the same answer.
#pragma once
#include <array>
#include <map>
#include <string>
#include <vector>

#include "box.hpp"
#include "contacts_fabric.hpp"
#include "stats.hpp"

namespace sj {

class WrappingUnionFind {
 public:
  explicit WrappingUnionFind(int n);
  // Bond between i and the image of j at `shift` (d = r_j - r_i + H shift).
  void unite(int i, int j, const Int3& shift);
  int find(int i);
  int size_of(int i) { return size_[(size_t)find(i)]; }
  // Independent wrapping vectors (lattice units) of i's cluster; size() is its rank.
  std::vector<Int3> wraps(int i);
  int wrap_rank(int i) { return wraps_[(size_t)find(i)].count; }

 private:
  void add_wrap(int root, const Int3& w);
  std::vector<int> parent_, size_;
  std::vector<Int3> offset_;  // relative to parent: u_i = p_i + H (offset_i + offset of the parent chain)
  struct WrapBasis {          // at most 3 independent vectors: no heap per sphere
    std::array<Int3, 3> v;
    int count = 0;
  };
  std::vector<WrapBasis> wraps_;
  std::vector<int> path_;
};

// Which spheres take part.
enum class SelectionRule {
  z6,       // Z >= 2D = 6 (the paper's Fig. 3d)
  stable4,  // Z >= D + 1 = 4 with contacts not all in one half space (SI Fig. 6)
  // stable4 counting only contacts with non-rattlers: the contacts of spheres with Z <= D = 3
  // (which cannot be balanced) are dropped first, once (issue 28: not recursively, which
  // would empty even 0.59), then the stable4 test on what is left.
  stable4_nr,
};
SelectionRule parse_selection_rule(const std::string& name);  // "z6", "stable4" or "stable4-nr"
std::vector<char> select_spheres(int n, const std::vector<Contact>& contacts, SelectionRule rule);

// What counts as percolating: wrapping in any direction, along one Cartesian axis, or
// in all three dimensions.
enum class WrapRequirement { any, x, y, z, all };
WrapRequirement parse_wrap_requirement(const std::string& name);  // any, x, y, z, all

struct ClusterReport {
  int size = 0;
  int wrap_rank = 0;
  std::array<bool, 3> unbounded{{false, false, false}};  // along Cartesian x, y, z
  bool percolates = false;
};

struct PercolationResult {
  int n = 0, selected = 0, clusters = 0;
  ClusterReport largest;  // the largest cluster
  ClusterReport best;     // the largest percolating cluster (size 0 if none)
  bool percolates = false;
  std::array<bool, 3> unbounded{{false, false, false}};  // union over percolating clusters
  int wrap_rank = 0;                                     // the highest rank among clusters
};

// Clusters of the selected spheres joined by the contacts between them.
PercolationResult analyse_clusters(const Box& box, int n, const std::vector<Contact>& contacts,
                                   const std::vector<char>& selected, WrapRequirement requirement);

// Cartesian axes along which a cluster with these wrapping vectors is unbounded.
std::array<bool, 3> unbounded_axes(const Box& box, const std::vector<Int3>& wraps);
bool meets(WrapRequirement requirement, int rank, const std::array<bool, 3>& unbounded);

// Percolation over many configurations, grouped by N (thresholds are read from the
// crossing of the probability curves of several N): counts and per-configuration
// fractions, reduced to a probability with its binomial error and means with standard errors.
struct PercolationGroup {
  long configurations = 0, percolating = 0;
  std::array<long, 3> unbounded{{0, 0, 0}};    // configurations unbounded along x, y, z
  std::vector<double> largest, selected, phi;  // largest-cluster and selected fractions, phi
  void add(const PercolationResult& r, double packing_fraction);
  Estimate probability() const { return proportion(percolating, configurations); }
  Estimate largest_fraction() const { return estimate(largest); }
  Estimate selected_fraction() const { return estimate(selected); }
  Estimate mean_phi() const { return estimate(phi); }
  double unbounded_fraction(int axis) const { return (double)unbounded[(size_t)axis] / (double)configurations; }
};
// Groups keyed by N, in increasing N.
using PercolationByN = std::map<long, PercolationGroup>;

}  // namespace sj
