// The Lubachevsky-Stillinger protocol (the paper's Methods, "LS procedure"): event-driven
// MD of hard spheres whose diameters grow at the rate g (event_md.hpp for units and the
// collision rule), run in collision cycles until the packing jams, then the jammed
// packing's contact network.
//
// A collision cycle is N/2 collisions (each sphere collides about once), at least
// kMinCycle so that the pressure of tiny systems (N = 2, 4, 13) is not that of one or two
// collisions. Per cycle
// we measure the reduced pressure Z = PV/(N kT) from the collision virial and the relative
// growth of the diameters. Stop rules (whichever comes first, recorded as stop_reason):
//   "pressure"  Z of the last cycle above max_pressure (1e12 by default);
//   "growth"    relative diameter growth over the last cycle below min_growth. The paper's
//               rule is "less than 1e-10 between successive collisions"; counted over all
//               collisions that rule scales as 1/N and fires at Z ~ 1e4-1e5 for N = 2000,
//               so we count per cycle. The growth per cycle falls as ~2g/Z, so min_growth
//               and max_pressure are two views of the distance from jamming; the default
//               1e-15 (diameters no longer change beyond a few ulps) makes the pressure rule
//               decide, as gap tolerances of 1e-9 need Z >> 3e9;
//   "phi-target", "cycles", "max-time", "max-collisions": requested limits;
//   "self-contact": a tiny box, where spheres reach their own periodic images.
// At g = 0 the engine is plain hard-sphere EDMD and the result's pressure is the
// equation of state (mean over cycles after equil_cycles, block standard error).
//
// Output safeguard: the final diameters are shrunk by the closest pair's round-off overlap
// and a margin of kOutputMargin (a few ulps), so no pair overlaps however the distance is
// computed (checked with min_contact_ratio of particles.hpp; output_shrink reports it).
// Contacts: pairs with gap < contact_tol * <D>; rattlers and Z of the non-rattlers by both
// rules of contacts_fabric.hpp (iterative: the load-bearing backbone; table1: Z <= 3, the
// paper's Table I); global Q6 over bonds shorter than 1.2 <D>.
//
// What the final state is: "crystallised" (Q6 above kCrystalQ6: FCC 0.575, HCP 0.485,
// glass ~0.03); when the pressure diverged (stop "pressure" or "growth"), the rigidity test
// of rigidity.hpp decides (diameters grown by 1 + rigidity_eps, harmonic relaxation):
// "jammed" if a finite pressure is left, "arrested" if it relaxes to zero (the collision
// rate diverged at a finite rate without a rigid network: kinetic arrest), "undecided" if
// the minimiser did not converge; "fluid" when a requested limit stopped the run at
// moderate pressure. The contact statistics at contact_tol do not decide (the iterative
// backbone at 1e-9 is empty at every rate for N = 2000).
//
// Velocity rescaling (event_md.hpp): `rescale` picks the schedule. The default is
// "heating" (rescale when K grew by temperature_tol = 0.1): the effective rate stays within
// ~5 % of g. "cycle" is Skoge et al.'s once per N/2 collisions. Measured at N = 2000 from
// one phi = 0.45 fluid (bench/RESULTS.md): phi_J = 0.5906 (heating) / 0.5914 (cycle) at
// g = 0.1 and 0.6367 / 0.6367 at g = 0.01, so the schedule does not explain the 0.601 of
// Skoge's reference code at g = 0.1; and cycle rescales 5.5 times as often at g = 0.01
// (every rescale re-predicts all N events): 2.8-3.5 s against 1.9-2.8 s of user time.
#pragma once
#include <functional>
#include <optional>
#include <string>

#include "box.hpp"
#include "contacts_fabric.hpp"
#include "event_md.hpp"
#include "particles.hpp"
#include "rigidity.hpp"
#include "stats.hpp"

namespace sj {

constexpr double kCrystalQ6 = 0.2;
constexpr long long kMinCycle = 50;
constexpr double kOutputMargin = 1e-15;

struct LsRequest {
  double rate = 0.01;            // g = (dR/dt) / v_rms
  double max_pressure = 1e12;    // stop when the reduced pressure of a cycle exceeds this
  double min_growth = 1e-15;     // stop when the relative growth over a cycle falls below this
  double phi_target = 0;         // > 0: stop at this packing fraction (exactly)
  long long cycles = 0;          // > 0: stop after this many cycles
  double max_time = 0;           // > 0: stop at this simulation time
  long long max_collisions = 0;  // > 0: stop after this many collisions
  long long equil_cycles = 0;    // pressure average (g = 0) skips these
  RescaleSchedule rescale = RescaleSchedule::heating;
  double temperature_tol = 0.1;  // of the heating schedule
  double rigidity_eps = 1e-4;    // growth of the rigidity test (0: no test)
  double shell = 0;              // neighbour shell / <D>; 0 = automatic
  double contact_tol = 1e-9;     // contact gap tolerance relative to the mean diameter
  bool shrink_overlaps = false;  // shrink diameters until the input has no overlap
  uint64_t seed = 1;
};

// One row per recorded cycle (also the wall time, which never goes into data files).
struct LsTraceRow {
  long long cycle, collisions;
  double time, wall_s, phi, reduced_pressure, relative_growth;
};

struct LsResult {
  Box box;
  Positions position, velocity;
  std::vector<double> diameter;
  std::string stop_reason, state;
  long long collisions = 0, cycles = 0, rebuilds = 0, relists = 0, rescales = 0, stale_events = 0;
  double sim_time = 0, wall_s = 0, collisions_per_s = 0;
  double phi_initial = 0, phi = 0, dphi_dt_initial = 0;
  double reduced_pressure = NAN, last_growth = NAN;  // of the last full cycle
  Estimate pressure;                                 // mean over cycles (the g = 0 equation of state)
  double input_shrink = 0;                           // relative diameter reduction that removed the input's overlaps
  double output_shrink = 0;                          // relative reduction of the final diameters (round-off overlaps)
  double min_contact_ratio = NAN;                    // of the output, independent check
  double max_displacement = 0;
  double mean_neighbours = 0, shell = 0;
  ContactAnalysis contacts;         // iterative rattler rule: the load-bearing backbone
  ContactAnalysis contacts_table1;  // the paper's Table I rule (Z <= 3, one pass)
  std::vector<Contact> contact_list;
  double q6 = NAN;
  long q6_bonds = 0;
  bool crystallised = false;
  std::optional<RigidityResult> rigidity;  // when the pressure diverged and rigidity_eps > 0
  Series phi_series, pressure_series, growth_series;
  std::vector<LsTraceRow> trace;
};

using LsProgress = std::function<void(const std::string&)>;

// `where` names the input in error messages. Velocities may be empty (drawn from seed).
LsResult ls_compress(const Box& box, const Positions& position, std::vector<double> diameter, const Positions& velocity,
                     const LsRequest& req, const std::string& where, const LsProgress& progress = nullptr);

}  // namespace sj
