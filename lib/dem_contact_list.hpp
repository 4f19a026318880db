// The DEM's contact list: the candidate pairs within the cutoff plus a skin, and what each pair
// carries from one step to the next: its Cundall-Strack spring (with history only), whether it
// was one of the initial contacts still closed, and whether it touched at the last evaluation.
// DemSystem's force loop asks it which pairs touch now and books the ones that opened; a
// rebuild carries every pair's state over (both lists sorted by (i, j, image)).
#pragma once
#include <cstddef>
#include <vector>

#include "box.hpp"
#include "vec.hpp"

namespace sj {

// The list's order (and DemSystem::contacts()'s): by i, then j, then the image of j.
bool pair_less(int ai, int aj, const Int3& as, int bi, int bj, const Int3& bs);

class DemContactList {
 public:
  struct Pair {
    int i, j;
    Int3 shift;   // image of j
    Vec3 offset;  // box.image(shift)
  };

  explicit DemContactList(bool with_springs) : with_springs_(with_springs) {}

  // The pairs of spheres x closer than `cutoff` (their centres; i != j, every image), sorted;
  // a pair in both lists keeps its spring, initial-contact id and touching mark. A pair that left
  // the list was not in contact (it moved beyond the skin), so its spring was already zero.
  void rebuild(const Box& box, const Positions& x, double cutoff);
  // Positions at the last rebuild (the skin test: DemSystem::maybe_rebuild).
  const Positions& reference_positions() const { return x_ref_; }
  long builds() const { return builds_; }

  const std::vector<Pair>& pairs() const { return pairs_; }
  // Springs per listed pair (empty without history); the force loop reads and writes them.
  std::vector<Vec3>& springs() { return springs_; }
  const std::vector<Vec3>& springs() const { return springs_; }
  void clear_springs();

  // The indices (into pairs()) of the pairs touching now, |r_j - r_i| < (d_i + d_j)/2, in list
  // order, into `hit` (room for pairs().size()); returns how many. No branch on "touching" that
  // the processor must guess (about a third of the listed pairs do not touch, in no pattern).
  size_t find_touching(const Positions& x, const std::vector<double>& diameter, int* hit) const;
  // The pairs that touched at the last evaluation and do not now (hit: find_touching's): their
  // springs are zeroed and their energy, kt |s|^2 / 2 each, returned as lost; an initial contact
  // among them is counted as open. Then `hit` is the last evaluation's touching set.
  double open_contacts(const int* hit, size_t touching, double kt);

  // The pairs touching now (hit) become the initial contacts; surviving() counts those still closed.
  void mark_initial(const int* hit, size_t touching);
  long initial_contacts() const { return initial_total_; }
  long surviving() const { return initial_alive_; }

 private:
  bool with_springs_;
  std::vector<Pair> pairs_;
  std::vector<Vec3> springs_;         // per listed pair, only with history
  std::vector<int> initial_id_;       // per listed pair: its index into initial_closed_, or -1
  std::vector<char> initial_closed_;  // per initial contact: still closed
  long initial_total_ = 0, initial_alive_ = 0;
  std::vector<int> last_touching_;  // the touching pairs of the last evaluation (sorted)
  Positions x_ref_;
  long builds_ = 0;
};

}  // namespace sj
