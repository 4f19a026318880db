// What ls-compress writes of an LsResult (ls_compress.hpp): the output file (the packing, its
// contacts with their gaps, the recorded series; optionally in units of the mean diameter),
// the work and error records of the run summary, and the --trace table.
#pragma once
#include <string>

#include "ls_compress.hpp"
#include "particles.hpp"

namespace sj {

struct LsOutput {
  ParticleData data;
  double length_unit = 1;  // the length of the output's unit, in input units (the mean diameter with unit_diameter)
};

// The final packing: diameters as grown (unit_diameter: lengths divided by the mean diameter,
// the strain kept), contacts and their gaps under /connectivity, phi, reduced_pressure and
// relative_growth as series; velocities only when asked.
LsOutput ls_output(const LsResult& r, bool velocities, bool unit_diameter);

// The summary's work record: counts, rates, the stop reason and state, contact statistics by
// both rattler rules, the rigidity test.
json ls_work_json(const LsResult& r, const LsRequest& req, double length_unit, long long seed);
// The summary's error record: the distance from jamming (rate > 0) or the equation of state
// with its block error (rate 0).
json ls_error_json(const LsResult& r, const LsRequest& req);

// Why a finished run is not a result, or "" when it is: an infinite or NaN reduced pressure
// (the growth outran the collisions); a requested --phi that was not reached (the packing
// jammed below it); a diverged pressure below the hard-sphere freezing density
// kFreezingPhi, where an equilibrium fluid never arrests (a quench faster than the
// collisions), unless `accept_arrest`. `rate` is the rate as the user gave it.
constexpr double kFreezingPhi = 0.494;
std::string ls_refusal(const LsResult& r, const LsRequest& req, double rate, bool accept_arrest);

// The --trace CSV: one row per recorded collision cycle, with its wall time.
std::string ls_trace_csv(const LsResult& r);

}  // namespace sj
