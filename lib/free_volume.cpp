#include "free_volume.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numeric>
#include <sstream>

#include "errors.hpp"
#include "neighbors.hpp"

namespace sj {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kInf = std::numeric_limits<double>::infinity();

// ---------------------------------------------------------------------------------------
// Gauss-Legendre rules on [0, 1], computed once by Newton iteration on P_n.
struct GaussRule {
  std::vector<double> x, w;
};
GaussRule gauss_legendre(int n) {
  GaussRule g;
  g.x.resize((size_t)n), g.w.resize((size_t)n);
  for (int k = 0; k < n; ++k) {
    double t = std::cos(kPi * (k + 0.75) / (n + 0.5)), dp = 0;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1, p1 = t;
      for (int m = 2; m <= n; ++m) {
        const double p2 = ((2 * m - 1) * t * p1 - (m - 1) * p0) / m;
        p0 = p1, p1 = p2;
      }
      dp = n * (t * p1 - p0) / (t * t - 1);
      const double step = p1 / dp;
      t -= step;
      if (std::abs(step) < 1e-17) break;
    }
    g.x[(size_t)k] = 0.5 * (1 + t);
    g.w[(size_t)k] = 1.0 / ((1 - t * t) * dp * dp);  // = (2 / ((1 - t^2) P'^2)) / 2
  }
  return g;
}
const GaussRule& rule6() {
  static const GaussRule g = gauss_legendre(6);
  return g;
}
const GaussRule& rule16() {
  static const GaussRule g = gauss_legendre(16);
  return g;
}

// ---------------------------------------------------------------------------------------
// Convex polyhedron as faces (vertex loops counter-clockwise seen from outside), cut by
// half-spaces n.x <= b. Vertices within `eps` of a cutting plane count as on it, so the
// degenerate vertices of crystals (more than four planes through one point) stay single
// vertices instead of sprouting edges of length 1e-17.
struct Face {
  int other;  // local point across this face; -1 for the bounding cube
  Vec3 n;     // outward unit normal
  double b;   // plane n.x = b (distance from the generator: the cone height h)
  std::vector<int> loop;
};

struct Poly {
  std::vector<Vec3> v;
  std::vector<Face> faces;
  // scratch
  std::vector<double> d;
  std::vector<int> side, remap;
  struct Crossing {
    int a, c, index;
  };
  std::vector<Crossing> crossings;

  void cube(double w) {
    v.clear(), faces.clear();
    for (int k = 0; k < 8; ++k) v.emplace_back(k & 1 ? w : -w, k & 2 ? w : -w, k & 4 ? w : -w);
    faces.push_back({-1, Vec3(1, 0, 0), w, {1, 3, 7, 5}});
    faces.push_back({-1, Vec3(-1, 0, 0), w, {0, 4, 6, 2}});
    faces.push_back({-1, Vec3(0, 1, 0), w, {2, 6, 7, 3}});
    faces.push_back({-1, Vec3(0, -1, 0), w, {0, 1, 5, 4}});
    faces.push_back({-1, Vec3(0, 0, 1), w, {4, 5, 7, 6}});
    faces.push_back({-1, Vec3(0, 0, -1), w, {0, 2, 3, 1}});
  }

  double max_r2() const {
    double m = 0;
    for (const Vec3& x : v) m = std::max(m, x.squaredNorm());
    return m;
  }

  int crossing(int a, int c) {
    if (a > c) std::swap(a, c);
    for (const Crossing& x : crossings)
      if (x.a == a && x.c == c) return x.index;
    const double t = d[(size_t)a] / (d[(size_t)a] - d[(size_t)c]);
    v.push_back(v[(size_t)a] + t * (v[(size_t)c] - v[(size_t)a]));
    d.push_back(0), side.push_back(0);
    crossings.push_back({a, c, (int)v.size() - 1});
    return (int)v.size() - 1;
  }

  // Returns true when the plane removed something.
  bool clip(const Vec3& n, double b, int other, double eps) {
    const size_t nv = v.size();
    d.resize(nv), side.resize(nv);
    bool any_out = false;
    for (size_t k = 0; k < nv; ++k) {
      d[k] = n.dot(v[k]) - b;
      side[k] = d[k] > eps ? 1 : (d[k] < -eps ? -1 : 0);
      any_out |= side[k] > 0;
    }
    if (!any_out) return false;
    crossings.clear();
    std::vector<Face> kept;
    kept.reserve(faces.size() + 1);
    for (Face& f : faces) {
      bool has_in = false, has_out = false;
      for (int k : f.loop) has_in |= side[(size_t)k]<0, has_out |= side[(size_t)k]> 0;
      if (!has_in) continue;  // outside, or lying in the cutting plane
      if (!has_out) {
        kept.push_back(std::move(f));
        continue;
      }
      std::vector<int> loop;
      loop.reserve(f.loop.size() + 2);
      const size_t m = f.loop.size();
      for (size_t e = 0; e < m; ++e) {
        const int a = f.loop[e], c = f.loop[(e + 1) % m];
        if (side[(size_t)a] <= 0) loop.push_back(a);
        if (side[(size_t)a] * side[(size_t)c] < 0) loop.push_back(crossing(a, c));
      }
      if (loop.size() >= 3) {
        f.loop = std::move(loop);
        kept.push_back(std::move(f));
      }
    }
    // The new face: every on-plane vertex still in use, in angular order around n.
    std::vector<int> cap;
    remap.assign(v.size(), 0);
    for (const Face& f : kept)
      for (int k : f.loop)
        if (side[(size_t)k] == 0 && !remap[(size_t)k]) remap[(size_t)k] = 1, cap.push_back(k);
    if (cap.size() >= 3) {
      Vec3 centre = Vec3::Zero();
      for (int k : cap) centre += v[(size_t)k];
      centre /= (double)cap.size();
      const Vec3 e1 = (std::abs(n[0]) < 0.6 ? Vec3(1, 0, 0) : Vec3(0, 1, 0)).cross(n).normalized();
      const Vec3 e2 = n.cross(e1);
      std::vector<std::pair<double, int>> by_angle;
      for (int k : cap) {
        const Vec3 r = v[(size_t)k] - centre;
        by_angle.emplace_back(std::atan2(r.dot(e2), r.dot(e1)), k);
      }
      std::sort(by_angle.begin(), by_angle.end());
      Face f{other, n, b, {}};
      for (const auto& a : by_angle) f.loop.push_back(a.second);
      kept.push_back(std::move(f));
    }
    faces = std::move(kept);
    // Drop unused vertices.
    remap.assign(v.size(), -1);
    std::vector<Vec3> used;
    for (Face& f : faces)
      for (int& k : f.loop) {
        if (remap[(size_t)k] < 0) remap[(size_t)k] = (int)used.size(), used.push_back(v[(size_t)k]);
        k = remap[(size_t)k];
      }
    v = std::move(used);
    return true;
  }
};

