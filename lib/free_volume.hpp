// Exact free volumes and free surfaces of spheres (Sastry, Corti, Debenedetti & Stillinger,
// Phys. Rev. E 56, 5524 (1997); as used by Maiti & Sastry, J. Chem. Phys. 141, 044510).
//
// The free volume v_f of sphere i is the volume of the cavity: the connected region that
// i's centre can reach while every other sphere stays fixed, i.e. the component containing
// r_i of the space outside the exclusion spheres B_j of radius s_j = scale (d_i + d_j)/2
// around every other centre (and every periodic image; i's own images move with i, so they
// exclude nothing). The free surface s_f is the area of that cavity's boundary.
//
// Method (no grid, no sampling; closed forms, floating point only):
//  1. The power diagram of the other centres (weights s_j^2; the Voronoi diagram for equal
//     spheres), built locally around r_i with explicit periodic images: each cell is a
//     convex polyhedron cut from a cube by the radical planes of nearer and nearer
//     centres until no farther centre can cut it (the security radius of Voro++).
//  2. Inside cell j only B_j can cover a point, so free space there is cell minus one ball.
//     Free space retracts, cell by cell, onto the free part of the diagram's skeleton
//     (push a point radially away from r_j to a face, away from the foot within the face to
//     an edge, along the edge to a vertex): its components are the classes of free
//     vertices joined by edges that the ball does not cut. The cavity is the class reached
//     by that radial push from r_i. Vertex instances of different cells are identified by
//     position (within 1e-11 of the largest exclusion diameter).
//  3. Each cell is a union of cones from r_j over its faces. The free part of the cone over
//     a face component A (face minus the disc where B_j meets the face plane) has volume
//     int_A (h/3)(1 - s^3/rho^3) dA and sphere area s^2 Omega(A), with h the distance of the
//     face plane from r_j and rho = |y - r_j|. The boundary of A is made of straight pieces
//     and arcs; both integrals are fans of triangles from a vertex of A (closed form: area
//     and van Oosterom-Strackee solid angle) plus circular segments (closed form, or an
//     analytic one-dimensional integral by Gauss-Legendre for thin segments). The fan starts
//     at a vertex of A, so tiny cavities (near-jammed packings, gaps 1e-9) are computed from
//     small differences, not as a difference of cell-sized numbers; tiny triangles, where
//     the closed form would cancel, use a product Gauss rule whose error is below 1e-20.
//  4. A cavity that reaches farther than `max_extent` from r_i is reported open (in a
//     periodic box, with the default half the smallest box width: it percolates), never
//     as a number.
//
// Works at any tilt: neighbours come from CellGrid with image shifts. Polydisperse spheres
// are supported as long as every centre lies inside its own power cell (always true for
// equal spheres); otherwise NotDoneError.
#pragma once
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "box.hpp"
#include "stats.hpp"
#include "vec.hpp"

namespace sj {

struct FreeVolumeRequest {
  // Exclusion radius between i and j: s_ij = diameter_scale * (d_i + d_j) / 2.
  double diameter_scale = 1.0;
  // Cavities reaching farther than this from r_i are open; <= 0 means half the smallest
  // perpendicular box width (then "open" means percolating through the periodic box).
  double max_extent = 0;
};

enum class CavityStatus { closed, open };

struct Cavity {
  CavityStatus status = CavityStatus::closed;
  double volume = 0;          // v_f (infinite when open)
  double surface = 0;         // s_f (infinite when open)
  double surface_moment = 0;  // sum over boundary patches of s_j * area_j; = sigma s_f for equal spheres
  int cells = 0;              // power cells the cavity touches
  int pieces = 0;             // face components summed
  double extent = 0;          // largest distance from r_i of a power-diagram vertex in the cavity
                              // (a lower bound on the cavity's reach; what `max_extent` tests)
};

// Computes cavities of one configuration. Not thread safe (keeps scratch buffers).
class FreeVolumeCalculator {
 public:
  // Throws DataError (where) when some sphere's centre is inside another's exclusion sphere
  // at this scale; NotDoneError for polydispersity the power diagram cannot handle.
  FreeVolumeCalculator(const Box& box, const Positions& pos, const std::vector<double>& diameter,
                       const FreeVolumeRequest& request, std::string where = "");
  ~FreeVolumeCalculator();
  FreeVolumeCalculator(const FreeVolumeCalculator&) = delete;
  FreeVolumeCalculator& operator=(const FreeVolumeCalculator&) = delete;

