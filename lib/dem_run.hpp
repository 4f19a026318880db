// The records of a dem-friction run around the dynamics itself (lib/dem): the recorded
// columns and one row of them, the frames and the final contact list of the output file,
// and the error and work records (energy balance, time scales, verdict) of the summary.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "dem.hpp"
#include "particles.hpp"

namespace sj {

// Runs of more steps than this are refused up front (at ~1 ms per step for N = 128 they
// could not end).
constexpr double kMaxDemSteps = 1e9;

// The recorded columns (H5MD observables; the "time" of each row is the DEM time). Energies
// and dissipated work per particle; stresses in the convention of aqs-shear (positive in
// steady shear): shear_stress = S_xz = (1/V) sum F_x d_z + kinetic, its contact part, the
// transposed component S_zx = (1/V) sum F_z d_x + kinetic (= -pxz of LAMMPS) and the
// symmetric (S_xz + S_zx)/2; they differ by the contacts' total torque (DemMeasures). msd is the
// mean squared displacement of the spheres since x0, the start of the dynamics (after the affine
// strain step, so it is the non-affine motion; the box is fixed during the run), in sigma^2: the
// paper's "mean squared displacements less than 1e-4".
const std::vector<std::string>& dem_columns();
std::vector<double> dem_row(const DemSystem& s, double n, const Positions& x0);
double mean_squared_displacement(const DemSystem& s, const Positions& x0);
// The state now as a frame: wrapped positions, velocities and, with rotation, the angular
// velocities as per-particle scalars angular_velocity_x/y/z.
Frame dem_frame(const DemSystem& s, bool rotation);
// The contacts now: pairs with overlap, normal force, |tangential force| and sliding; with
// tangential_vector (friction on) also the tangential force on j, tangential_force_x/_y/_z.
Contacts dem_contacts(const DemSystem& s, bool tangential_vector);

// The dynamics of one run: DemSystem from `start` at step dt (rounded to whole steps of
// `duration`), the start frame and a row every `record_every` into out.frames and
// out.observables (replacing what they held), `progress(system, fraction)` every 1000 steps.
// `snapshot_times`: the run is also looked at at these times (each rounded to the nearest step,
// in (0, duration]): `snapshot(i, system, out)` is called there (i: the index into
// snapshot_times) with out as it stands, the start frame and the rows up to now ending with one
// at that time (not kept in the run's own rows). At the same dt, that is the file a run of
// --time t would end with, bit for bit: one long run watched at several t (dem-friction
// --snapshot-at).
struct DemRunSettings {
  double duration = 100, record_every = 0.5, skin = 0.1, balance_limit = 1e-2;
  std::vector<double> snapshot_times;
};
using DemSnapshot = std::function<void(size_t index, const DemSystem&, const ParticleData& so_far)>;
struct DemTrajectory {
  DemSystem system;
  long steps = 0;
  int halvings = 0;  // times the default step was halved (integrate_dem_default_step)
};
using DemProgress = std::function<void(const DemSystem&, double fraction)>;
DemTrajectory integrate_dem(const DemStart& start, const DemParams& params, double dt, const DemRunSettings& s,
                            ParticleData& out, const DemProgress& progress, const DemSnapshot& snapshot = {});
// integrate_dem at the default step, halved and started again when the energy balance (or the
// dynamics) refuses it (NotDoneError), at most max_halvings times; `log` hears of each restart.
// Where the Cundall-Strack springs hold far more than the Coulomb force (--sliding lammps with
// zeta_t > 0 at small mu) the balance error is first order in dt (bench/RESULTS.md), which no
// fixed fraction of the contact time anticipates. A step the user gave is never changed.
DemTrajectory integrate_dem_default_step(const DemStart& start, const DemParams& params, double default_dt,
                                         const DemRunSettings& s, ParticleData& out, const DemProgress& progress,
                                         const std::function<void(const std::string&)>& log,
                                         const DemSnapshot& snapshot = {}, int max_halvings = 4);

// The error record (energy balance, time step against the stability bounds) and the work
// record (steps, dissipation, the verdict and its criterion) of a finished run.
json dem_error_json(const DemSystem& s, double dt, const TimeScales& ts);
json dem_work_json(const DemSystem& s, size_t n, long steps, double dt, bool rotation, const Verdict& v);

}  // namespace sj