// A sphere image near r_i, in coordinates relative to r_i.
struct LocalPoint {
  Vec3 r;
  double s;  // exclusion radius towards i
};

// Power cell of one local point (coordinates relative to that point), with the power of
// each vertex with respect to its exclusion sphere (> 0: the vertex is free).
struct Cell {
  int gen = -1;
  Vec3 r;  // generator relative to r_i
  double s = 0, s2 = 0;
  bool exact = false;
  Poly poly;
  std::vector<double> pow;
  std::vector<int> inst;  // union-find instance of each free vertex, -1 if covered
};

// Union-find with path halving.
struct UnionFind {
  std::vector<int> parent;
  void reset(size_t n) { parent.resize(n), std::iota(parent.begin(), parent.end(), 0); }
  int find(int x) {
    while (parent[(size_t)x] != x) x = parent[(size_t)x] = parent[(size_t)parent[(size_t)x]];
    return x;
  }
  void unite(int a, int b) { parent[(size_t)find(a)] = find(b); }
};

// The power |v|^2 - s^2 of a point v (relative to a sphere's centre). Near jamming a cavity's
// vertices sit ~1e-12 outside spheres of radius ~1: the plain difference of the two O(1)
// numbers would keep only ~4 digits, so the squares (s^2 too: its rounding would move the
// sphere by 1e-16, a 1e-2 error in a finite-difference step of 1e-14) are summed exactly
// (fma products, compensated sum) and the power keeps full relative precision.
double power(const Vec3& v, double s) {
  double hi = 0, lo = 0;
  const auto add = [&](double a) {  // Knuth's TwoSum: hi + lo stays exact
    const double sum = hi + a, bb = sum - hi;
    lo += (hi - (sum - bb)) + (a - bb);
    hi = sum;
  };
  for (int k = 0; k < 3; ++k) {
    const double sq = v[k] * v[k];
    add(sq);
    lo += std::fma(v[k], v[k], -sq);
  }
  const double s2 = s * s;
  add(-s2);
  lo -= std::fma(s, s, -s2);
  return hi + lo;
}

// Where the segment a + t (c - a), t in [0, 1], crosses the sphere |x| = s (coordinates
// relative to the sphere's centre), pow_a = power(a, s). One formula for all callers, so
// that the free-vertex graph and the face components agree on every edge; the root near a
// is accurate relative to its size (callers wanting the crossing near c ask from c).
struct Roots {
  double t1 = 0, t2 = 0;
  bool real = false;
};
Roots sphere_roots(const Vec3& a, const Vec3& c, double pow_a) {
  const Vec3 e = c - a;
  const double qa = e.squaredNorm(), qb = 2 * a.dot(e), qc = pow_a;
  Roots r;
  const double disc = qb * qb - 4 * qa * qc;
  if (!(qa > 0) || !(disc > 0)) return r;
  const double q = -0.5 * (qb + std::copysign(std::sqrt(disc), qb));
  r.t1 = q / qa, r.t2 = qc / q;
  if (r.t1 > r.t2) std::swap(r.t1, r.t2);
  r.real = true;
  return r;
}
// Both ends outside the sphere, but the segment passes through it.
bool edge_dips(const Vec3& a, const Vec3& c, double pow_a) {
  const Vec3 e = c - a;
  const double qa = e.squaredNorm(), qb = 2 * a.dot(e), qc = pow_a;
  if (!(qa > 0) || !(qb < 0) || !(-qb < 2 * qa)) return false;  // closest point not inside the edge
  return qb * qb - 4 * qa * qc > 0;
}

// Integrals over a region of a face plane: the free-cone volume int (h/3)(1 - s^3/rho^3) dA
// and the solid angle int h / rho^3 dA, both seen from the generator (the origin here).
struct Integrals {
  double vol = 0, omega = 0;
  Integrals& operator+=(const Integrals& o) { return vol += o.vol, omega += o.omega, *this; }
  Integrals& operator-=(const Integrals& o) { return vol -= o.vol, omega -= o.omega, *this; }
};

struct FacePlane {
  Vec3 n;
  double h, s, s2, a2;  // a2 = s^2 - h^2: squared radius of the disc B_j cuts from the plane
  Vec3 p;               // foot of the generator on the plane (centre of that disc)
};

// A point of a face boundary: a cell vertex plus a small offset along an edge (where the
// edge crosses the disc's circle). Differences of points are taken vertex minus vertex
// (exact for nearby vertices, Sterbenz) plus offset minus offset, so that a boundary of
// size 1e-12 around cell vertices of size 1 keeps its relative precision.
struct Pt {
  Vec3 base, off = Vec3::Zero();
  Vec3 value() const { return base + off; }
};
Vec3 minus(const Pt& a, const Pt& b) { return (a.base - b.base) + (a.off - b.off); }

