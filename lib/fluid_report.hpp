// What gen-hs writes of a FluidResult (hard_sphere_fluid.hpp): the output file (the fluid, its
// pressure as a one-row series) and the work and error records of the run summary.
#pragma once
#include "hard_sphere_fluid.hpp"
#include "particles.hpp"

namespace sj {

// The fluid as one frame (step: the MC sweeps done), with reduced_pressure (value, error)
// as a series when production sweeps measured it.
ParticleData fluid_output(const FluidResult& r);
// The summary's work record (sweeps, acceptance, step, Q6, the MD stage) at packing fraction phi.
json fluid_work_json(const FluidResult& r, double phi, long long seed);
// The summary's error record: the MC pressure with its blocking error (and EDMD's collision-
// virial pressure when the md route ran) beside Carnahan-Starling at phi.
json fluid_error_json(const FluidResult& r, double phi);

}  // namespace sj
