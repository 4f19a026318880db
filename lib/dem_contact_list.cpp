#include "dem_contact_list.hpp"

#include <algorithm>

#include "neighbors.hpp"

namespace sj {

bool pair_less(int ai, int aj, const Int3& as, int bi, int bj, const Int3& bs) {
  if (ai != bi) return ai < bi;
  if (aj != bj) return aj < bj;
  return std::lexicographical_compare(as.data(), as.data() + 3, bs.data(), bs.data() + 3);
}

void DemContactList::rebuild(const Box& box, const Positions& x, double cutoff) {
  std::vector<PairImage> found = neighbor_pairs(box, x, cutoff);
  found.erase(std::remove_if(found.begin(), found.end(), [](const PairImage& q) { return q.i == q.j; }), found.end());
  std::sort(found.begin(), found.end(),
            [](const PairImage& a, const PairImage& b) { return pair_less(a.i, a.j, a.shift, b.i, b.j, b.shift); });
  std::vector<Pair> next;
  next.reserve(found.size());
  for (const PairImage& q : found) next.push_back({q.i, q.j, q.shift, box.image(q.shift)});
  // Carry the per-pair state over (both lists sorted).
  std::vector<Vec3> spring(with_springs_ ? next.size() : 0, Vec3::Zero());
  std::vector<int> initial(next.size(), -1);
  std::vector<int> moved(pairs_.size(), -1);  // old index -> new index
  size_t a = 0;
  for (size_t b = 0; b < next.size(); ++b) {
    while (a < pairs_.size() &&
           pair_less(pairs_[a].i, pairs_[a].j, pairs_[a].shift, next[b].i, next[b].j, next[b].shift))
      ++a;
    if (a < pairs_.size() && pairs_[a].i == next[b].i && pairs_[a].j == next[b].j && pairs_[a].shift == next[b].shift) {
      if (!spring.empty() && !springs_.empty()) spring[b] = springs_[a];
      if (!initial_id_.empty()) initial[b] = initial_id_[a];
      moved[a] = (int)b;
    }
  }
  // The touching pairs of the last evaluation keep their place in the new list (in order).
  size_t kept = 0;
  for (int k : last_touching_)
    if (moved[(size_t)k] >= 0) last_touching_[kept++] = moved[(size_t)k];
  last_touching_.resize(kept);
  pairs_ = std::move(next);
  springs_ = std::move(spring);
  initial_id_ = std::move(initial);
  x_ref_ = x;
  ++builds_;
}

void DemContactList::clear_springs() {
  for (Vec3& s : springs_) s.setZero();
}

size_t DemContactList::find_touching(const Positions& x, const std::vector<double>& diameter, int* hit) const {
  size_t nc = 0;
  for (size_t k = 0; k < pairs_.size(); ++k) {
    const Pair& q = pairs_[k];
    const size_t i = (size_t)q.i, j = (size_t)q.j;
    const Vec3 d = x[j] - x[i] + q.offset;
    const double sigma = 0.5 * (diameter[i] + diameter[j]);
    const bool touch = d.squaredNorm() < sigma * sigma;
    hit[nc] = (int)k;
    nc += touch;
  }
  return nc;
}

double DemContactList::open_contacts(const int* hit, size_t touching, double kt) {
  // Both lists are sorted. Only a pair that touched can hold a spring or be a surviving initial
  // contact, so the pairs that did not touch need no look at their state.
  double lost = 0;
  size_t now = 0;
  for (int k : last_touching_) {
    while (now < touching && hit[now] < k) ++now;
    if (now < touching && hit[now] == k) continue;
    if (!springs_.empty()) {
      lost += 0.5 * kt * springs_[(size_t)k].squaredNorm();
      springs_[(size_t)k].setZero();
    }
    const int id = initial_id_[(size_t)k];
    if (id >= 0 && initial_closed_[(size_t)id]) initial_closed_[(size_t)id] = 0, --initial_alive_;
  }
  last_touching_.assign(hit, hit + touching);
  return lost;
}

void DemContactList::mark_initial(const int* hit, size_t touching) {
  initial_id_.assign(pairs_.size(), -1);
  initial_closed_.clear();
  for (size_t c = 0; c < touching; ++c) {
    initial_id_[(size_t)hit[c]] = (int)initial_closed_.size();
    initial_closed_.push_back(1);
  }
  initial_total_ = initial_alive_ = (long)initial_closed_.size();
}

}  // namespace sj