// Signed triangle (q, u, w) (positive when counter-clockwise seen from outside).
// pow_q = |q|^2 - s^2 is passed in so that the quadrature below works with differences.
Integrals triangle(const Pt& q, double pow_q, const Pt& u, const Pt& w, const FacePlane& F) {
  const Vec3 du = minus(u, q), dw = minus(w, q);
  const Vec3 cr = du.cross(dw);
  const double area = 0.5 * F.n.dot(cr);
  Integrals r;
  if (area == 0) return r;
  // Van Oosterom & Strackee (1983); the triple product from differences, so that small
  // triangles keep their relative precision.
  const Vec3 qv = q.value(), uv = u.value(), wv = w.value();
  const double lq = qv.norm(), lu = uv.norm(), lw = wv.norm();
  const double den = lq * lu * lw + qv.dot(uv) * lw + qv.dot(wv) * lu + uv.dot(wv) * lq;
  r.omega = 2 * std::atan2(qv.dot(cr), den);
  const double size = std::max(du.norm(), dw.norm());
  if (size > 1e-2 * F.s) {
    r.vol = F.h / 3 * area - F.s2 * F.s / 3 * r.omega;
  } else {
    // Small triangle near the sphere: the closed form would be a difference of two nearly
    // equal numbers. f is analytic on the scale s, so the product Gauss rule (exact to
    // degree 11) errs by ~(size/s)^11 < 1e-22, far below rounding.
    const GaussRule& g = rule6();
    double sum = 0;
    for (size_t a = 0; a < g.x.size(); ++a)
      for (size_t b = 0; b < g.x.size(); ++b) {
        const double x = g.x[a], y = g.x[b];
        const Vec3 dy = x * (1 - y) * du + x * y * dw;
        const double pw = pow_q + 2 * qv.dot(dy) + dy.squaredNorm();
        sum += g.w[a] * g.w[b] * x * -std::expm1(-1.5 * std::log1p(pw / F.s2));
      }
    r.vol = 2 * area * F.h / 3 * sum;
  }
  return r;
}

// The circular segment between the chord X-Y and the arc of the disc that runs
// counter-clockwise from Y to X through the angle theta: its (negative) free-cone volume
// integral and its solid angle, as positive-orientation integrals.
Integrals circular_segment(double theta, const Pt& x, const Pt& y, const FacePlane& F) {
  Integrals r;
  const double h = F.h, s = F.s, a2 = F.a2;
  if (theta > 0.5) {
    // Sector minus triangle (p, Y, X); the sector in closed forms free of cancellation:
    // int_disc-sector f = theta G(a), G(a) = -(a^4/6)(h + 2s)/(s + h)^2; omega = theta a^2/(s(s+h)).
    r.vol = -theta * a2 * a2 / 6 * (h + 2 * s) / ((s + h) * (s + h));
    r.omega = theta * a2 / (s * (s + h));
    r -= triangle(Pt{F.p}, -a2, y, x, F);
  } else {
    // Thin segment: in polar coordinates about p the radial integrals are closed forms,
    // G(a) - G(r) = -(h/6)(s - rho)^2 (rho + 2s)/rho and h (s - rho)/(rho s), with
    // s - rho = (a^2 - r^2)/(s + rho), a^2 - r^2 = a^2 sin(t/2 - psi) sin(t/2 + psi)/cos^2 psi.
    // The remaining integral over psi is analytic (16-point Gauss-Legendre: exact to rounding).
    const GaussRule& g = rule16();
    const double half = 0.5 * theta, dc = std::sqrt(a2) * std::cos(half);
    for (size_t k = 0; k < g.x.size(); ++k) {
      const double psi = (2 * g.x[k] - 1) * half, c = std::cos(psi);
      const double rr = dc / c;
      const double a2_r2 = a2 * std::sin(half - psi) * std::sin(half + psi) / (c * c);
      const double rho = std::sqrt(h * h + rr * rr), s_rho = a2_r2 / (s + rho);
      r.vol += g.w[k] * (-(h / 6) * s_rho * s_rho * (rho + 2 * s) / rho);
      r.omega += g.w[k] * h * s_rho / (rho * s);
    }
    r.vol *= theta, r.omega *= theta;
  }
  return r;
}

bool inside_polygon(const Vec3& x, const std::vector<Vec3>& y, const Vec3& n) {
  const size_t m = y.size();
  for (size_t k = 0; k < m; ++k)
    if (n.dot((y[(k + 1) % m] - y[k]).cross(x - y[k])) < 0) return false;
  return true;
}

}  // namespace

// ---------------------------------------------------------------------------------------
struct FreeVolumeCalculator::Impl {
  Box box;
  Positions pos;
  std::vector<double> diameter;
  FreeVolumeRequest req;
  std::string where;
  double d_max = 0, extent = 0;
  std::unique_ptr<CellGrid> grid;

  // scratch, per cavity
  double scale = 1, shrink = 0;  // s_ij = scale (d_i + d_j)/2 - shrink
  std::vector<LocalPoint> pts;
  std::vector<Cell> cells;
  std::vector<int> cell_of;
  std::vector<std::pair<double, int>> cand;
  UnionFind uf;
  std::vector<Vec3> inst_pos;
  std::vector<int> inst_cell;
  double s2_min = 0;

  struct Piece {
    int inst;
    double vol, omega;
    int cell;
  };
  std::vector<Piece> pieces;

  enum class Outcome { done, need_more, open };

  void gather(int i, double radius) {
    if (!grid || grid->cutoff() < radius) {
      grid = std::make_unique<CellGrid>(box, radius);
      grid->assign(pos);
    }
    pts.clear();
    const double r2max = radius * radius;
    s2_min = kInf;
    grid->for_each_near(pos[(size_t)i], i, [&](int j, const Vec3& d, double r2) {
      if (r2 >= r2max) return;
      const double s = scale * 0.5 * (diameter[(size_t)i] + diameter[(size_t)j]) - shrink;
      pts.push_back({d, s});
      s2_min = std::min(s2_min, s * s);
    });
  }

