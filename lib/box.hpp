// The periodic simulation cell: cubic, orthorhombic or restricted triclinic.
//
// Convention (LAMMPS / H5MD rows): box vectors a = (lx, 0, 0), b = (xy, ly, 0),
// c = (xz, yz, lz). The paper shears in xz: a Lees-Edwards box at shear strain gamma is
// the triclinic box with tilt xz = gamma * lz, reduced into [-lx/2, lx/2] ("box flip").
//
// Strain is kept as a number, never as accumulated tilt: set_shear_strain(gamma)
// recomputes the tilt from gamma, so a million steps of 5e-12 do not drift. Tilt is a
// length (as in LAMMPS and Voro++), not a factor (as in HOOMD): see tilt_factor().
#pragma once
#include <string>

#include "vec.hpp"

namespace sj {

class Box {
 public:
  Box() = default;
  static Box cubic(double l) { return Box(l, l, l); }
  // Restricted triclinic; tilts are lengths. Throws DataError on a degenerate box.
  Box(double lx, double ly, double lz, double xy = 0, double xz = 0, double yz = 0);
  // From the 3x3 H5MD `edges` matrix whose rows are the box vectors.
  static Box from_edges(const Mat3& rows, const std::string& where);

  double lx() const { return lx_; }
  double ly() const { return ly_; }
  double lz() const { return lz_; }
  double xy() const { return xy_; }
  double xz() const { return xz_; }
  double yz() const { return yz_; }
  double volume() const { return lx_ * ly_ * lz_; }
  bool is_orthorhombic() const { return xy_ == 0 && xz_ == 0 && yz_ == 0; }

  // Exact shear-strain bookkeeping for simple shear in xz (x velocity grows with z).
  double shear_strain() const { return strain_; }
  void set_shear_strain(double gamma);
  // Record gamma as the strain of this box without touching its tilt; false (and no
  // change) unless xz equals gamma * lz up to a whole number of box flips.
  bool attach_shear_strain(double gamma);
  // Tilt as a dimensionless factor xz / lz (HOOMD's convention), for export.
  double tilt_factor_xz() const { return xz_ / lz_; }

  // Columns are the box vectors: r = H s with s the fractional coordinates.
  const Mat3& h() const { return h_; }
  const Mat3& h_inv() const { return h_inv_; }
  Mat3 edges() const { return h_.transpose(); }  // rows are box vectors (H5MD)
  Vec3 fractional(const Vec3& r) const { return h_inv_ * r; }
  Vec3 cartesian(const Vec3& s) const { return h_ * s; }
  // The lattice vector H n for integer n (cheap: H is upper triangular).
  Vec3 image(const Int3& n) const {
    return {lx_ * n[0] + xy_ * n[1] + xz_ * n[2], ly_ * n[1] + yz_ * n[2], lz_ * n[2]};
  }

  // Distance between opposite faces along each fractional axis (the largest sphere
  // of diameter w fits; cell lists need cell widths >= cutoff in these terms).
  Vec3 perpendicular_widths() const;

  // Position mapped into the primary cell, fractional coordinates in [0, 1).
  Vec3 wrap(const Vec3& r) const;
  // r itself when it is already inside the primary cell, else wrap(r): wrapping is not
  // bit-idempotent (H (H^-1 r) != r in the last bits), so a position read from a file that is
  // inside stays exactly as written (the LAMMPS and GSD readers).
  Vec3 wrap_if_outside(const Vec3& r) const;
  // Shortest periodic image of a displacement. Valid at any tilt: it works in the
  // reduced lattice basis and checks the 27 images around the rounded one.
  Vec3 minimum_image(const Vec3& d) const;

  // Lattice reduction ("box flip"): the same lattice with every tilt in [-l/2, l/2].
  // Positions stay valid; every physical result is unchanged. Keeps shear_strain().
  Box reduced() const;
  bool is_reduced() const;

 private:
  void update_matrices();
  double lx_ = 1, ly_ = 1, lz_ = 1, xy_ = 0, xz_ = 0, yz_ = 0;
  double strain_ = 0;
  Mat3 h_ = Mat3::Identity(), h_inv_ = Mat3::Identity();
};

// The affine displacement of a shear step in xz (x velocity grows with z): x += dgamma z
// for every position, unwrapped. The box follows with set_shear_strain(strain + dgamma).
void affine_shear(Positions& x, double dgamma);

}  // namespace sj
