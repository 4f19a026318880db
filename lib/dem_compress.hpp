// Isotropic frictional jamming by growth (the ISO reference of the paper's Fig. 4 (d); the
// protocol of Silbert, Soft Matter 6, 2918 (2010), whose threshold friction Fig. 4 (a)
// compares with): frictional spheres in a fixed periodic box, every diameter growing at the
// rate d ln(sigma)/dt = g under the DEM dynamics of lib/dem.hpp, until the packing holds a
// finite pressure at rest.
//
// The schedule, checked every `check_every` steps: the diameters grow at the rate
// g (1 - P / p_target) while the contact pressure P is below p_target (the drive falls to
// zero as P approaches the target, so that near jamming the packing is compressed in steps
// much smaller than the overlaps it holds, and resumes when a rearrangement unloads it); the
// run ends jammed once P >= p_target / 2 with the translational kinetic energy below ke_tol
// times the elastic energy. Rotation is left out of that test: a sphere whose contacts carry
// no load spins for ever (nothing damps a free rotation) and loads nothing.
// The jamming density is the packing fraction then: it converges as g -> 0 and p_target -> 0
// (phi - phi_J ~ p at small pressure); the knob of this solver is g, and its error measure
// the residual kinetic energy over the elastic one and the pressure it was reached at
// (bench/bench-dem-compress.sh sweeps g).
//
// A compression without dissipation (zeta_n = 0, eta = 0 and no friction) can never come to
// rest: refused. Frictional sliding alone dissipates too slowly to be useful; it is accepted.
#pragma once
#include <functional>
#include <string>

#include "dem.hpp"
#include "particles.hpp"

namespace sj {

struct IsoParams {
  double growth_rate = 1e-4;  // g = d ln(sigma) / dt while growing
  double p_target = 1e-4;     // contact pressure at which growth stops (units kn / sigma)
  double ke_tol = 1e-4;       // at rest: translational kinetic energy < ke_tol x elastic energy
  double max_time = 1e5;      // refuse to go on beyond this (NotDoneError)
  double phi_max = 0.74;      // no packing of spheres is denser (close packing): a failure
  long check_every = 10;      // steps between growth and state checks
};

// Throws UsageError naming the option when a parameter is impossible.
void check_iso_params(const IsoParams& p, const DemParams& dem);

struct IsoResult {
  double phi = 0;                    // packing fraction at jamming (box volume fixed, spheres grown)
  double pressure = 0;               // contact pressure then
  double kinetic_ratio = 0;          // translational kinetic / elastic energy then
  double contact_number = 0;         // 2 contacts / N (every sphere, rattlers included)
  double time = 0, growth_time = 0;  // total, and the part spent growing
  long steps = 0, holds = 0;         // holds: checks at which P >= p_target (no growth)
};

// Runs the schedule on `sys` (its spheres as they are at its start) to jamming. `each_check`
// sees the system, phi and the contact pressure at every check (for records and progress).
// Throws NotDoneError when max_time or phi_max is reached first.
using IsoObserver = std::function<void(const DemSystem&, double phi, double pressure)>;
IsoResult compress_to_jamming(DemSystem& sys, const IsoParams& p, const IsoObserver& each_check = {});

}  // namespace sj
