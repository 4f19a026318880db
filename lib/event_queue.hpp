// The event queue of event-driven MD: one pending event time per particle, and the
// particle whose event comes first.
//
// A tournament tree (complete binary tree over the particles, each inner node holding the
// earliest time below it and whose it is) rather than a binary heap: every particle owns
// exactly one leaf, so "replace particle i's event" is a leaf update plus a walk towards
// the root, and the earliest event is read off the root. The walk stops as soon as a node
// comes out unchanged (nothing above it can change then), so most updates, those of
// particles whose events are far from the earliest, touch only a few levels. With one
// event per particle (Smallenburg's scheme) this is all a hard-sphere code needs.
#pragma once
#include <limits>
#include <vector>

namespace sj {

class EventQueue {
 public:
  static constexpr double kNever = std::numeric_limits<double>::infinity();

  explicit EventQueue(int n = 0) { resize(n); }

  void resize(int n) {
    n_ = n;
    leaves_ = 1;
    while (leaves_ < n) leaves_ *= 2;
    node_.assign(2 * (size_t)leaves_, Node{kNever, 0});
    for (int i = 0; i < leaves_; ++i) node_[(size_t)(leaves_ + i)].who = i;
    for (int p = leaves_ - 1; p >= 1; --p) node_[(size_t)p] = earlier(2 * p);
  }

  // Set particle i's pending event time (kNever: none) and repair the path to the root.
  // The winner on the path is carried in registers: each level reads only the sibling
  // and the parent (the same result as re-deciding every node with earlier()).
  void set(int i, double t) {
    int p = leaves_ + i;
    Node cur{t, i};
    node_[(size_t)p] = cur;
    for (; p > 1; p >>= 1) {
      const Node& sib = node_[(size_t)(p ^ 1)];
      // Ties go to the left child, as in earlier(): p even is a left child.
      const bool sib_wins = (p & 1) ? !(cur.time < sib.time) : sib.time < cur.time;
      if (sib_wins) cur = sib;
      Node& parent = node_[(size_t)(p >> 1)];
      if (parent.time == cur.time && parent.who == cur.who) break;  // unchanged: so is every node above
      parent = cur;
    }
  }
  // Set every time at once and rebuild the whole tree in O(N).
  void assign(const std::vector<double>& t) {
    for (int i = 0; i < leaves_; ++i) node_[(size_t)(leaves_ + i)].time = i < n_ ? t[(size_t)i] : kNever;
    for (int p = leaves_ - 1; p >= 1; --p) node_[(size_t)p] = earlier(2 * p);
  }

  // The particle with the earliest event, and that time.
  int top() const { return node_[1].who; }
  double top_time() const { return node_[1].time; }
  double time_of(int i) const { return node_[(size_t)(leaves_ + i)].time; }
  int size() const { return n_; }

 private:
  struct Node {
    double time;
    int who;
  };
  // The earlier of children c and c + 1 (ties: the left one, for a deterministic order).
  Node earlier(int c) const {
    const Node& a = node_[(size_t)c];
    const Node& b = node_[(size_t)c + 1];
    return b.time < a.time ? b : a;
  }
  int n_ = 0, leaves_ = 1;
  std::vector<Node> node_;  // 1 .. leaves_-1 inner nodes, leaves_ .. 2 leaves_-1 the particles
};

}  // namespace sj