  // Builds the power cell of local point k from the points gathered within `radius`.
  void build_cell(int k, double radius, Cell& c) {
    const LocalPoint& g = pts[(size_t)k];
    c.gen = k, c.r = g.r, c.s = g.s, c.s2 = g.s * g.s;
    const double room = radius - g.r.norm();  // every point within this distance of g is known
    const double delta = std::max(0.0, c.s2 - s2_min);
    cand.clear();
    for (size_t m = 0; m < pts.size(); ++m) {
      if ((int)m == k) continue;
      const double d2 = (pts[m].r - g.r).squaredNorm();
      if (d2 < room * room) cand.emplace_back(d2, (int)m);
    }
    std::sort(cand.begin(), cand.end());
    c.poly.cube(radius);
    // On-plane tolerance: a few roundings of the O(1) vertex coordinates, so that crystals'
    // degenerate vertices stay single, and far below the cavities of jammed packings
    // (1e-13..1e-12 sigma at P = 1e12; 1e-13 here moved their faces by their own size).
    const double eps = 1e-15 * d_max;
    double rho2 = c.poly.max_r2();
    bool safe = false;
    for (const auto& [d2, m] : cand) {
      const double dist = std::sqrt(d2);
      // No farther point can cut: its plane is beyond the farthest vertex (security radius).
      const double bound = (d2 - delta) / (2 * dist);
      if (bound > 0 && bound * bound > rho2) {
        safe = true;
        break;
      }
      const double sm = pts[(size_t)m].s;
      // The radii's part apart (zero for equal spheres, (s - sm)(s + sm) exactly otherwise):
      // (d2 + s^2) - sm^2 would round d2 differently at every radius, moving the cell's
      // vertices by 1e-16 between the three evaluations of the derivative check.
      const double b = (d2 + (c.s - sm) * (c.s + sm)) / (2 * dist);
      if (!(b > 0))
        throw NotDoneError(
            "a sphere centre lies outside its own power cell (polydispersity too large for the power-diagram method)",
            where);
      if (b * b >= rho2) continue;
      if (c.poly.clip((pts[(size_t)m].r - g.r) / dist, b, m, eps)) rho2 = c.poly.max_r2();
    }
    if (!safe) {
      const double bound = (room * room - delta) / (2 * room);
      safe = room > 0 && bound > 0 && bound * bound > rho2;
    }
    c.exact = safe;
    c.pow.resize(c.poly.v.size());
    for (size_t v = 0; v < c.poly.v.size(); ++v) c.pow[v] = power(c.poly.v[v], c.s);
  }

  int add_cell(int k, double radius) {
    cells.emplace_back();
    build_cell(k, radius, cells.back());
    cell_of[(size_t)k] = (int)cells.size() - 1;
    return (int)cells.size() - 1;
  }

  // Whether the edge between free vertices a and b of cell c passes through the ball, asked
  // always from the lower index so that every caller gets the same answer.
  static bool dips(const Cell& c, int a, int b) {
    if (a > b) std::swap(a, b);
    return edge_dips(c.poly.v[(size_t)a], c.poly.v[(size_t)b], c.pow[(size_t)a]);
  }

