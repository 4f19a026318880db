// Frictional discrete-element dynamics (DEM) of spheres: the linear spring-dashpot model of
// the paper's SI ("Lower limit for shear jamming in the presence of friction"),
//
//   F_i = -(kn delta + m_eff zeta_n v_n) n  +  F_t,   F_t = -(kt s + m_eff zeta_t v_t),
//   |F_t| <= mu |F_n| (Coulomb), optional solvent drag -eta v_i on every sphere,
//
// for a pair i, j with d = r_j - r_i (+ image), r = |d|, n = d / r, overlap
// delta = (sigma_i + sigma_j)/2 - r > 0. v_rel = v_i - v_j + (R_i w_i + R_j w_j) x n is the
// velocity of i's contact point relative to j's (R = sigma/2, the lever arm of LAMMPS's
// gran/hooke/history); v_n = v_rel.n = d(delta)/dt and v_t = v_rel - v_n n. Every sphere has
// mass m (default 1) and the solid-sphere moment of inertia I = m sigma^2 / 10, so a
// tangential force gives the torques R_i n x F_t on i and R_j n x F_t on j.
//
// Choices (documented in docs/tools/dem-friction.md; both recorded in the tool's output):
//  - The normal force (NormalForce, DemParams::clip_normal): "clipped" at zero (no attraction
//    from the dashpot as the spheres part, Schwager & Poeschel 2007; the default) or "linear",
//    the paper's SI equation literally (and LAMMPS's gran/hooke/history).
//  - Cundall-Strack tangential spring s per contact: created at zero when the contact forms,
//    rotated rigidly into the current tangent plane every step (its length kept), advanced by
//    the half-step tangential velocity (as positions are), deleted when the contact opens.
//    Sliding (|F_t| > mu |F_n|): F_t is scaled to the Coulomb limit mu |F_n| (its direction
//    kept), and the spring follows one of two rules (SlidingRule). "cap" (the default): the
//    spring is rescaled to kt |s| <= mu |F_n| and kept when only the dashpot made the excess.
//    "lammps" (gran/hooke/history): the spring is reset to s = -(F_t + m_eff zeta_t v_t)/kt,
//    so spring and dashpot together give the Coulomb force (this can store energy taken from
//    the dashpot); a contact without a spring slides with F_t = 0. Without tangential damping
//    the two rules are the same. The spring energy lost at a reset, and all of it when the
//    contact opens, is dissipated work.
//  - Leave out what is not needed: mu = 0 (or kt = zeta_t = 0) has no tangential force, no
//    torques, no rotation; kt = 0 has no spring storage (a tangential dashpot only). The three
//    cases are separate instantiations of one pair loop, not branches in it.
//
// Integrator: velocity Verlet (kick, drift, force, kick) for positions and angular velocities;
// velocity-dependent forces use the predicted velocity v(t) + dt a(t), second order like the
// rest. Dissipated work W is accumulated from its own definitions, never as "what the energy
// lost": the work the dashpots, the clip and the solvent did on the integrated trajectory
// (Verlet's exact kinetic-energy identity, split by force), plus the spring energy lost at
// each Coulomb rescale and when a contact with a spring opens. E(t) + W(t) - E(0) is then the
// integration error of the springs (pure energy drift when nothing dissipates), second order
// in dt without sliding (~1.3 with many sliding contacts: bench/bench-dem.sh). The box is
// fixed during the run (Lees-Edwards at a fixed tilt: images do not stream), so periodic
// images move with their particles.
#pragma once
#include <string>
#include <vector>

#include "box.hpp"
#include "dem_contact_list.hpp"
#include "vec.hpp"

namespace sj {

enum class SlidingRule { Cap, Lammps };

struct DemParams {
  double kn = 2, kt = 2;          // normal and tangential spring constants
  double zeta_n = 0, zeta_t = 0;  // normal and tangential damping rates (times m_eff: forces)
  double mu = 0;                  // Coulomb friction coefficient
  double eta = 0;                 // solvent drag coefficient: F = -eta v
  double mass = 1;                // of every sphere
  bool clip_normal = true;        // no attraction: F_n = max(0, kn delta + m_eff zeta_n v_n)
  SlidingRule sliding = SlidingRule::Cap;

