#include "aqs_run.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>

#include "errors.hpp"
#include "stats.hpp"

namespace sj {

namespace {

// An option value as a finite number: text (as the command line gives it) or a number.
double value_real(const json& values, const std::string& k) {
  const json& v = values.at(k);
  if (v.is_number()) return v.get<double>();
  const std::string t = v.get<std::string>();
  char* end = nullptr;
  errno = 0;
  const double x = std::strtod(t.c_str(), &end);
  if (t.empty() || end == t.c_str() || *end != '\0' || errno == ERANGE || !std::isfinite(x))
    throw UsageError("--" + k + ": '" + t + "' is not a finite number");
  return x;
}

// A whole number (--record-every-steps 1.5 is not silently 1).
long value_integer(const json& values, const std::string& k) {
  const double x = value_real(values, k);
  if (x != std::floor(x) || std::abs(x) > 9e15)
    throw UsageError("--" + k + ": '" + (values.at(k).is_string() ? values.at(k).get<std::string>() : num(x)) +
                     "' is not an integer");
  return (long)x;
}

std::string value_text(const json& values, const std::string& k) { return values.at(k).get<std::string>(); }

}  // namespace

AqsRunSettings aqs_run_settings(const json& values) {
  const auto real = [&](const char* k) { return value_real(values, k); };
  AqsRunSettings s;
  s.dgamma = real("dgamma");
  s.strain = real("strain");
  s.eps = real("eps");
  s.skin = real("skin");
  const auto integer = [&](const char* k) { return value_integer(values, k); };
  s.threads = (int)std::clamp(integer("threads"), -1L, 1000L);
  s.record_every = integer("record-every-steps");
  s.snapshot_every = real("snapshot-every");
  s.snapshot_from = real("snapshot-from");
  s.until_steady = values.at("until-steady").get<bool>();
  s.contacts_tol = value_text(values, "contacts").empty() ? -1 : real("contacts");
  const std::string contact_forces = value_text(values, "contact-forces");
  if (contact_forces != "relaxed" && contact_forces != "rescaled")
    throw UsageError("--contact-forces must be relaxed or rescaled, not '" + contact_forces + "'");
  s.contacts_relaxed = contact_forces == "relaxed";
  s.aqs.dgamma = s.dgamma;
  s.aqs.contact_tol = real("tol");
  s.aqs.min.method = parse_method(value_text(values, "min"));
  s.aqs.min.ftol = real("ftol");
  s.aqs.min.max_iterations = integer("max-iterations");
  s.aqs.min.fire_dt = real("fire-dt");
  s.aqs.min.line_tol = real("line-tol");
  s.aqs.min.fire_dt_max = real("fire-dt-max");
  s.steady.window = real("steady-window");
  s.steady.passes = (int)std::clamp(integer("steady-passes"), -1L, 1000000L);
  if (!(s.strain >= 0) || !std::isfinite(s.strain)) throw UsageError("--strain must be >= 0 and finite");
  if (!(s.aqs.min.ftol > 0)) throw UsageError("--ftol must be positive");
  if (!(s.aqs.contact_tol >= 0) || s.aqs.contact_tol > 0.1) throw UsageError("--tol must be in [0, 0.1]");
  if (!(s.eps > 0)) throw UsageError("--eps must be positive");
  if (s.threads < 1 || s.threads > 64) throw UsageError("--threads must be in 1..64");
  if (!(s.skin > 0) || s.skin > 1) throw UsageError("--skin must be in (0, 1]");
  if (!(s.aqs.min.line_tol > 0 && s.aqs.min.line_tol < 1)) throw UsageError("--line-tol must be in (0, 1)");
  if (s.record_every < 1) throw UsageError("--record-every-steps must be a positive integer");
  if (s.aqs.min.max_iterations < 1) throw UsageError("--max-iterations must be a positive integer");
  if (!(s.aqs.min.fire_dt > 0) || s.aqs.min.fire_dt_max < s.aqs.min.fire_dt)
    throw UsageError("FIRE needs 0 < --fire-dt <= --fire-dt-max");
  if (!(s.snapshot_every >= 0) || !(s.snapshot_from >= 0))
    throw UsageError("--snapshot-every and --snapshot-from must be >= 0");
  if (s.contacts_tol != -1 && !(s.contacts_tol >= 0 && s.contacts_tol < 0.1))
    throw UsageError("--contacts must be in [0, 0.1)");
  return s;
}

long strain_steps(double strain, double dgamma) {
  const double steps = strain / dgamma;
  if (!(std::abs(steps) <= kMaxAqsSteps))
    throw UsageError("--strain " + num(strain) + " / --dgamma " + num(dgamma) + " = " + num(steps) +
                     " steps: more than " + num(kMaxAqsSteps) +
                     " cannot be run (split the strain or take larger steps)");
  const long k = std::llround(steps);
  if (strain > 0 && k == 0)
    throw UsageError("--strain " + num(strain) + " is less than half a --dgamma step (" + num(dgamma) +
                     "): no step would be taken");
  return k;
}

long snapshot_stride(double snapshot_every, double dgamma) {
  if (!(snapshot_every > 0)) return 0;
  const double r = snapshot_every / dgamma;
  if (!(r < 2 * kMaxAqsSteps)) return (long)(2 * kMaxAqsSteps);  // beyond any run: no snapshot is due
  return std::max(1L, (long)std::llround(r));
}

long AqsRunStart::chain_steps(const AqsRunSettings& s) const {
  if (resumed && state.contains("steps_total")) return state["steps_total"].get<long>();
  return strain_steps(s.strain, s.dgamma);
}

AqsRunStart aqs_run_start(const ParticleData& in, bool resume, const json& given,
                          const std::vector<std::string>& physics,
                          const std::function<bool(const std::string&)>& on_command_line) {
  AqsRunStart st;
  st.base = in;
  st.options = given;
  st.strain0 = in.last().box.shear_strain();
  if (!resume) {
    st.base.frames.clear();
    st.base.observables.clear();
    st.base.contacts = Contacts{};
    return st;
  }
  if (in.provenance.empty() || in.provenance.back().value("tool", "") != "aqs-shear" ||
      !in.provenance.back().contains("result") || !in.provenance.back()["result"].contains("state") ||
      !in.provenance.back().contains("options") || !in.provenance.back()["options"].is_object())
    throw DataError(in.source, "--resume needs an aqs-shear output (its last provenance record is not one)");
  for (const std::string& k : physics)
    if (on_command_line(k)) throw UsageError("--resume takes the physics options from the file; drop --" + k);
  const json& record = in.provenance.back();
  st.state = record["result"]["state"];
  if (st.state.value("complete", false))
    throw NotDoneError("the run in this file is complete: nothing to resume", in.source);
  if (!st.state.contains("steps_done") || !st.state["steps_done"].is_number_integer() ||
      !st.state.contains("start_strain") || !st.state["start_strain"].is_number())
    throw DataError(in.source, "--resume: the aqs-shear state record has no steps_done / start_strain");
  st.resumed = true;
  st.stored_options = record["options"];
  for (const std::string& k : physics)
    if (st.stored_options.contains(k)) st.options[k] = st.stored_options[k];
  if (!on_command_line("max-iterations") && st.stored_options.contains("max-iterations"))
    st.options["max-iterations"] = st.stored_options["max-iterations"];
  st.step0 = st.state["steps_done"].get<long>();
  st.strain0 = st.state["start_strain"].get<double>();
  st.base.provenance.erase(st.base.provenance.size() - 1);
  st.base.frames.pop_back();  // the checkpoint state itself; the rest are snapshots
  return st;
}

void restore_physics_options(json& record_options, const AqsRunStart& start, const std::vector<std::string>& physics) {
  if (!start.resumed) return;
  for (const std::string& k : physics)
    if (start.stored_options.contains(k)) record_options[k] = start.stored_options[k];
}

json aqs_state(bool complete, const std::string& stopped, long steps_done, long steps_total, double start_strain,
               double strain) {
  return json{{"complete", complete},       {"stopped", stopped},           {"steps_done", steps_done},
              {"steps_total", steps_total}, {"start_strain", start_strain}, {"strain", strain}};
}

const std::vector<std::string>& aqs_columns() {
  static const std::vector<std::string> columns = {
      "shear_stress_before", "shear_stress",   "pressure_before", "pressure",
      "energy_before",       "energy",         "contact_number",  "contact_number_geometric",
      "max_overlap",         "residual_force", "max_force",       "iterations",
      "evaluations"};
  return columns;
}

size_t aqs_column(const std::string& name) {
  const auto& c = aqs_columns();
  const auto it = std::find(c.begin(), c.end(), name);
  if (it == c.end()) throw InternalError("no recorded column " + name);
  return (size_t)(it - c.begin());
}

std::vector<double> aqs_row(const AqsStep& s, size_t n) {
  const double per = 1.0 / (double)n;
  return {s.before.stress(0, 2),
          s.after.stress(0, 2),
          s.before.pressure,
          s.after.pressure,
          s.before.energy * per,
          s.after.energy * per,
          2.0 * (double)s.after.overlapping * per,
          2.0 * (double)s.after.geometric * per,
          s.after.max_overlap,
          s.min.residual,
          s.min.max_force,
          (double)s.min.iterations,
          (double)s.min.evaluations};
}

namespace {
json estimate_json(const Estimate& e) { return json{{"mean", e.mean}, {"error", e.error}, {"samples", e.samples}}; }
}  // namespace

Cli& aqs_run_options(Cli& cli) {
  return cli.physics_option("dgamma", "DG", "5e-5", "strain step (down to ~1e-13 at N = 2000)")
      .physics_option("strain", "S", "1", "total strain to apply in this run")
      .physics_flag("until-steady", "stop when the steady state is detected (at most --strain)")
      .physics_option("steady-window", "W", "0.25", "strain per window of the steady-state test")
      .physics_option("steady-passes", "K", "2", "consecutive agreeing window pairs that make a steady state")
      .physics_option("min", "METHOD", "cg",
                      "minimiser: cg (Polak-Ribiere+, force-only line search), pcg (CG preconditioned by "
                      "contact-stiffness blocks, with Newton trial steps) or fire (FIRE 2.0)")
      .physics_option("ftol", "F", "1e-10", "force tolerance on |F|_2, the 2-norm of the 3N force vector")
      .option("max-iterations", "N", "200000", "minimiser iterations per step before giving up")
      .physics_option("line-tol", "ETA", "0.1", "CG line search: stop when |F.d| <= ETA |F0.d|")
      .physics_option("fire-dt", "DT", "0.1", "FIRE initial time step")
      .physics_option("fire-dt-max", "DT", "1", "FIRE largest time step")
      .physics_option("tol", "TOL", "1e-5", "geometric contact tolerance: r < sigma + TOL")
      .physics_option("eps", "EPS", "1", "harmonic energy scale")
      .physics_option("threads", "T", "1", "threads for force evaluations (2 pays for one long run on idle cores)")
      .physics_option("skin", "S", "0.05", "Verlet skin (performance only: results do not depend on it)")
      .physics_option("record-every-steps", "K", "1", "record the time series every K steps")
      .physics_option("snapshot-every", "S", "0", "store a frame every S strain (0: only the final state)")
      .physics_option("snapshot-from", "S", "0", "store snapshots only from strain S of this run on (the steady part)")
      .physics_option("contacts", "TOL", "", "at the end: scale diameters by 1 + TOL, minimise, write contact forces")
      .physics_option(
          "contact-forces", "MODE", "relaxed",
          "--contacts forces: 'relaxed' (minimised after the scaling) or 'rescaled' (of the scaled state as it is)")
      // Issue 29.3: the DEM tools' --record-every is a time; aqs-shear's counts steps.
      .deprecated_alias("record-every", "record-every-steps");
}

Frame aqs_frame(const AqsShear& aqs, const HarmonicSpheres& system, const Positions& x) {
  Frame f;
  f.step = aqs.steps();
  f.time = system.box().shear_strain();
  f.box = system.box();
  f.position = x;
  return f;
}

AqsRecorder::AqsRecorder(ParticleData& base, const AqsRunSettings& s, double strain0, bool resumed, size_t n)
    : base_(base),
      record_every_(s.record_every),
      n_(n),
      z_col_(aqs_column("contact_number_geometric")),
      stress_col_(aqs_column("shear_stress_before")),
      steady_(s.steady, {"contact_number_geometric", "shear_stress_before"}, strain0) {
  if (resumed && base.observables.count(aqs_columns()[0])) {
    const Series& z = base.observables.at("contact_number_geometric");
    const Series& sb = base.observables.at("shear_stress_before");
    for (size_t k = 0; k < z.size(); ++k) steady_.add(z.time[k], {z.value[k], sb.value[k]});
  }
}

void AqsRecorder::add(const AqsStep& st) {
  evaluations += st.min.evaluations, iterations += st.min.iterations;
  if (st.min.residual >= worst_residual) worst_residual = st.min.residual, worst_step = st.step;
  if (st.step % record_every_ != 0) return;
  const std::vector<double> r = aqs_row(st, n_);
  for (size_t c = 0; c < aqs_columns().size(); ++c) base_.observables[aqs_columns()[c]].push(st.step, st.strain, r[c]);
  steady_.add(st.strain, {r[z_col_], r[stress_col_]});
}

json AqsRecorder::error_json(const AqsRunSettings& s) const {
  return json{{"measure", "|F|_2 after minimisation (2-norm of the 3N force vector), worst step"},
              {"ftol", s.aqs.min.ftol},
              {"max_residual", worst_residual},
              {"worst_step", worst_step},
              {"steady_state", steady_state_json(steady_)}};
}

json AqsRecorder::work_json(const AqsRunSettings& s, long steps, long list_builds) const {
  return json{{"steps", steps},
              {"evaluations", evaluations},
              {"iterations", iterations},
              {"list_builds", list_builds},
              {"n", n_},
              {"method", method_name(s.aqs.min.method)},
              {"threads", s.threads}};
}

SnapshotSchedule::SnapshotSchedule(const AqsRunSettings& s, long steps_now)
    : stride_(snapshot_stride(s.snapshot_every, s.dgamma)),
      next_(stride_ ? (steps_now / stride_ + 1) * stride_ : 0),
      dgamma_(s.dgamma),
      from_(s.snapshot_from) {}

bool SnapshotSchedule::due(long steps_done, long steps_total) {
  if (!stride_ || steps_done != next_) return false;
  next_ += stride_;
  const bool steady_part = (double)steps_done * dgamma_ >= from_ * (1 - 1e-12);
  return steps_done < steps_total && steady_part;
}

json steady_state_json(const SteadyStateDetector& steady) {
  const SteadyRule& r = steady.rule();
  json j{{"rule",
          {{"window", r.window},
           {"blocks", r.blocks},
           {"sigmas", r.sigmas},
           {"passes", r.passes},
           {"quantities", steady.names()}}},
         {"reached", steady.reached()}};
  if (steady.reached()) j["since_strain"] = steady.since();
  if (!steady.windows().empty()) {
    const SteadyWindow& w = steady.windows().back();
    json last{{"start", w.start}, {"end", w.end}};
    for (size_t q = 0; q < steady.names().size(); ++q) last[steady.names()[q]] = estimate_json(w.values[q]);
    j["last_window"] = last;
  }
  return j;
}

ClosingContacts closing_contacts(HarmonicSpheres& system, Positions& x, double tol, const MinimizeOptions& min,
                                 const std::vector<double>& diameter, bool relaxed) {
  const size_t n = diameter.size();
  const Measures before = system.measure(flat(x), std::max(tol, 0.0));
  system.scale_diameters(1 + tol);
  // Relaxed: the minimiser's residual is the error measure. Rescaled: no minimisation, the
  // forces are those of the scaled configuration, and |F|_2 says how far it is from a
  // minimum (the net force on each sphere is not zero there).
  double residual = 0;
  long evaluations = 0;
  if (relaxed) {
    const MinimizeResult m = minimize(system, flat(x), min);
    if (!m.converged) throw NotDoneError("contact minimisation did not reach --ftol: " + m.stopped);
    residual = m.residual, evaluations = m.evaluations;
  } else {
    std::vector<double> f(3 * n);
    system.energy_forces(flat(x), f.data());
    double f2 = 0;
    for (double v : f) f2 += v * v;
    residual = std::sqrt(f2), evaluations = 1;
  }
  const HarmonicSpheres::ContactList c = system.contacts(flat(x));
  ClosingContacts out;
  out.diameter = system.diameter();
  out.contacts.pairs = c.pairs;
  out.contacts.listed = true;
  std::vector<double> gap(c.pairs.size());
  for (size_t k = 0; k < c.pairs.size(); ++k)
    gap[k] = c.distance[k] - 0.5 * (diameter[(size_t)c.pairs[k][0]] + diameter[(size_t)c.pairs[k][1]]);
  out.contacts.data["force"] = c.force;
  out.contacts.data["distance"] = c.distance;
  out.contacts.data["gap"] = gap;
  out.work = {{"tol", tol},
              {"diameter_scale", 1 + tol},
              {"forces", relaxed ? "relaxed" : "rescaled"},
              {"z_geometric_before", 2.0 * (double)before.geometric / n},
              {"z_force_bearing", 2.0 * (double)c.pairs.size() / n},
              {relaxed ? "residual" : "net_force_norm", residual},
              {"evaluations", evaluations}};
  out.evaluations = evaluations;
  return out;
}

}  // namespace sj