  // Free vertices of all cells so far, joined by uncut edges and by identity of position.
  void build_graph() {
    inst_pos.clear(), inst_cell.clear();
    for (size_t ci = 0; ci < cells.size(); ++ci) {
      Cell& c = cells[ci];
      c.inst.assign(c.poly.v.size(), -1);
      for (size_t v = 0; v < c.poly.v.size(); ++v)
        if (c.pow[v] > 0) {
          c.inst[v] = (int)inst_pos.size();
          inst_pos.push_back(c.r + c.poly.v[v]);
          inst_cell.push_back((int)ci);
        }
    }
    uf.reset(inst_pos.size());
    for (Cell& c : cells)
      for (const Face& f : c.poly.faces) {
        const size_t m = f.loop.size();
        for (size_t e = 0; e < m; ++e) {
          const int a = f.loop[e], b = f.loop[(e + 1) % m];
          if (a < b && c.inst[(size_t)a] >= 0 && c.inst[(size_t)b] >= 0 && !dips(c, a, b))
            uf.unite(c.inst[(size_t)a], c.inst[(size_t)b]);
        }
      }
    // The same Voronoi vertex seen from different cells: sweep in x.
    const double tol = 1e-11 * d_max;
    std::vector<int> order(inst_pos.size());
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(),
              [&](int a, int b) { return inst_pos[(size_t)a][0] < inst_pos[(size_t)b][0]; });
    for (size_t a = 0; a < order.size(); ++a)
      for (size_t b = a + 1; b < order.size(); ++b) {
        const Vec3& pa = inst_pos[(size_t)order[a]];
        const Vec3& pb = inst_pos[(size_t)order[b]];
        if (pb[0] - pa[0] > tol) break;
        if (inst_cell[(size_t)order[a]] != inst_cell[(size_t)order[b]] && (pa - pb).squaredNorm() < tol * tol)
          uf.unite(order[a], order[b]);
      }
  }

  // The free vertex of cell c reached from r_i by the radial push (see header); -1 if the
  // free region around r_i is degenerate (r_i on the exclusion sphere).
  int start_instance(const Cell& c) const {
    const Vec3 x0 = -c.r;  // r_i in the cell's frame
    const Vec3 u = x0.normalized();
    const Face* exit = nullptr;
    double t_exit = kInf;
    for (const Face& f : c.poly.faces) {
      const double nu = f.n.dot(u);
      if (nu <= 0) continue;
      const double t = std::max(0.0, (f.b - f.n.dot(x0)) / nu);
      if (t < t_exit) t_exit = t, exit = &f;
    }
    if (exit) {
      const Vec3 y = x0 + t_exit * u, p = exit->b * exit->n;
      Vec3 w = y - p;
      if (w.norm() < 1e-14 * d_max) w = c.poly.v[(size_t)exit->loop[0]] - p;
      const Vec3 e1 = w.normalized(), e2 = exit->n.cross(e1);
      const auto cross2 = [&](const Vec3& a, const Vec3& b) { return a.dot(e1) * b.dot(e2) - a.dot(e2) * b.dot(e1); };
      const size_t m = exit->loop.size();
      double best = -kInf;
      int vertex = -1;
      for (size_t k = 0; k < m; ++k) {
        const Vec3& a = c.poly.v[(size_t)exit->loop[k]];
        const Vec3& b = c.poly.v[(size_t)exit->loop[(k + 1) % m]];
        const Vec3 e = b - a, ay = a - y;
        const double den = cross2(w, e);
        if (den == 0) continue;
        const double lambda = cross2(ay, e) / den, mu = cross2(ay, w) / den;
        if (mu < -1e-12 || mu > 1 + 1e-12 || lambda <= best) continue;
        best = lambda;
        // Along the edge, away from the point closest to the generator.
        const double foot = -a.dot(e) / e.squaredNorm();
        vertex = exit->loop[mu >= foot ? (k + 1) % m : k];
      }
      if (vertex >= 0 && c.inst[(size_t)vertex] >= 0) return c.inst[(size_t)vertex];
    }
    // Fallback (rounding at a degenerate exit): a free vertex seen from r_i along a straight
    // line that stays outside the ball (the cell is convex, so the line stays in it).
    for (size_t v = 0; v < c.poly.v.size(); ++v)
      if (c.inst[v] >= 0 && !edge_dips(x0, c.poly.v[v], power(x0, c.s))) return c.inst[v];
    return -1;
  }

  // A stretch of the boundary of one face component between two crossings of the disc's
  // circle: straight pieces of the face's edges, leaving the disc at `start` (Y) and
  // entering it at `end` (X); `rep` is the position (from the face's first free vertex) of
  // a free vertex on it, where its fan of triangles starts.
  struct BoundaryRun {
    explicit BoundaryRun(size_t r = 0) : rep(r) {}
    size_t rep;
    bool has_start = false;
    Pt start{Vec3::Zero()}, end{Vec3::Zero()};
    std::vector<std::pair<Pt, Pt>> segs;
  };

  // A face of a cell seen from its first free vertex: vertex k is the k-th after it.
  struct FaceWalk {
    const Cell& c;
    const Face& f;
    size_t first, m;
    const Vec3& vtx(size_t k) const { return c.poly.v[(size_t)f.loop[(first + k) % m]]; }
    bool is_free(size_t k) const { return c.inst[(size_t)f.loop[(first + k) % m]] >= 0; }
    double pow_of(size_t k) const { return c.pow[(size_t)f.loop[(first + k) % m]]; }
    int instance(size_t k) const { return c.inst[(size_t)f.loop[(first + k) % m]]; }
    int index(size_t k) const { return f.loop[(first + k) % m]; }
    // Where the edge from vertex k towards vertex l first meets the circle, as vertex k
    // plus an offset (accurate near k); t clamped to [0, 1].
    Pt crossing_from(size_t k, size_t l) const {
      const Vec3 &a = vtx(k), &b = vtx(l);
      const Roots r = sphere_roots(a, b, pow_of(k));
      return Pt{a, std::clamp(r.t1, 0.0, 1.0) * (b - a)};
    }
  };

  // Walks the face's edges from its first free vertex and cuts them where they cross the
  // disc. Returns the closed runs; `open` is the run still going when the walk is back at
  // its first vertex (it continues into the first run).
  static std::vector<BoundaryRun> boundary_runs(const FaceWalk& w, BoundaryRun& open) {
    std::vector<BoundaryRun> runs;
    BoundaryRun cur(0);
    for (size_t k = 0; k < w.m; ++k) {
      const Pt a{w.vtx(k)}, b{w.vtx(k + 1)};
      const bool fa = w.is_free(k), fb = w.is_free(k + 1);
      if (fa && fb) {
        if (dips(w.c, w.index(k), w.index(k + 1))) {
          const Pt x = w.crossing_from(k, k + 1), y = w.crossing_from(k + 1, k);
          cur.segs.emplace_back(a, x), cur.end = x;
          runs.push_back(std::move(cur));
          cur = BoundaryRun(k + 1);
          cur.has_start = true, cur.start = y;
          cur.segs.emplace_back(y, b);
        } else {
          cur.segs.emplace_back(a, b);
        }
      } else if (fa) {
        const Pt x = w.crossing_from(k, k + 1);
        cur.segs.emplace_back(a, x), cur.end = x;
        runs.push_back(std::move(cur));
      } else if (fb) {
        const Pt y = w.crossing_from(k + 1, k);
        cur = BoundaryRun(k + 1);
        cur.has_start = true, cur.start = y;
        cur.segs.emplace_back(y, b);
      }
    }
    // The walk ends at the free vertex it started from, so `cur` is an open run.
    open = std::move(cur);
    return runs;
  }

  // A face the circle does not cross: the whole face, minus the disc if the disc lies inside it.
  static Integrals whole_face(const FaceWalk& w, const FacePlane& F, const std::vector<Vec3>& poly) {
    const Pt q{w.vtx(0)};
    Integrals in;
    for (size_t k = 1; k + 1 < w.m; ++k) in += triangle(q, w.pow_of(0), Pt{w.vtx(k)}, Pt{w.vtx(k + 1)}, F);
    if (F.a2 > 0 && inside_polygon(F.p, poly, F.n)) {
      in.vol -= -2 * kPi * F.a2 * F.a2 / 6 * (F.h + 2 * F.s) / ((F.s + F.h) * (F.s + F.h));
      in.omega -= 2 * kPi * F.a2 / (F.s * (F.s + F.h));
    }
    return in;
  }

  // One face component bounded by a run and the arc of the circle that closes it: the fan
  // of triangles from the run's free vertex, minus the circular segment of the arc.
  // Chords of the closing arc shorter than this (relative to the exclusion radius) are not
  // resolved by the accurate crossing points: 500 roundings of coordinates of order 1.
  static constexpr double kChordResolution = 1e-13;
  static Integrals run_component(const FaceWalk& w, const FacePlane& F, const std::vector<Vec3>& poly,
                                 const BoundaryRun& run) {
    const Pt q{w.vtx(run.rep)};
    const double pq = w.pow_of(run.rep);
    Integrals in;
    for (const auto& [u, v] : run.segs) in += triangle(q, pq, u, v, F);
    // Closing arc from X = end clockwise back to Y = start (the disc on the right).
    // yp x xp = yp x (X - Y), with the short chord X - Y taken from the accurate points.
    const Vec3 xp = run.end.value() - F.p, yp = run.start.value() - F.p;
    double theta = std::atan2(F.n.dot(yp.cross(minus(run.end, run.start))), yp.dot(xp));
    if (theta < 0) theta += 2 * kPi;
    // The orientation of the chord decides between the short arc (theta ~ 0: a sliver of the
    // disc enters the face, or a corner of the face pokes out of it) and the long one (theta
    // ~ 2 pi: a sliver of the disc leaves the face) wherever the chord is resolved: X and Y
    // are accurate to a few roundings of the vertices. Only an unresolved chord needs another
    // witness: the far side of the circle, inside the face for the long arc. (Asking that
    // witness for resolved chords was wrong where two corners of one face are free: at a
    // near-contact of a sheared state it turned a 1e-20 sliver into a piece of 3e-4 with a
    // negative surface.)
    const bool unresolved_chord = minus(run.end, run.start).norm() < kChordResolution * F.s;
    if (unresolved_chord && (theta < 1e-3 || theta > 2 * kPi - 1e-3)) {
      const Vec3 mid = (xp + yp).normalized();
      const bool far_side_inside = inside_polygon(F.p - std::sqrt(F.a2) * mid, poly, F.n);
      if (far_side_inside && theta < 1e-3) theta = 2 * kPi - theta;
      if (!far_side_inside && theta > 2 * kPi - 1e-3) theta = 2 * kPi - theta;
    }
    in += triangle(q, pq, run.end, run.start, F);
    in -= circular_segment(theta, run.end, run.start, F);
    return in;
  }

  // The face components of face f of cell c (face minus the disc), each with one of its
  // free vertices and its integrals.
  void face_pieces(int ci, const Face& f) {
    const Cell& c = cells[(size_t)ci];
    const size_t m = f.loop.size();
    size_t first = m;
    for (size_t k = 0; k < m; ++k)
      if (c.inst[(size_t)f.loop[k]] >= 0) {
        first = k;
        break;
      }
    if (first == m) return;  // covered by the disc
    const FacePlane F{f.n, f.b, c.s, c.s2, c.s2 - f.b * f.b, f.b * f.n};
    const FaceWalk w{c, f, first, m};
    BoundaryRun open;
    std::vector<BoundaryRun> runs = boundary_runs(w, open);
    std::vector<Vec3> poly;
    for (size_t k = 0; k < m; ++k) poly.push_back(w.vtx(k));
    if (runs.empty()) {
      const Integrals in = whole_face(w, F, poly);
      pieces.push_back({w.instance(0), in.vol, in.omega, ci});
      return;
    }
    // The open run at the end continues into the first one.
    BoundaryRun& r0 = runs.front();
    open.segs.insert(open.segs.end(), r0.segs.begin(), r0.segs.end());
    r0.segs = std::move(open.segs);
    r0.has_start = true, r0.start = open.start;
    for (const BoundaryRun& run : runs) {
      const Integrals in = run_component(w, F, poly, run);
      pieces.push_back({w.instance(run.rep), in.vol, in.omega, ci});
    }
  }

  // The generator whose power cell holds r_i (the smallest power distance); DataError when
  // r_i lies inside an exclusion sphere.
  int home_cell_generator(int i) const {
    int j0 = -1;
    double best = kInf;
    for (size_t k = 0; k < pts.size(); ++k) {
      const double pw = pts[k].r.squaredNorm() - pts[k].s * pts[k].s;
      if (pw < best) best = pw, j0 = (int)k;
    }
    if (!(best > 0)) {
      std::ostringstream msg;
      msg << "the centre of sphere " << i << " lies inside the exclusion sphere of a neighbour at diameter scale "
          << scale << " (overlapping spheres: use a smaller --diameter-scale)";
      throw DataError(where, msg.str());
    }
    return j0;
  }

  // Adds the cells the cavity reaches, from the home cell of generator j0 outwards, until
  // no face of the cavity leads to a cell not yet built. `root` is the cavity's class of
  // free vertices; `root` < 0 with Outcome::done is a degenerate (empty) cavity.
  Outcome grow_cavity(int j0, double radius, int& root, Cavity& out) {
    cells.clear();
    cell_of.assign(pts.size(), -1);
    add_cell(j0, radius);
    for (;;) {
      build_graph();
      const int start = start_instance(cells[(size_t)cell_of[(size_t)j0]]);
      if (start < 0) {
        root = -1;
        return Outcome::done;
      }
      root = uf.find(start);
      std::vector<int> needed;
      bool more = false;
      double reach = 0;
      for (size_t ci = 0; ci < cells.size(); ++ci) {
        const Cell& c = cells[ci];
        bool touches = false;
        for (const Face& f : c.poly.faces) {
          bool in_cavity = false;
          for (int v : f.loop) in_cavity |= c.inst[(size_t)v] >= 0 && uf.find(c.inst[(size_t)v]) == root;
          if (!in_cavity) continue;
          touches = true;
          if (f.other < 0)
            more = true;
          else if (cell_of[(size_t)f.other] < 0 && std::find(needed.begin(), needed.end(), f.other) == needed.end())
            needed.push_back(f.other);
        }
        if (touches && !c.exact) more = true;
        for (size_t v = 0; v < c.inst.size(); ++v)
          if (c.inst[v] >= 0 && uf.find(c.inst[v]) == root) reach = std::max(reach, inst_pos[(size_t)c.inst[v]].norm());
      }
      out.extent = reach;
      if (reach > extent) return Outcome::open;
      if (more) return Outcome::need_more;
      if (needed.empty()) return Outcome::done;
      for (int k : needed) add_cell(k, radius);
    }
  }

  // Sums the face components of the cavity `root` over its cells.
  void integrate_cavity(int root, Cavity& out) {
    pieces.clear();
    for (size_t ci = 0; ci < cells.size(); ++ci)
      for (const Face& f : cells[ci].poly.faces) face_pieces((int)ci, f);
    out.volume = out.surface = out.surface_moment = 0;
    out.pieces = 0;
    std::vector<char> used(cells.size(), 0);
    for (const Piece& p : pieces) {
      if (uf.find(p.inst) != root) continue;
      const Cell& c = cells[(size_t)p.cell];
      out.volume += p.vol;
      out.surface += c.s2 * p.omega;
      out.surface_moment += c.s * c.s2 * p.omega;
      ++out.pieces;
      used[(size_t)p.cell] = 1;
    }
    out.cells = (int)std::count(used.begin(), used.end(), 1);
    out.status = CavityStatus::closed;
  }

  // One try at the cavity of sphere i with neighbours gathered out to `radius`.
  Outcome attempt(int i, double radius, Cavity& out) {
    gather(i, radius);
    if (pts.empty()) return Outcome::need_more;
    const int j0 = home_cell_generator(i);
    int root = -1;
    const Outcome o = grow_cavity(j0, radius, root, out);
    if (o != Outcome::done) return o;
    if (root < 0) {
      out = Cavity{};
      out.cells = 1;
      return Outcome::done;
    }
    integrate_cavity(root, out);
    return Outcome::done;
  }

  Cavity compute(int i, double rel, double delta) {
    if (i < 0 || (size_t)i >= pos.size()) throw InternalError("free volume of a particle that does not exist");
    scale = req.diameter_scale * (1 + rel), shrink = delta;
    const double s_max = scale * d_max;
    double radius = 3.5 * s_max;
    const double limit = extent + 6 * s_max;
    Cavity c;
    for (;;) {
      const Outcome o = attempt(i, radius, c);
      if (o == Outcome::done) return c;
      if (o == Outcome::open || radius >= limit) {
        c.status = CavityStatus::open;
        c.volume = c.surface = c.surface_moment = kInf;
        return c;
      }
      radius = std::min(limit, radius * 1.6);
    }
  }
};