  // The parts the model has.
  bool tangential() const { return mu > 0 && (kt > 0 || zeta_t > 0); }
  bool history() const { return tangential() && kt > 0; }
  double m_eff() const { return 0.5 * mass; }
};

// The names of the model choices as the tool takes and records them: "clipped" / "linear",
// "cap" / "lammps"; sliding_rule throws UsageError for any other name.
std::string normal_force_name(bool clip_normal);
std::string sliding_rule_name(SlidingRule rule);
SlidingRule sliding_rule(const std::string& name);

// Throws UsageError naming the option when a parameter is impossible (negative, NaN, kn = 0).
void check_params(const DemParams& p);

// The explicit stability bound of the integrator for one linear mode x'' = -w^2 x - c x':
// the largest dt at which the spectral radius of its one-step map stays <= 1 (2/w without
// damping; 1/c without a spring, since the predicted velocity halves explicit Euler's 2/c;
// less for both: 1.24/w at c = w/2). Infinity when w = c = 0.
double stability_bound(double omega, double rate);

// The stiff parts of the model. First as binary modes (what --dt is checked against): the
// normal contact (omega^2 = kn / m_eff, rate zeta_n + eta/m), the tangential contact with
// rotation (effective mass m/7 for solid spheres with lever arm sigma/2: omega^2 = 7 kt / m,
// rate 3.5 zeta_t + eta/m), the solvent (rate eta/m). Then, when z_max > 0, the contact
// network as a whole: a block-Gershgorin bound on the mass-weighted stiffness and damping
// matrices of spheres with at most z_max contacts (per contact the relative contact velocity
// has blocks of norm 1/sqrt(m) for translation and R/sqrt(I) = sqrt(2.5/m) for rotation, so
// lambda <= z_max g max(k, c), g = 2/m without rotation, 2 (1 + sqrt 2.5) sqrt 2.5 / m =
// 8.16/m with it). The network is what makes zeta_n = 30 with friction stiff: ~20 times a
// binary contact.
struct TimeScale {
  std::string part;
  double omega, rate, bound, contact_time;  // contact_time = pi / omega (0 without a spring)
};
struct TimeScales {
  std::vector<TimeScale> parts;  // binary parts, then the network (if any)
  double bound;                  // smallest bound of the binary parts: above it even an
                                 // isolated contact is unstable (refused)
  std::string limiting;          // its part
  double network_bound = 0;      // stability bound of the network estimate (0: none;
                                 // reported only, see default_dt)
  // The default step: 1/50 of the shortest binary contact time pi/omega and 1/10 of the
  // shortest binary damping time 1/rate. Not the network bound: a Gershgorin bound is an upper
  // bound on the stiffest mode, and measured (bisection on dt for the energy-balance limit
  // 1e-2 E(0) over t = 20, N = 2000 at phi = 0.64, mu = 1, bench/RESULTS.md) the packings go
  // unstable 10-25x above it: at zeta_n = 3 at dt = 0.087 (network bound 0.0081, default
  // 0.0168: a margin of 5.2), at zeta_n = 30 at 0.0185 (network 0.00081, default 0.0019: 9.7).
  double default_dt;
};
TimeScales time_scales(const DemParams& p, int z_max = 0);
// Most contacts (overlapping pairs) of any sphere.
int max_coordination(const Box& box, const Positions& x, const std::vector<double>& diameter);

// One contact of the current state (after a step).
struct DemContact {
  int i, j;
  Int3 shift;             // image of j
  double overlap;         // delta
  double normal_force;    // F_n (>= 0 when clipped)
  Vec3 tangential_force;  // on i
  Vec3 spring;            // s (zero without history)
  bool sliding;           // at the Coulomb limit this step
};

// Dissipated work, accumulated (totals, not per particle).
struct DemWork {
  double damping = 0;  // normal and tangential dashpots, and the clip of the normal force
  double sliding = 0;  // spring energy lost at Coulomb rescales and when contacts open
  double solvent = 0;
  double total() const { return damping + sliding + solvent; }
};

// What the state holds now (totals).
struct DemMeasures {
  double kinetic = 0, rotational = 0, normal_spring = 0, tangential_spring = 0;
  double energy() const { return kinetic + rotational + normal_spring + tangential_spring; }
  // Stress in the convention of harmonic.hpp: S = (1/V) sum over contacts F_i d^T (F_i the
  // force on i, d = r_j - r_i), so S(0,2) = (1/V) sum F_x d_z = (1/V) dU/dgamma, positive in
  // steady shear; kinetic part -(1/V) sum m v v^T. With tangential forces S is not symmetric:
  // S(0,2) - S(2,0) = (1/V) sum (d x F_i)_y, the contacts' total torque about y (over the lever
  // arms). LAMMPS's -pxz is S(2,0) + S_kinetic(0,2) (its virial is sum (r_i - r_j)_x F_z).
  // Pressure = -tr(S_contact + S_kinetic) / 3.
  Mat3 stress_contact = Mat3::Zero(), stress_kinetic = Mat3::Zero();
  double pressure = 0;
  long contacts = 0, sliding = 0;
};

class DemSystem {
 public:
  // Spheres at rest at x; forces are evaluated at once. Throws DataError when a sphere could
  // touch its own periodic image (a box narrower than the largest diameter).
  DemSystem(const Box& box, Positions x, std::vector<double> diameter, const DemParams& params, double dt,
            double skin = 0.1);
  // Sets velocities (and angular velocities; empty: zero), clears the tangential springs and
  // the dissipated work, re-evaluates forces and restarts the energy balance from here.
  void set_velocities(const Positions& v, const Positions& omega = {});

