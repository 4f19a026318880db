#include "bond_order.hpp"

#include <cmath>
#include <complex>
#include <vector>

#include "errors.hpp"
#include "neighbors.hpp"

namespace sj {

namespace {
// Normalised associated Legendre functions K_lm P_lm(x) for m = 0..l (standard
// recurrences; the Condon-Shortley phase cancels in |Q_lm|).
void legendre(int l, double x, std::vector<double>& out) {
  out.assign((size_t)l + 1, 0.0);
  const double s = std::sqrt(std::max(0.0, 1 - x * x));
  for (int m = 0; m <= l; ++m) {
    // P_mm, then up to P_lm.
    double pmm = 1;
    for (int k = 1; k <= m; ++k) pmm *= -(2 * k - 1) * s;
    double p = pmm;
    if (l > m) {
      double pm1 = x * (2 * m + 1) * pmm, pm2 = pmm;
      p = pm1;
      for (int ll = m + 2; ll <= l; ++ll) {
        p = (x * (2 * ll - 1) * pm1 - (ll + m - 1) * pm2) / (ll - m);
        pm2 = pm1, pm1 = p;
      }
    }
    double ratio = 1;  // (l - m)! / (l + m)!
    for (int k = l - m + 1; k <= l + m; ++k) ratio /= k;
    out[(size_t)m] = std::sqrt((2 * l + 1) / (4 * M_PI) * ratio) * p;
  }
}
}  // namespace

BondOrder global_bond_order(const Box& box, const Positions& pos, double cutoff, int l) {
  if (l < 0 || l > 12) throw UsageError("bond order l must be in 0..12");
  std::vector<std::complex<double>> sum((size_t)l + 1, 0.0);
  std::vector<double> plm;
  long bonds = 0;
  CellGrid grid(box, cutoff);
  grid.assign(pos);
  grid.for_each_pair([&](int, int, const Int3&, const Vec3& d, double r2) {
    const double r = std::sqrt(r2);
    if (r == 0) return;
    legendre(l, d[2] / r, plm);
    const double phi = std::atan2(d[1], d[0]);
    for (int m = 0; m <= l; ++m) sum[(size_t)m] += plm[(size_t)m] * std::polar(1.0, m * phi);
    ++bonds;
  });
  if (bonds == 0) return {0.0, 0};
  // Y_l,-m = (-1)^m conj(Y_lm): |Q_l,-m| = |Q_lm|, so m > 0 counts twice.
  double total = std::norm(sum[0]);
  for (int m = 1; m <= l; ++m) total += 2 * std::norm(sum[(size_t)m]);
  return {std::sqrt(4 * M_PI / (2 * l + 1) * total) / (double)bonds, bonds};
}

std::vector<double> local_bond_order(const Box& box, const Positions& pos, double cutoff, int l) {
  if (l < 0 || l > 12) throw UsageError("bond order l must be in 0..12");
  const size_t n = pos.size();
  std::vector<std::complex<double>> sum(n * ((size_t)l + 1), 0.0);
  std::vector<long> bonds(n, 0);
  std::vector<double> plm;
  CellGrid grid(box, cutoff);
  grid.assign(pos);
  grid.for_each_pair([&](int i, int j, const Int3&, const Vec3& d, double r2) {
    const double r = std::sqrt(r2);
    if (r == 0) return;
    legendre(l, d[2] / r, plm);
    const double phi = std::atan2(d[1], d[0]);
    // Seen from j the bond is -d: Y_lm(-u) = (-1)^l Y_lm(u).
    const double parity = (l % 2 == 0) ? 1.0 : -1.0;
    for (int m = 0; m <= l; ++m) {
      const std::complex<double> y = plm[(size_t)m] * std::polar(1.0, m * phi);
      sum[(size_t)i * ((size_t)l + 1) + (size_t)m] += y;
      sum[(size_t)j * ((size_t)l + 1) + (size_t)m] += parity * y;
    }
    ++bonds[(size_t)i], ++bonds[(size_t)j];
  });
  std::vector<double> q(n, std::nan(""));
  for (size_t i = 0; i < n; ++i) {
    if (bonds[i] == 0) continue;
    const std::complex<double>* s = &sum[i * ((size_t)l + 1)];
    double total = std::norm(s[0]);
    for (int m = 1; m <= l; ++m) total += 2 * std::norm(s[m]);
    q[i] = std::sqrt(4 * M_PI / (2 * l + 1) * total) / (double)bonds[i];
  }
  return q;
}

}  // namespace sj