FreeVolumeCalculator::FreeVolumeCalculator(const Box& box, const Positions& pos, const std::vector<double>& diameter,
                                           const FreeVolumeRequest& request, std::string where)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.box = box, m.pos = pos, m.diameter = diameter, m.req = request, m.where = std::move(where);
  if (pos.size() != diameter.size() || pos.empty()) throw InternalError("free volume: positions and diameters differ");
  if (!(request.diameter_scale > 0) || !std::isfinite(request.diameter_scale))
    throw UsageError("the diameter scale must be a positive number");
  m.d_max = *std::max_element(diameter.begin(), diameter.end());
  const Vec3 w = box.perpendicular_widths();
  m.extent = request.max_extent > 0 ? request.max_extent : 0.5 * w.minCoeff();
}
FreeVolumeCalculator::~FreeVolumeCalculator() = default;
Cavity FreeVolumeCalculator::cavity(int i) { return impl_->compute(i, 0, 0); }
Cavity FreeVolumeCalculator::cavity_scaled(int i, double rel) { return impl_->compute(i, rel, 0); }
Cavity FreeVolumeCalculator::cavity_shrunk(int i, double delta) { return impl_->compute(i, 0, delta); }
double FreeVolumeCalculator::radius_step(double wanted) const {
  // Twice the spacing of doubles at the largest exclusion radius: a multiple of the spacing
  // at every smaller radius, so s - k * unit is exact for every pair.
  const double s_max = impl_->req.diameter_scale * impl_->d_max;
  const double unit = 2 * (std::nextafter(s_max, kInf) - s_max);
  return std::max(1.0, std::round(wanted / unit)) * unit;
}
double FreeVolumeCalculator::max_extent() const { return impl_->extent; }