  Cavity cavity(int i);
  // The same cavity with every exclusion radius multiplied by (1 + rel): for s_f against
  // -dv_f/dsigma. rel must keep the scaled spheres from overlapping a centre.
  Cavity cavity_scaled(int i, double rel);
  // The same cavity with every exclusion radius reduced by delta (the derivative check:
  // s_f = -dv_f/ds). Pass a delta from radius_step, which makes every reduced radius exact.
  Cavity cavity_shrunk(int i, double delta);
  // `wanted` rounded to a positive multiple of the spacing of doubles at the largest
  // exclusion radius.
  double radius_step(double wanted) const;
  double max_extent() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;  // unique_ptr: nothing leaks when the constructor throws
};

// The largest diameter_scale <= 1 at which no centre lies inside another's exclusion
// sphere: 1 when the spheres do not overlap, else just below the smallest r_ij/((d_i+d_j)/2)
// (soft-sphere states: the closest pair keeps a relative gap of 1e-9).
double non_overlapping_scale(const Box& box, const Positions& pos, const std::vector<double>& diameter);
// The smallest r_ij / ((d_i + d_j)/2) over all pairs, at most 1.5.
double closest_pair_ratio(const Box& box, const Positions& pos, const std::vector<double>& diameter);
constexpr double kOverlapMargin = 1e-9;

// Log-binned distribution of v_f, one sample per configuration, reduced to means with
// standard errors. Densities are per particle: P(v) = count / (N dv), so open cavities
// (and unselected particles) are the missing probability.
constexpr double kMaxVolumeBins = 1e6;
struct VolumeHistogram {
  // UsageError (naming the options, with the numbers) for more than kMaxVolumeBins bins.
  VolumeHistogram(double v_min, double v_max, long per_decade);
  void add_sample(const std::vector<Cavity>& cavities);
  std::vector<double> lo, hi;                // bin edges
  std::vector<std::vector<double>> density;  // per sample, per bin
  std::vector<long> below, above;            // closed cavities outside the range, per sample
  // Per bin: the mean density over the samples with its standard error.
  std::vector<Estimate> mean_density() const;
  long total_below() const;
  long total_above() const;
};

// The exclusion-diameter scale of one frame whose closest pair sits at `closest` of contact
// (closest_pair_ratio): `requested` when > 0, else 1 for spheres that do not overlap and
// just below the closest pair (kOverlapMargin) for spheres that do. DataError (where) when
// the spheres overlap and `refuse_overlaps`, or when the scale puts a centre inside its
// neighbour's exclusion sphere.
double frame_diameter_scale(double closest, double requested, bool refuse_overlaps, const std::string& where);

// The free-volume analysis of one frame: the cavities of the selected spheres, the means
// over the closed ones, and the error measure, s_f against -dv_f/dsigma on `checks` closed
// cavities spread over the selection.
//
// v_f is not a smooth function of the exclusion radius everywhere: where a window between
// two cavities (or a cavity and the open space) is closed by less than the check's step,
// shrinking the radii opens it and v_f jumps (sheared unjammed states at phi = 0.45 have
// such windows closed by < 1e-7 sigma). A finite difference across that jump measures the
// jump, not the accuracy of s_f. So the check retries with steps ten times smaller, and
// accepts a step only where the second difference of v_f is small beside the first (within
// kSmoothBranch of a smooth function's ratio 1); a cavity no step resolves is
// `at_transition`, counted and left out of the measure (its v_f and s_f are still the exact
// ones at the requested radius). A cavity so small that even the smallest exact step (two
// spacings of doubles) truncates above kResolvableCheck (cavities below ~7e-15 sigma) is
// `unresolved`, counted too: the translation measure covers it.
struct FreeVolumeFrame {
  std::vector<Cavity> cavities;                                    // in selection order
  long closed = 0, cells = 0;                                      // closed cavities; power cells they touch, summed
  double mean_volume = std::numeric_limits<double>::quiet_NaN();   // <v_f> over closed cavities
  double mean_surface = std::numeric_limits<double>::quiet_NaN();  // <s_f>
  double mean_ratio = std::numeric_limits<double>::quiet_NaN();    // <surface_moment / v_f>
  double check_error = 0;        // max relative |s_f + dv_f/ds| / s_f, s every exclusion radius
  int check_worst = -1;          // the particle of that maximum (-1: none checked)
  double translation_error = 0;  // max relative change of v_f in the translated copy (if given)
  int translation_worst = -1;    // the particle of that maximum
  long checked = 0;
  long at_transition = 0;  // cavities whose topology changes within every step tried
  long unresolved = 0;     // cavities too small for the derivative check (rounding)
};
// The finite-difference step of the check, relative to the cavity size v_f^(1/3).
constexpr double kCheckStep = 1e-4;
// Smaller steps tried where a step crosses a change of topology: step / 10^k, k = 1..kCheckRetries.
constexpr int kCheckRetries = 4;
// |d2 / d1 - 1| below this: the three evaluations of the check on one smooth branch of v_f.
constexpr double kSmoothBranch = 0.1;
// The truncation of the smallest possible step above which a cavity is `unresolved`.
constexpr double kResolvableCheck = 1e-2;
// `exclusion_diameter` is the largest exclusion diameter (scale times the largest diameter).
// `translated`, if given, computes the same configuration translated by a non-round vector:
// the derivative check cannot see the rounding of the power cells' vertices (~1e-16 of the
// box, a fixed error the three evaluations share, first order in 1e-16 / cavity size: 1e-3
// near jamming at P = 1e12), the change of v_f under the translation does.
FreeVolumeFrame analyse_free_volumes(FreeVolumeCalculator& calc, const std::vector<int>& selection, long checks,
                                     double exclusion_diameter, FreeVolumeCalculator* translated = nullptr);

// One cavity's derivative check: the relative error of s_f against -dv_f/ds (NaN when no
// step resolves it; `outcome` says why).
enum class CheckOutcome { checked, at_transition, unresolved, open };
struct CavityCheck {
  CheckOutcome outcome = CheckOutcome::open;
  double error = std::numeric_limits<double>::quiet_NaN();
  double step = 0;  // the radius step used
};
CavityCheck check_cavity(FreeVolumeCalculator& calc, int i, const Cavity& c);

// "0-9,15" -> sorted unique indices below n (--select); UsageError otherwise.
std::vector<int> parse_selection(const std::string& text, int n);

}  // namespace sj
