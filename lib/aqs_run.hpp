// The bookkeeping of an aqs-shear run chain around the shearing itself (lib/aqs): the
// settings of a run from its option values, the step counts (computed here only), where a
// run starts (a fresh input, or the checkpoint of an interrupted output to --resume), the
// state record every output carries so that a further --resume can continue it, the
// recorded columns, and the closing contact analysis at diameters x (1 + tol).
//
// Physics options (marked where aqs-shear declares them, Cli::physics_option) fix the
// result of a chain: --resume takes them from the interrupted run's record and refuses
// them on the command line; every record of the chain carries them.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "aqs.hpp"
#include "cli.hpp"
#include "particles.hpp"
#include "steady_state.hpp"

namespace sj {

struct AqsRunSettings {
  double dgamma = 0, strain = 0;
  double contacts_tol = -1;      // < 0: no closing contact analysis
  bool contacts_relaxed = true;  // minimise after the scaling (else: forces of the scaled state as it is)
  long record_every = 1;
  double snapshot_every = 0, snapshot_from = 0;
  bool until_steady = false;
  AqsOptions aqs;
  SteadyRule steady;
  double eps = 1, skin = 0.05;
  int threads = 1;
};
// Declares the options aqs_run_settings reads (the physics options of a chain, marked
// physics where declared, and --max-iterations), on aqs-shear's Cli.
Cli& aqs_run_options(Cli& cli);
// From option values as Cli::effective() holds them (text for valued options, booleans for
// switches; numbers are accepted too). UsageError naming the option when out of range.
AqsRunSettings aqs_run_settings(const json& values);

// Runs longer than this many steps are refused: at ~1 ms per step at the smallest N they
// could not end (1e9 steps is ~12 core-days even then).
constexpr double kMaxAqsSteps = 1e9;
// Whole steps of `dgamma` in `strain`, llround(strain / dgamma), computed in one place.
// UsageError (naming --strain and --dgamma, with the numbers) above kMaxAqsSteps, or when a
// positive strain is less than half a step (0 steps would report success for nothing).
long strain_steps(double strain, double dgamma);
// Steps between snapshots for --snapshot-every (0: none; at least 1 otherwise).
long snapshot_stride(double snapshot_every, double dgamma);

struct AqsRunStart {
  bool resumed = false;
  ParticleData base;    // what this run's output continues: snapshots, observables, provenance
  json options;         // the option values this run uses (on resume: physics from the file)
  json stored_options;  // the interrupted run's options (null when fresh)
  json state;           // the interrupted run's state record (null when fresh)
  long step0 = 0;       // steps of the chain done before this run
  double strain0 = 0;   // strain at the start of the chain
  // Steps of the whole chain: the stored count on resume, else strain_steps().
  long chain_steps(const AqsRunSettings& s) const;
};
// `given`: this run's Cli::effective(); `physics`: the names marked physics; `on_command_line`:
// whether an option was given. Fresh: base is `in` without frames, observables and contacts.
// Resume: `in` must be an incomplete aqs-shear output (DataError / NotDoneError otherwise);
// a physics option on the command line is a UsageError; --max-iterations is kept unless
// given again (a converged step does not depend on it); base drops the checkpoint frame
// (the state to continue from, still in `in`) and the interrupted run's record.
AqsRunStart aqs_run_start(const ParticleData& in, bool resume, const json& given,
                          const std::vector<std::string>& physics,
                          const std::function<bool(const std::string&)>& on_command_line);
// The physics options of the chain into this run's provenance record (`options` of the
// record), so that a further --resume finds them.
void restore_physics_options(json& record_options, const AqsRunStart& start, const std::vector<std::string>& physics);

// The state record of an output: complete or a checkpoint, why it stopped, steps done.
json aqs_state(bool complete, const std::string& stopped, long steps_done, long steps_total, double start_strain,
               double strain);

// The recorded columns (H5MD observables; the "time" of each row is the strain), in order,
// and one row of them for a step of an n-particle system.
const std::vector<std::string>& aqs_columns();
size_t aqs_column(const std::string& name);
std::vector<double> aqs_row(const AqsStep& s, size_t n);

// The steady-state detector's verdict and rule as a JSON record (summary and file).
json steady_state_json(const SteadyStateDetector& steady);

// What a run records of its steps: every record_every-th step as a row of the time series
// (the observables of `base`), the steady-state detector over every recorded row (also the
// rows a resumed chain recorded before this run), and the minimiser's work and worst
// residual (the solver's error measure) over every step.
class AqsRecorder {
 public:
  AqsRecorder(ParticleData& base, const AqsRunSettings& s, double strain0, bool resumed, size_t n);
  void add(const AqsStep& st);
  const SteadyStateDetector& steady() const { return steady_; }
  long evaluations = 0, iterations = 0, worst_step = -1;
  double worst_residual = 0;
  // The error record (worst |F|_2 against ftol, the steady-state verdict) of the summary.
  json error_json(const AqsRunSettings& s) const;
  // The work record: steps of this run, evaluations, iterations, list builds, n, method.
  json work_json(const AqsRunSettings& s, long steps, long list_builds) const;

 private:
  ParticleData& base_;
  long record_every_;
  size_t n_, z_col_, stress_col_;
  SteadyStateDetector steady_;
};

// Which steps store a snapshot (--snapshot-every, --snapshot-from): every stride-th step of
// the chain from the strain snapshot_from of this run on, the final step excepted (the
// output's last frame is the final state anyway).
class SnapshotSchedule {
 public:
  SnapshotSchedule(const AqsRunSettings& s, long steps_now);
  bool due(long steps_done, long steps_total);  // call once per step, in order

 private:
  long stride_, next_;
  double dgamma_, from_;
};

// The state of a run now as a frame (step of the chain, strain as time, box, positions).
Frame aqs_frame(const AqsShear& aqs, const HarmonicSpheres& system, const Positions& x);

// The paper's contact definition at the end of a run: diameters scaled by (1 + tol), then
// (relaxed) minimised, or (not relaxed) taken as they are, and the force-bearing contacts
// listed with force, distance and gap (distance minus the unscaled contact distance of
// `diameter`). The paper's Methods ("compressed ... so that all neighbor pairs identified as
// contact neighbors have finite contact forces") admit both readings; below jamming they
// differ completely (docs/fidelity.md, P(f)). NotDoneError when the minimiser fails.
struct ClosingContacts {
  Contacts contacts;
  std::vector<double> diameter;  // the scaled diameters
  json work;
  long evaluations = 0;
};
ClosingContacts closing_contacts(HarmonicSpheres& system, Positions& x, double tol, const MinimizeOptions& min,
                                 const std::vector<double>& diameter, bool relaxed = true);

}  // namespace sj