double non_overlapping_scale(const Box& box, const Positions& pos, const std::vector<double>& diameter) {
  const double ratio = closest_pair_ratio(box, pos, diameter);
  return ratio >= 1 ? 1.0 : ratio * (1 - kOverlapMargin);
}

double closest_pair_ratio(const Box& box, const Positions& pos, const std::vector<double>& diameter) {
  const double d_max = *std::max_element(diameter.begin(), diameter.end()), limit = 1.5;
  CellGrid grid(box, limit * d_max);
  grid.assign(pos);
  double ratio = limit;
  grid.for_each_pair([&](int i, int j, const Int3&, const Vec3&, double r2) {
    ratio = std::min(ratio, std::sqrt(r2) / (0.5 * (diameter[(size_t)i] + diameter[(size_t)j])));
  });
  return ratio;
}

VolumeHistogram::VolumeHistogram(double v_min, double v_max, long per_decade) {
  if (!(v_min > 0) || !(v_max > v_min) || per_decade < 1)
    throw UsageError("the free-volume bins need 0 < --vf-min < --vf-max and --per-decade >= 1");
  const double n_bins = std::ceil(std::log10(v_max / v_min) * (double)per_decade - 1e-9);
  if (!(n_bins <= kMaxVolumeBins))
    throw UsageError("--vf-min " + num(v_min) + " .. --vf-max " + num(v_max) + " at --per-decade " +
                     std::to_string(per_decade) + " is " + num(n_bins) + " bins: more than " + num(kMaxVolumeBins));
  const int bins = (int)n_bins;
  for (int k = 0; k < bins; ++k) {
    lo.push_back(v_min * std::pow(10.0, (double)k / per_decade));
    hi.push_back(v_min * std::pow(10.0, (double)(k + 1) / per_decade));
  }
}

void VolumeHistogram::add_sample(const std::vector<Cavity>& cavities) {
  std::vector<double> count(lo.size(), 0.0);
  long n_below = 0, n_above = 0;
  const double log_lo = std::log10(lo.front());
  const double per = (double)lo.size() / std::log10(hi.back() / lo.front());
  for (const Cavity& c : cavities) {
    if (c.status != CavityStatus::closed) continue;
    if (c.volume < lo.front()) {
      ++n_below;
      continue;
    }
    long k = (long)std::floor((std::log10(c.volume) - log_lo) * per);
    if (k >= (long)lo.size()) {
      ++n_above;
      continue;
    }
    k = std::max(0L, k);
    count[(size_t)k] += 1;
  }
  for (size_t k = 0; k < count.size(); ++k) count[k] /= (double)cavities.size() * (hi[k] - lo[k]);
  density.push_back(std::move(count));
  below.push_back(n_below), above.push_back(n_above);
}

std::vector<Estimate> VolumeHistogram::mean_density() const {
  std::vector<Estimate> out;
  for (size_t b = 0; b < lo.size(); ++b) {
    std::vector<double> col;
    for (const auto& s : density) col.push_back(s[b]);
    out.push_back(estimate(col));
  }
  return out;
}
long VolumeHistogram::total_below() const { return std::accumulate(below.begin(), below.end(), 0L); }
long VolumeHistogram::total_above() const { return std::accumulate(above.begin(), above.end(), 0L); }

double frame_diameter_scale(double closest, double requested, bool refuse_overlaps, const std::string& where) {
  if (!(closest > 0)) throw DataError(where, "two sphere centres are at the same place (distance 0)");
  const double safe = closest >= 1 ? 1.0 : closest * (1 - kOverlapMargin);
  if (safe < 1 && refuse_overlaps)
    throw DataError(where, "spheres overlap (closest pair at " + num(closest) +
                               " of contact); --overlaps shrink would scale the exclusion diameters");
  const double scale = requested > 0 ? requested : safe;
  if (scale >= closest)
    throw DataError(where, "--diameter-scale " + num(scale) +
                               " puts a sphere centre inside its neighbour's exclusion sphere (closest pair at " +
                               num(closest) + " of contact)");
  return scale;
}

