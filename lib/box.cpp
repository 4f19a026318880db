#include "box.hpp"

#include <cmath>
#include <sstream>

#include "errors.hpp"

namespace sj {

Box::Box(double lx, double ly, double lz, double xy, double xz, double yz)
    : lx_(lx), ly_(ly), lz_(lz), xy_(xy), xz_(xz), yz_(yz) {
  for (double v : {lx, ly, lz, xy, xz, yz})
    if (!std::isfinite(v)) throw DataError("", "box has a non-finite length or tilt");
  if (!(lx > 0 && ly > 0 && lz > 0)) throw DataError("", "box lengths must be positive");
  strain_ = xz_ / lz_;
  update_matrices();
}

Box Box::from_edges(const Mat3& rows, const std::string& where) {
  for (int i = 0; i < 9; ++i)
    if (!std::isfinite(rows.data()[i])) throw DataError(where, "box edges contain NaN or infinity");
  const double scale = rows.cwiseAbs().maxCoeff();
  // Restricted triclinic: a along x, b in the xy plane.
  if (std::abs(rows(0, 1)) > 1e-12 * scale || std::abs(rows(0, 2)) > 1e-12 * scale ||
      std::abs(rows(1, 2)) > 1e-12 * scale)
    throw DataError(where, "box is not restricted triclinic (a along x, b in the xy plane)");
  try {
    return Box(rows(0, 0), rows(1, 1), rows(2, 2), rows(1, 0), rows(2, 0), rows(2, 1));
  } catch (const Error& e) {
    throw DataError(where, e.what());
  }
}

void Box::update_matrices() {
  h_ << lx_, xy_, xz_, 0, ly_, yz_, 0, 0, lz_;
  // Exact inverse of an upper-triangular matrix.
  h_inv_ << 1 / lx_, -xy_ / (lx_ * ly_), (xy_ * yz_ - ly_ * xz_) / (lx_ * ly_ * lz_), 0, 1 / ly_, -yz_ / (ly_ * lz_), 0,
      0, 1 / lz_;
}

void Box::set_shear_strain(double gamma) {
  if (!std::isfinite(gamma)) throw UsageError("shear strain must be finite");
  strain_ = gamma;
  const double tilt = gamma * lz_;
  // Reduce from the exact tilt each time: no accumulation of round-off over many steps.
  // xy shifts c along a only when yz images are reduced too; for the paper's pure xz
  // shear (xy = yz = 0) this is the whole story.
  xz_ = tilt - lx_ * std::nearbyint(tilt / lx_);
  update_matrices();
}

bool Box::attach_shear_strain(double gamma) {
  if (!std::isfinite(gamma)) return false;
  const double flips = (gamma * lz_ - xz_) / lx_;
  if (std::abs(flips - std::nearbyint(flips)) > 1e-9 * std::max(1.0, std::abs(flips))) return false;
  strain_ = gamma;
  return true;
}

Vec3 Box::perpendicular_widths() const {
  const Vec3 a = h_.col(0), b = h_.col(1), c = h_.col(2);
  const double v = volume();
  return {v / b.cross(c).norm(), v / c.cross(a).norm(), v / a.cross(b).norm()};
}

Vec3 Box::wrap_if_outside(const Vec3& r) const {
  const Vec3 s = h_inv_ * r;
  for (int k = 0; k < 3; ++k)
    if (!(s[k] >= 0 && s[k] < 1)) return wrap(r);
  return r;
}

Vec3 Box::wrap(const Vec3& r) const {
  Vec3 s = h_inv_ * r;
  for (int k = 0; k < 3; ++k) {
    s[k] -= std::floor(s[k]);
    if (s[k] >= 1.0) s[k] = 0.0;  // -1e-17 - floor(-1e-17) rounds to 1.0
  }
  return h_ * s;
}

Box Box::reduced() const {
  Box r = *this;
  // c -= round(yz/ly) b, then c -= round(xz/lx) a, then b -= round(xy/lx) a.
  const double ny = std::nearbyint(r.yz_ / r.ly_);
  r.yz_ -= ny * r.ly_;
  r.xz_ -= ny * r.xy_;
  r.xz_ -= std::nearbyint(r.xz_ / r.lx_) * r.lx_;
  r.xy_ -= std::nearbyint(r.xy_ / r.lx_) * r.lx_;
  r.update_matrices();
  return r;
}

bool Box::is_reduced() const {
  return std::abs(xy_) <= 0.5 * lx_ && std::abs(xz_) <= 0.5 * lx_ && std::abs(yz_) <= 0.5 * ly_;
}

Vec3 Box::minimum_image(const Vec3& d) const {
  const Box& b = is_reduced() ? *this : reduced();
  Vec3 s = b.h_inv_ * d;
  for (int k = 0; k < 3; ++k) s[k] -= std::nearbyint(s[k]);
  Vec3 best = b.h_ * s;
  if (b.is_orthorhombic()) return best;
  double best2 = best.squaredNorm();
  const Vec3 base = best;
  for (int i = -1; i <= 1; ++i)
    for (int j = -1; j <= 1; ++j)
      for (int k = -1; k <= 1; ++k) {
        if (i == 0 && j == 0 && k == 0) continue;
        const Vec3 t = base + b.image(Int3(i, j, k));
        const double t2 = t.squaredNorm();
        if (t2 < best2) best2 = t2, best = t;
      }
  return best;
}

void affine_shear(Positions& x, double dgamma) {
  for (Vec3& r : x) r[0] += dgamma * r[2];
}

}  // namespace sj