  void step();  // one time step; throws NotDoneError when the dynamics blow up

  // Scales every diameter by `factor` at the current positions (isotropic compression by
  // growth, lib/dem_compress), the moments of inertia with them, and re-evaluates the forces.
  // The growth does work on the springs: the energy balance E + W - E(0) moves E(0) by the
  // energy change at fixed positions and velocities, so it stays the integration error.
  // Throws DataError when a sphere would reach its own periodic image.
  void grow(double factor);

  // The spheres in the caller's order (internally they are kept in a spatial order, so that
  // a sphere's neighbours are near it in memory: copies, not references).
  Positions positions() const { return in_caller_order(x_); }
  Positions velocities() const { return in_caller_order(v_); }
  Positions angular_velocities() const { return in_caller_order(w_); }  // all zero without friction
  const Box& box() const { return box_; }
  std::vector<double> diameter() const;
  const DemParams& params() const { return p_; }
  double dt() const { return dt_; }
  long steps() const { return steps_; }
  double time() const { return (double)steps_ * dt_; }

  DemMeasures measure() const;
  const DemWork& dissipated() const { return work_; }
  const std::vector<DemContact>& contacts() const;  // built when asked; i < j, sorted
  Vec3 momentum() const;

  // Energy balance: the energy at the start, and max_t |E(t) + W(t) - E(0)| (absolute) with
  // the time it occurred (checked every step).
  double initial_energy() const { return e0_; }
  double max_balance_error() const { return max_balance_; }
  double max_balance_time() const { return max_balance_time_; }
  // step() throws NotDoneError once |E + W - E(0)| exceeds this fraction of E(0): an unstable
  // many-body mode pumps energy in faster than the dashpots' bookkeeping can hide it.
  void set_balance_limit(double relative) { balance_limit_ = relative; }

  // The contacts of the current state become "initial"; surviving() counts those that have
  // stayed closed at every step since.
  void mark_initial_contacts();
  long initial_contacts() const { return list_.initial_contacts(); }
  long surviving() const { return list_.surviving(); }