CavityCheck check_cavity(FreeVolumeCalculator& calc, int i, const Cavity& c) {
  CavityCheck out;
  if (c.status != CavityStatus::closed || !(c.volume > 0)) return out;
  // One-sided (second order) in the shrinking direction: enlarged spheres could reach the
  // centres of the closest pairs, whose gaps in jammed packings are ~1e-12. The radii are
  // shrunk by a multiple of the spacing of doubles at the largest radius (radius_step), so
  // that every shrunk radius is exact (a step of 1e-14 on radii of 1 that rounding moved by
  // 1e-16 would be a 1e-2 error by itself), and for equal spheres the power cells do not move
  // with the radii: the three evaluations share their vertices' rounding. What is left is
  // truncation, ~2.5 t^2 for a step t of the cavity size; where even the smallest step
  // (two spacings of doubles) is too large for kResolvableCheck, the cavity is unresolved.
  const double size = std::cbrt(c.volume);
  const double t_min = calc.radius_step(0) / size;
  if (2.5 * t_min * t_min > kResolvableCheck) {
    out.outcome = CheckOutcome::unresolved;
    return out;
  }
  double last_delta = 0;
  for (int k = 0; k <= kCheckRetries; ++k) {
    const double delta = calc.radius_step(kCheckStep * std::pow(10.0, -k) * size);
    if (delta == last_delta) break;  // at the spacing of doubles: no smaller step exists
    last_delta = delta;
    const Cavity m1 = calc.cavity_shrunk(i, delta), m2 = calc.cavity_shrunk(i, 2 * delta);
    if (m1.status != CavityStatus::closed || m2.status != CavityStatus::closed) continue;  // a window to open space
    // The three on one smooth branch: the second difference small beside the first (for a
    // smooth v_f, d2 / d1 = 1 + O(t); a jump between either pair of evaluations makes it
    // ~0 or >> 1). A change of the cells or face pieces the cavity touches is no test: a
    // cavity grows into a neighbouring cell continuously (a cage at P = 1e12 does so within
    // two spacings of doubles).
    const double d1 = m1.volume - c.volume, d2 = m2.volume - m1.volume;
    if (!(d1 > 0) || !(std::abs(d2 / d1 - 1) < kSmoothBranch)) continue;
    // d v / d s = -s_f for every exclusion radius s
    const double dv = (-3 * c.volume + 4 * m1.volume - m2.volume) / (2 * delta);
    out.outcome = CheckOutcome::checked, out.step = delta;
    out.error = std::abs(dv - c.surface) / c.surface;
    return out;
  }
  out.outcome = CheckOutcome::at_transition;
  return out;
}

FreeVolumeFrame analyse_free_volumes(FreeVolumeCalculator& calc, const std::vector<int>& selection, long checks,
                                     double exclusion_diameter, FreeVolumeCalculator* translated) {
  FreeVolumeFrame fr;
  double sum_v = 0, sum_s = 0, sum_ratio = 0;
  for (int i : selection) {
    fr.cavities.push_back(calc.cavity(i));
    const Cavity& c = fr.cavities.back();
    if (c.status != CavityStatus::closed) continue;
    ++fr.closed, fr.cells += c.cells;
    sum_v += c.volume, sum_s += c.surface;
    if (c.volume > 0) sum_ratio += c.surface_moment / c.volume;
  }
  if (fr.closed) {
    fr.mean_volume = sum_v / (double)fr.closed;
    fr.mean_surface = sum_s / (double)fr.closed;
    fr.mean_ratio = sum_ratio / (double)fr.closed;
  }
  // s_f against -dv_f/dsigma on a spread of closed cavities (check_cavity).
  const long m = (long)selection.size();
  for (long q = 0, done = 0; q < m && done < checks; ++q) {
    const size_t pick = (size_t)((q * 7919) % m);
    const int i = selection[pick];
    const Cavity& c = fr.cavities[pick];
    if (c.status != CavityStatus::closed || !(c.volume > 0)) continue;
    const CavityCheck check = check_cavity(calc, i, c);
    if (check.outcome == CheckOutcome::open) continue;
    ++done;
    if (check.outcome == CheckOutcome::at_transition) {
      ++fr.at_transition;
      continue;
    }
    if (check.outcome == CheckOutcome::unresolved)
      ++fr.unresolved;
    else if (!std::isnan(fr.check_error) && !(check.error <= fr.check_error))  // NaN is the worst
      fr.check_error = check.error, fr.check_worst = i;
    if (translated) {
      // A copy whose rounding puts a centre on a neighbour's exclusion sphere (pairs within
      // 1e-16 of contact) has no cavity: v_f is then not determined by the data.
      double change = kInf;
      try {
        const Cavity ct = translated->cavity(i);
        if (ct.status == CavityStatus::closed) change = std::abs(ct.volume / c.volume - 1);
      } catch (const DataError&) {
      }
      if (!std::isnan(fr.translation_error) && !(change <= fr.translation_error))
        fr.translation_error = change, fr.translation_worst = i;
    }
    if (check.outcome == CheckOutcome::checked) ++fr.checked;
  }
  return fr;
}

std::vector<int> parse_selection(const std::string& text, int n) {
  std::vector<int> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    const size_t dash = item.find('-', 1);
    long lo, hi;
    try {
      size_t used = 0;
      lo = std::stol(item.substr(0, dash), &used);
      hi = dash == std::string::npos ? lo : std::stol(item.substr(dash + 1));
    } catch (const std::exception&) {
      throw UsageError("--select takes indices and ranges like 0-9,15, not '" + text + "'");
    }
    if (lo < 0 || hi < lo || hi >= n)
      throw UsageError("--select range '" + item + "' is outside the particles 0.." + std::to_string(n - 1));
    for (long k = lo; k <= hi; ++k) out.push_back((int)k);
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  if (out.empty()) throw UsageError("--select is empty");
  return out;
}

}  // namespace sj
