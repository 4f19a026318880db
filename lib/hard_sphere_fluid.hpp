// The initial configurations of the paper (Methods): an equilibrated hard-sphere fluid
// at phi_start = 0.45, then a fast compression (or a decompression) to the requested
// density, and a production run there that measures the pressure.
//
// Route: random sequential insertion at min(phi_start, 0.30) (no lattice memory) or a
// lattice start at phi_start, MC equilibration sweeps at phi_start, then to the target:
//  - compression by event-driven MD (default, Compression::md): the spheres grow at the
//    Lubachevsky-Stillinger rate g (lib/event_md) until phi is reached exactly, then plain
//    EDMD at phi relaxes what the compression left out of equilibrium, until the spheres
//    have moved a mean square displacement of md_msd diameters^2 (structural relaxation)
//    and at least md_min collisions per sphere, at most md_max. Seconds at N = 2000,
//    phi = 0.58, where MC compression takes minutes. EDMD's own collision-virial pressure
//    is reported beside the MC one (two estimators of one equation of state);
//  - compression by MC (Compression::mc, the paper's "fast initial compression using a
//    Monte Carlo simulation"): the box is rescaled after every sweep so that the closest
//    pair keeps half its gap, never an overlap, slow near the glass densities;
//  - expansion is one box rescale either way;
// then MC production sweeps that sample the pressure from the contact value of g(r), with
// the initial transient detected and a blocking error (time_series.hpp). Above kMaxMcPhi
// we refuse and point to ls-compress + `gen-hs --from`.
#pragma once
#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "box.hpp"
#include "hard_sphere_mc.hpp"
#include "particles.hpp"

namespace sj {

constexpr double kMaxMcPhi = 0.60;            // MC compression of a monodisperse fluid: up to here
constexpr double kRandomClosePacking = 0.64;  // no disordered monodisperse packing above

enum class Compression { md, mc };
Compression parse_compression(const std::string& name);  // "md" or "mc"; UsageError otherwise

struct MdCompression {
  double rate = 1e-3;           // LS growth rate g = (dR/dt) / v_rms of the compression
  double msd = 1.0;             // relax at phi until the mean square displacement reaches this (D^2)
  double min_collisions = 200;  // per sphere, at least
  // Per sphere, at most (msd_reached is then false). Near 0.58 the msd target is out of
  // reach before the monodisperse fluid crystallises (N = 2000: Q6 0.09 after 3000
  // collisions per sphere, 0.31 after 10000): stop at 1000.
  double max_collisions = 1000;
};

struct FluidRequest {
  long n = 0;
  double phi = 0.45, phi_start = 0.45;
  long equil_sweeps = 1000, sweeps = 1000, sample_every = 1;
  double acceptance = 0.4;
  long max_compress_sweeps = 200000;
  Compression compression = Compression::md;
  MdCompression md;
  uint64_t seed = 1;
};

struct PressureReport {
  double reduced_pressure = NAN, error = NAN, g_contact = NAN, g_error = NAN;
  long samples = 0, discarded = 0;  // MC samples, and the initial transient dropped
  double naive_error = NAN;         // as if the samples were independent
  double inefficiency = NAN;        // samples per independent sample (blocking)
  bool plateau = false;             // blocking found uncorrelated blocks
  double drift = 0;                 // last half - first fifth of the kept samples, in errors
  bool drifting = false;            // no start passed the drift test: not settled
};

// What the event-driven compression and relaxation did.
struct MdStageReport {
  double rate = 0, phi_from = 0;
  long long compress_collisions = 0, relax_collisions = 0;
  double relax_time = 0;  // MD time at phi (v_rms = 1, unit diameters)
  double msd = 0;         // mean square displacement during the relaxation, in D^2
  bool msd_reached = false;
  // Reduced pressure from the collision virial per cycle of the relaxation, transient
  // dropped, blocking error: an estimator independent of the MC contact value.
  double pressure = NAN, pressure_error = NAN;
  long cycles = 0, cycles_discarded = 0;
  double wall_s = 0;
};

struct FluidResult {
  Box box;
  Positions position;
  std::vector<double> diameter;
  long sweeps_total = 0, compress_sweeps = 0, production_sweeps = 0;
  double acceptance = NAN;  // during production
  double step = NAN;        // displacement half-width used in production
  std::optional<PressureReport> pressure;
  std::optional<MdStageReport> md;
  double min_contact_ratio = NAN;
  double q6 = NAN;  // global Q6 over bonds < 1.2 D (a random fluid ~0.02-0.05 at N = 2000, FCC 0.57)
};

// What a request will cost, estimated before anything is allocated, so that gen-hs -n 1e8
// is refused at once with the numbers instead of allocating for minutes. Memory per sphere
// peak RSS between N = 4000 and 32000 (2026-12-15): 0.63 kB on the MC route, 1.3 kB when the
// event-driven compression runs (its event queue and neighbour lists). Work: attempted MC
// moves, N (equil_sweeps + sweeps), at ~400 ns each (bench/RESULTS.md).
constexpr double kFluidBytesPerSphereMc = 650, kFluidBytesPerSphereMd = 1300;
constexpr double kMaxFluidMoves = 1e12;  // ~4.6 days at 400 ns a move
struct FluidCost {
  double bytes = 0, moves = 0;
};
FluidCost fluid_cost(const FluidRequest& req);
// UsageError naming -n (or the sweeps) with the estimate, when the memory exceeds
// `memory_bytes` (the machine's) or the moves exceed kMaxFluidMoves.
void check_fluid_cost(const FluidRequest& req, double memory_bytes);

using ProgressFn = std::function<void(const std::string&)>;

// Carnahan-Starling P / (rho kT) for monodisperse hard spheres.
double carnahan_starling(double phi);

FluidResult generate_fluid(const FluidRequest& req, const ProgressFn& progress);

// The paper's second route: a packing's box rescaled to the lower density phi (NotDoneError
// if that would create an overlap: only decompression), then `sweeps` MC production sweeps.
FluidResult decompress_packing(const ParticleData& packing, double phi, long sweeps, long sample_every,
                               double acceptance, uint64_t seed, const ProgressFn& progress);

// MC at fixed density from an existing state: `tune` sweeps adapting the step, then
// `sweeps` production sweeps sampling the pressure every `sample_every`.
FluidResult run_production(HardSphereMC& mc, long tune, long sweeps, long sample_every, double acceptance, double step,
                           const ProgressFn& progress);

// Compress (or expand) by MC to phi; returns the sweeps spent. Throws NotDoneError
// after max_sweeps without reaching phi. Updates `step` (tuned towards `acceptance`).
long mc_compress(HardSphereMC& mc, double phi, double acceptance, double& step, long max_sweeps,
                 const ProgressFn& progress);

// Compress to phi by LS growth, then relax there by EDMD (see above); replaces the MC
// state's configuration (unit diameters, box scaled) and keeps its random streams.
MdStageReport md_compress(HardSphereMC& mc, double phi, const MdCompression& opt, uint64_t seed,
                          const ProgressFn& progress);

}  // namespace sj
