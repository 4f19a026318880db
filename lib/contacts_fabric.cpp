#include "contacts_fabric.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "bond_order.hpp"
#include "errors.hpp"
#include "neighbors.hpp"
#include "stats.hpp"

namespace sj {

std::vector<Contact> find_contacts(const Box& box, const Positions& pos, const std::vector<double>& diameter,
                                   double tol) {
  if (!(tol >= 0) || !std::isfinite(tol)) throw UsageError("the contact tolerance must be finite and >= 0");
  if (diameter.size() != pos.size()) throw InternalError("find_contacts: diameters and positions differ in size");
  std::vector<Contact> out;
  if (pos.empty()) return out;
  const double d_max = *std::max_element(diameter.begin(), diameter.end());
  // Size sanity before the search: the contacts are stored, ~N^2 (4 pi / 3) rc^3 / (2 V) of
  // them, and the image stencil grows as (rc / width)^3.
  const double rc = d_max + tol, n = (double)pos.size();
  const double pairs = n * n * 4 * M_PI / 3 * rc * rc * rc / (2 * box.volume());
  if (!(pairs <= kMaxContactPairs) || !(rc <= 100 * box.perpendicular_widths().minCoeff()))
    throw UsageError("--tol " + num(tol) + ": contacts out to d + tol = " + num(rc) + " in a box " +
                     num(box.perpendicular_widths().minCoeff()) + " wide would be ~" + num(std::round(pairs)) +
                     " pairs (at most " + num(kMaxContactPairs) + "): the tolerance is far beyond contact");
  CellGrid grid(box, rc);
  grid.assign(pos);
  grid.for_each_pair([&](int i, int j, const Int3& shift, const Vec3& d, double r2) {
    const double contact = 0.5 * (diameter[(size_t)i] + diameter[(size_t)j]);
    const double r = std::sqrt(r2);
    if (r < contact + tol && r > 0) out.push_back({i, j, shift, d / r, r - contact});
  });
  return out;
}

std::vector<int> contact_numbers(int n, const std::vector<Contact>& contacts) {
  std::vector<int> z((size_t)n, 0);
  for (const Contact& c : contacts) ++z[(size_t)c.i], ++z[(size_t)c.j];
  return z;
}

bool in_one_half_space(const std::vector<Vec3>& u, double eps) {
  const size_t k = u.size();
  if (k < 4) return true;
  // The cone {n : n.u >= 0 for all u} is {0} exactly when the sphere is caged. If the
  // directions span only a plane, its normal lies in the cone. Otherwise the cone is
  // pointed, and if it is not {0} it has an extreme ray where two constraints are
  // active: n = +-(u_a x u_b) for some pair. k is small (<= 12 or so): try them all.
  bool spans_space = false;
  for (size_t a = 0; a < k && !spans_space; ++a)
    for (size_t b = a + 1; b < k && !spans_space; ++b) {
      const Vec3 c = u[a].cross(u[b]);
      for (size_t e = b + 1; e < k; ++e)
        if (std::fabs(c.dot(u[e])) > eps) {
          spans_space = true;
          break;
        }
    }
  if (!spans_space) return true;
  for (size_t a = 0; a < k; ++a)
    for (size_t b = a + 1; b < k; ++b) {
      Vec3 n = u[a].cross(u[b]);
      const double len = n.norm();
      if (len < eps) continue;
      n /= len;
      for (double sign : {1.0, -1.0}) {
        bool all = true;
        for (size_t e = 0; e < k && all; ++e) all = sign * n.dot(u[e]) >= -eps;
        if (all) return true;
      }
    }
  return false;
}

RattlerRule parse_rattler_rule(const std::string& name) {
  if (name == "iterative") return RattlerRule::iterative;
  if (name == "table1") return RattlerRule::table1;
  throw UsageError("unknown rattler rule '" + name + "' (iterative or table1)");
}

Rattlers find_rattlers(int n, const std::vector<Contact>& contacts, RattlerRule rule) {
  Rattlers r;
  r.is_rattler.assign((size_t)n, 0);
  if (rule == RattlerRule::table1) {
    const std::vector<int> z = contact_numbers(n, contacts);
    for (int i = 0; i < n; ++i) r.is_rattler[(size_t)i] = z[(size_t)i] <= 3;
    r.count = std::count(r.is_rattler.begin(), r.is_rattler.end(), 1);
    r.passes = 1;
    return r;
  }
  // Contact directions seen from each sphere, with the partner (a self-image contact
  // appears twice, once each way).
  std::vector<std::vector<std::pair<int, Vec3>>> seen((size_t)n);
  for (const Contact& c : contacts) {
    seen[(size_t)c.i].push_back({c.j, c.u});
    seen[(size_t)c.j].push_back({c.i, -c.u});
  }
  // Test everyone once, then only the neighbours of spheres removed in the last pass.
  std::vector<int> candidates((size_t)n);
  std::iota(candidates.begin(), candidates.end(), 0);
  std::vector<Vec3> dirs;
  std::vector<char> queued((size_t)n, 0);
  while (!candidates.empty()) {
    std::vector<int> removed;
    for (int i : candidates) {
      if (r.is_rattler[(size_t)i]) continue;
      dirs.clear();
      for (const auto& [j, u] : seen[(size_t)i])
        if (!r.is_rattler[(size_t)j]) dirs.push_back(u);
      if (in_one_half_space(dirs)) removed.push_back(i);
    }
    // Remove after the pass, so a pass does not depend on the order spheres are tested.
    for (int i : removed) r.is_rattler[(size_t)i] = 1;
    r.count += (long)removed.size();
    ++r.passes;
    candidates.clear();
    std::fill(queued.begin(), queued.end(), 0);
    for (int i : removed)
      for (const auto& pr : seen[(size_t)i]) {
        const int j = pr.first;
        if (!r.is_rattler[(size_t)j] && !queued[(size_t)j]) queued[(size_t)j] = 1, candidates.push_back(j);
      }
  }
  return r;
}

Fabric fabric_of(const Mat3& tensor) {
  Fabric f;
  f.tensor = tensor;
  Eigen::SelfAdjointEigenSolver<Mat3> solver(tensor);
  // Eigen sorts ascending; we report C1 >= C2 >= C3.
  for (int k = 0; k < 3; ++k) {
    f.eigenvalues[k] = solver.eigenvalues()[2 - k];
    f.directions.col(k) = solver.eigenvectors().col(2 - k);
  }
  const double trace = f.eigenvalues.sum();
  f.anisotropy = trace > 0 ? (f.eigenvalues[0] - f.eigenvalues[2]) / trace : 0;
  return f;
}

Fabric fabric_tensor(int n, const std::vector<Contact>& contacts) {
  Mat3 t = Mat3::Zero();
  for (const Contact& c : contacts) t += 2 * c.u * c.u.transpose();  // u and -u give the same u u^T
  return fabric_of(n > 0 ? Mat3(t / (double)n) : t);
}

ContactAnalysis analyse_contacts(const Box& box, const Positions& pos, const std::vector<double>& diameter, double tol,
                                 RattlerRule rule, double q6_cutoff, bool local_q6) {
  ContactAnalysis a;
  const int n = (int)pos.size();
  a.n = n;
  const std::vector<Contact> contacts = find_contacts(box, pos, diameter, tol);
  a.contacts = (long)contacts.size();
  a.z = n > 0 ? 2.0 * (double)contacts.size() / n : 0;
  const std::vector<int> z = contact_numbers(n, contacts);
  const int z_max = z.empty() ? 0 : *std::max_element(z.begin(), z.end());
  a.distribution.assign((size_t)z_max + 1, 0.0);
  for (int zi : z) a.distribution[(size_t)zi] += 1.0 / n;

  a.rule = rule;
  a.rattlers = find_rattlers(n, contacts, rule);
  a.rattler_fraction = (double)a.rattlers.count / n;
  const long kept = n - a.rattlers.count;
  a.z_non_rattler = std::numeric_limits<double>::quiet_NaN();  // undefined when all rattle
  if (kept > 0) {
    double sum = 0;
    if (rule == RattlerRule::iterative) {
      for (const Contact& c : contacts)
        if (!a.rattlers.is_rattler[(size_t)c.i] && !a.rattlers.is_rattler[(size_t)c.j]) sum += 2;
    } else {
      for (int i = 0; i < n; ++i)
        if (!a.rattlers.is_rattler[(size_t)i]) sum += z[(size_t)i];
    }
    a.z_non_rattler = sum / (double)kept;
  }

  const double mean_d = std::accumulate(diameter.begin(), diameter.end(), 0.0) / std::max(1, n);
  a.q6_cutoff = q6_cutoff > 0 ? q6_cutoff : mean_d + tol;
  const BondOrder q = global_bond_order(box, pos, a.q6_cutoff, 6);
  a.q6 = q.q, a.q6_bonds = q.bonds;
  if (local_q6) {
    double sum = 0;
    long count = 0;
    for (double qi : local_bond_order(box, pos, a.q6_cutoff, 6))
      if (!std::isnan(qi)) sum += qi, ++count;
    if (count > 0) a.q6_local = sum / (double)count;
  }
  a.fabric = fabric_tensor(n, contacts);
  return a;
}

}  // namespace sj
