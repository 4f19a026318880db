// The initial configurations of the paper (Methods): an equilibrated hard-sphere fluid
// at phi_start = 0.45, then a fast MC compression (or a decompression) to the requested
// density, and a production run there that measures the pressure.
//
// Route: random sequential insertion at min(phi_start, 0.30) (no lattice memory), MC
// compression to phi_start, equilibration sweeps, MC compression or expansion to the
// target, production sweeps. Compression rescales the box after every sweep so that the
// closest pair keeps half its gap: never an overlap, at the cost of slowing down where
// the fluid approaches its glass/jamming densities. Above kMaxMcPhi we refuse and point
// to ls-compress + `gen-hs --from`.
#pragma once
#include "box.hpp"
#include "hard_sphere_mc.hpp"

#include <cstdint>
#include <functional>
#include <optional>

namespace sj {

constexpr double kMaxMcPhi = 0.60;        // MC compression of a monodisperse fluid: up to here
constexpr double kRandomClosePacking = 0.64;  // no disordered monodisperse packing above

struct FluidRequest {
  long n = 0;
  double phi = 0.45, phi_start = 0.45;
  long equil_sweeps = 1000, sweeps = 1000, sample_every = 1;
  double acceptance = 0.4;
  long max_compress_sweeps = 200000;
  uint64_t seed = 1;
};

struct PressureReport {
  double reduced_pressure = NAN, error = NAN, g_contact = NAN, g_error = NAN;
  long samples = 0;
  int blocks = 0;
};

struct FluidResult {
  Box box;
  Positions position;
  std::vector<double> diameter;
  long sweeps_total = 0, compress_sweeps = 0, production_sweeps = 0;
  double acceptance = NAN;  // during production
  double step = NAN;        // displacement half-width used in production
  std::optional<PressureReport> pressure;
  double min_contact_ratio = NAN;
};

using ProgressFn = std::function<void(const std::string&)>;

// Carnahan-Starling P / (rho kT) for monodisperse hard spheres.
double carnahan_starling(double phi);

FluidResult generate_fluid(const FluidRequest& req, const ProgressFn& progress);

// MC at fixed density from an existing state: `tune` sweeps adapting the step, then
// `sweeps` production sweeps sampling the pressure every `sample_every`.
FluidResult run_production(HardSphereMC& mc, long tune, long sweeps, long sample_every, double acceptance,
                           double step, const ProgressFn& progress);

// Compress (or expand) by MC to phi; returns the sweeps spent. Throws NotDoneError
// after max_sweeps without reaching phi. Updates `step` (tuned towards `acceptance`).
long mc_compress(HardSphereMC& mc, double phi, double acceptance, double& step, long max_sweeps,
                 const ProgressFn& progress);

}  // namespace sj