  long list_builds() const { return list_.builds(); }
  size_t spring_slots() const { return list_.springs().size(); }  // storage (0 without history)
  long peak_springs() const { return peak_springs_; }             // most contacts holding a spring at once

 private:
  using Pair = DemContactList::Pair;
  Positions in_caller_order(const Positions& internal) const;
  void build_list();
  void maybe_rebuild(double max_displacement2);
  void evaluate(bool advance_springs);
  template <bool kTangential, bool kHistory>
  void pair_loop(bool advance_springs);
  void track_balance(double sum_v2, double sum_iw2);  // the energy balance, from sum v^2 and sum I w^2

  Box box_;
  std::vector<int> order_;  // internal index -> the caller's (cells in Morton order)
  Positions x_, v_, w_, f_, torque_, vp_, wp_, v_old_, w_old_;
  Positions fd_, td_, fs_, fd_old_, td_old_, fs_old_;  // dissipative forces, torques, solvent
  std::vector<double> diameter_, inv_inertia_;
  std::vector<double> inv_inertia3_, half_inv_inertia3_, inertia3_;  // 1/I, (dt/2)/I, I per component
  void expand_inertia();
  DemParams p_;
  double dt_, skin_, rc_;
  double rc_listed_ = 0;  // rc_ when the list was built (growth eats into the skin)
  long steps_ = 0, peak_springs_ = 0;
  DemContactList list_;                       // pairs within rc_ + skin_, their springs and initial contacts
  mutable std::vector<DemContact> contacts_;  // a cache of the touching pairs
  mutable bool contacts_stale_ = true;
  // The listed pairs in contact at the last force evaluation and their forces, one array per
  // quantity; the first touching_count_ entries are this step's, in list order (sorted by i).
  // (Their geometry is recomputed from the positions when asked: they do not move between
  // an evaluation and the next step.)
  struct Touching {
    std::vector<int> k;                 // index into list_.pairs()
    std::vector<double> fn;             // normal force
    std::vector<double> ftx, fty, ftz;  // tangential force on i
    std::vector<double> sliding;        // 1 at the Coulomb limit this step, else 0
    size_t size() const { return k.size(); }
    void resize(size_t n);
  };
  Touching touching_;
  size_t touching_count_ = 0;
  // From the last force evaluation.
  double u_normal_ = 0, u_tangential_ = 0, slip_loss_ = 0;
  long sliding_ = 0;
  DemWork work_;
  double e0_ = 0, max_balance_ = 0, max_balance_time_ = 0, balance_limit_ = 1e-2;
};

// The paper's start (SI): diameters scaled by (1 + compress), so every geometric neighbour
// within sigma + compress touches, then the affine strain step x += dgamma z with the box
// tilt following (Lees-Edwards; the strain is kept exact, the tilt reduced). The box then
// stays fixed.
struct DemStart {
  Box box;
  Positions x;
  std::vector<double> diameter;
};
DemStart prepare_start(const Box& box, const Positions& x, const std::vector<double>& diameter, double compress,
                       double dgamma);

// Jammed or not, from the recorded contact shear stress and contact number (the paper's SI
// Figs. 3-5: stress and Z either decay to zero or stay near their initial values): jammed iff
// the start had contacts and, over the last tenth of the rows (at least the last row), the
// mean Z keeps >= kZFraction of the initial Z and the mean contact shear stress keeps
// >= kStressFraction of the initial one *with its sign* (a stress that flips is not kept).
// When the initial shear stress is negligible against the initial pressure
// (|s0| < kNegligible p0, e.g. --dgamma 0) the pressure takes its place in that test.
struct Verdict {
  static constexpr double kStressFraction = 0.1, kZFraction = 0.5, kNegligible = 1e-3;
  bool jammed = false;
  std::string by = "shear stress";  // or "pressure"
  double stress0 = 0, stress_final = 0, z0 = 0, z_final = 0, window_from = 0;
};
Verdict jamming_verdict(const std::vector<double>& time, const std::vector<double>& stress,
                        const std::vector<double>& pressure, const std::vector<double>& z);

}  // namespace sj
