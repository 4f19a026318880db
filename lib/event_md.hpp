// Event-driven molecular dynamics of hard spheres whose diameters grow linearly in time:
// the engine under the Lubachevsky-Stillinger protocol (ls_compress.hpp) and, at zero
// growth, plain hard-sphere EDMD.
//
// Units: unit mass, lengths as in the input. Diameters are d_i(t) = d0_i * s(t) with the
// common scale s(t) = s_base + k t: linear growth in time. The compression rate is given
// as Skoge et al.'s (2006) g = (dR/dt) / v_rms with R the (mean) radius and
// v_rms = sqrt(<|v|^2>) the 3D root-mean-square speed, which rescaling holds at 1; so the
// mean diameter grows as d<D>/dt = 2 g, i.e. k = 2 g / <d0>, and
// d(phi)/dt = 3 phi (d<D>/dt) / <D> = 6 g phi / <D>.
//
// Collision rule (LS): at contact the surfaces move apart at the growth rate
// a_ij = d(sigma_ij)/dt, so the collision is elastic in the frame of the moving surfaces:
// the normal relative velocity v_n becomes 2 a_ij - v_n. Each such collision adds the
// energy a_ij (a_ij - v_n) (about 2g per collision, 2g per collision cycle relative), so
// velocities are rescaled to v_rms = 1 whenever the kinetic energy has grown by a
// fraction `temperature_tol` (the effective rate then stays within ~tol/2 of g). At g = 0
// collisions are elastic and energy is conserved to round-off.
//
// Events: one per particle (its earliest collision, or its leaving its neighbour shell),
// kept in a tournament tree (event_queue.hpp); a stale event (its partner has collided
// since) is recognised by the partner's collision counter and re-predicted when it
// comes up (Smallenburg's scheme). Neighbour lists (Verlet lists with a shell of radius
// delta around each sphere's position when it was last listed) replace cell crossings: a
// pair not in the lists is farther apart than sigma0_ij s_list + 2 delta, so it cannot
// touch before one sphere leaves its shell or the diameters pass s_list. A sphere leaving
// its shell is relisted alone (new centre, a cell-grid query, its neighbours' lists
// updated); the diameters passing s_list, or a pressure that calls for a smaller shell,
// rebuild every list (positions wrapped, the library's CellGrid, which handles any tilt,
// every event re-predicted). Pairs carry their lattice image shift, so the box may be
// triclinic at any tilt, and small boxes (N = 2, 4, ...) with several
// images of one neighbour work too.
//
// Memory layout (the cost is cache misses beyond N ~ 4000): at every rebuild the spheres
// are renumbered in Morton order of cells of one diameter, so a sphere's neighbours, their
// lists and their queue leaves sit near it; outputs and collision records are mapped back
// to the input order. Lists are one flat array (fixed stride per sphere) of 8-byte
// entries, the image shift an index into a small table of lattice vectors.
//
// Round-off near jamming: gaps are ~3/P of a diameter (1e-12 at P = 1e12) and a pair
// predicted at contact may be found a few ulps inside it. Such a pair is treated as
// touching (colliding now if it approaches, re-colliding when the growth catches up if it
// recedes), and every collision leaves the pair separating at least at kMinSeparation in
// the surface frame, so no pair is ever left overlapping and no zero-time loop can form.
// ls_compress shrinks the final diameters by the last round-off overlap, if any.
#pragma once
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "box.hpp"
#include "event_queue.hpp"
#include "neighbors.hpp"
#include "vec.hpp"

namespace sj {

constexpr double kNoEvent = std::numeric_limits<double>::infinity();
// Smallest separation speed of a pair after a collision, in units of v_rms = 1.
constexpr double kMinSeparation = 1e-12;

// Time until two growing spheres touch: |dr + dv t| = sigma + a t, with dr = r_j - r_i,
// dv = v_j - v_i, sigma the current contact distance and a = d(sigma)/dt >= 0.
// Smallest t >= 0, or kNoEvent; also kNoEvent when t is certainly >= `limit` (the caller's
// best so far: this skips the square root for most candidates). Pairs at or inside
// contact by round-off (|dr| <= sigma) count as touching: 0 if they approach in the frame
// of the growing surfaces, else the time at which the growth catches up with them again.
inline double collision_time(const Vec3& dr, const Vec3& dv, double sigma, double a, double limit = kNoEvent) {
  const double b = dr.dot(dv) - sigma * a;    // half the rate of change of |dr|^2 - sigma^2
  const double A = dv.squaredNorm() - a * a;  // > 0: relative motion outruns the growth
  const double C = dr.squaredNorm() - sigma * sigma;
  if (C <= 0) {
    if (b < 0) return 0;
    return A < 0 ? -2 * b / A : kNoEvent;
  }
  if (b >= 0) {
    if (A >= 0) return kNoEvent;
  } else if (A >= 0 && C >= -2 * b * limit) {
    return kNoEvent;  // then sqrt(D) <= -b, so t >= C / (-2 b) >= limit
  }
  const double D = b * b - A * C;
  if (D < 0) return kNoEvent;
  // The smaller positive root in the form without cancellation: C / (-b + sqrt(D)).
  return C / (-b + std::sqrt(D));
}

// Time until a sphere at offset c from its shell centre, moving at v, is at distance delta.
inline double shell_exit_time(const Vec3& c, const Vec3& v, double delta) {
  const double v2 = v.squaredNorm();
  if (v2 == 0) return kNoEvent;
  const double cv = c.dot(v), cc = c.squaredNorm() - delta * delta;
  if (cc >= 0) return 0;
  return (-cv + std::sqrt(cv * cv - v2 * cc)) / v2;
}

// When velocities are rescaled to v_rms = 1 during growth (at g = 0 never: energy is
// conserved). heating: whenever the kinetic energy has grown by temperature_tol, so the
// effective rate g / v_rms stays within about tol / 2 of g. cycle: once every N/2
// collisions whatever the heating, as in the reference code of Skoge et al. (2006); at
// g = 0.1 the gas heats by ~20-40 % per cycle in between, so the effective rate is lower
// and phi_J higher (0.601 against 0.587 at N = 2000).
enum class RescaleSchedule { heating, cycle };
RescaleSchedule parse_rescale_schedule(const std::string& name);  // "heating" or "cycle"
const char* schedule_name(RescaleSchedule s);

struct EventMDOptions {
  double rate = 0;  // g = (dR/dt) / v_rms, R the mean radius (see above)
  RescaleSchedule rescale = RescaleSchedule::heating;
  double temperature_tol = 0.1;  // heating: rescale to v_rms = 1 when K grew by this fraction
  // Neighbour shell radius delta in units of the mean diameter; <= 0: chosen at each
  // rebuild from the last measured pressure (about the cage size).
  double shell = 0;
};

// What happened during one call of run(): the raw sums for pressure and growth.
struct WindowStats {
  long long collisions = 0;
  double virial = 0;            // sum over collisions of |r_ij| * impulse
  double kinetic_integral = 0;  // integral of the kinetic energy over time
  double time = 0;              // simulation time spent
  double s_start = 0, s_end = 0;
  // Reduced pressure P / (rho kT) = PV / (N kT) = 1 + virial / (2 kinetic_integral).
  // No time elapsed but momentum transferred: a jammed chain colliding at zero intervals.
  double reduced_pressure() const {
    if (kinetic_integral > 0) return 1 + virial / (2 * kinetic_integral);
    return virial > 0 ? kNoEvent : NAN;
  }
  double relative_growth() const { return s_start > 0 ? (s_end - s_start) / s_start : 0; }
};

// One collision, for tests and diagnostics.
struct CollisionRecord {
  double time;  // total simulation time
  int i, j;
  double impulse;  // magnitude of the momentum given to j (and taken from i)
};

// Neighbour shell radius delta = kShellFactor D / (Z - 1), within [kShellMin, kShellMax] D.
constexpr double kShellFactor = 1.5, kShellMin = 0.01, kShellMax = 0.3;

// Where run() stopped before doing all its collisions.
enum class RunLimit { none, scale, time, self_contact };

class EventMD {
 public:
  // velocity empty: Maxwell-Boltzmann velocities from (seed, "ls-velocities"). Either way
  // the centre-of-mass velocity is removed and v_rms set to 1. The configuration must be
  // free of overlaps (round-off contacts are fine).
  EventMD(const Box& box, const Positions& position, const std::vector<double>& diameter, const Positions& velocity,
          const EventMDOptions& options, uint64_t seed = 1);

  // Processes events until `collisions` more collisions happened, or the diameter scale
  // reaches s_stop (if > 0; the state is then exactly there), or the total time reaches
  // t_stop (if > 0), or a sphere touches its own periodic image (the growth cannot go on).
  WindowStats run(long long collisions, double s_stop = 0, double t_stop = 0);
  RunLimit last_limit() const { return limit_; }

  // Current state, every sphere brought to the current time and wrapped into the box.
  Positions positions() const;
  Positions velocities() const;
  std::vector<double> diameters() const;
  double scale() const { return scale_at(t_); }  // s(t): diameters are d0 * s
  double total_time() const { return t_offset_ + t_; }
  double packing_fraction() const;
  double kinetic_energy() const;  // recomputed from the velocities
  Vec3 momentum() const;
  // Largest displacement of any sphere since the start (accumulated v dt, so it resolves
  // displacements far below the precision of the positions themselves).
  double max_displacement() const;
  // Mean of |displacement|^2 since the start (same accumulation): the structural
  // relaxation of a fluid is done once it is about a diameter squared.
  double mean_square_displacement() const;
  // Smallest r_ij / sigma_ij(t) over neighbour-list pairs (every pair that can be close).
  double min_contact_ratio() const;
  // Scale at which the spheres touch their own periodic images (the growth limit of tiny
  // boxes); infinity when the box is large.
  double self_contact_scale() const { return self_scale_; }

  long long collisions() const { return collisions_; }
  long long rebuilds() const { return rebuilds_; }
  long long relists() const { return relists_; }
  long long rescales() const { return rescales_; }
  long long stale_events() const { return stale_; }
  double mean_neighbours() const;
  double shell() const { return delta_; }
  double growth_per_time() const { return k_; }  // ds/dt
  double mean_initial_diameter() const { return d0_mean_; }
  int size() const { return n_; }

  std::function<void(const CollisionRecord&)> on_collision;  // optional observer (tests)

 private:
  // Everything the inner loop touches about one sphere, in one cache line.
  struct alignas(64) Sphere {
    Vec3 r;  // position at local time t
    double t;
    Vec3 v;
    uint32_t count;  // collisions so far (stale-event test)
  };
  // A listed neighbour: 8 bytes, so a typical list (~8 entries) is one cache line. The
  // lattice image shift is an index into shift_ (a few dozen distinct vectors, hot in L1)
  // rather than the vector itself: d = r_j - r_i + shift_[shift].
  struct Neighbour {
    int j;
    int shift;
  };
  // The pending event of one sphere: collision with (partner, shift), or leaving its
  // shell (partner -1).
  struct Event {
    int partner;
    uint32_t partner_count;  // the partner's counter when predicted
    int shift;
  };
  double scale_at(double t) const { return s_base_ + k_ * t; }
  void advance(Sphere& p, int i) {  // bring sphere i to the current time
    const double dt = t_ - p.t;
    p.r += p.v * dt;
    moved_[(size_t)i] += p.v * dt;
    p.t = t_;
  }
  void synchronise();              // every sphere to t_, then the time origin moved to t_
  void rebuild();                  // wrap, new cell grid and neighbour lists, every event re-predicted
  void relist(int i);              // sphere i left its shell: new centre, new list (local)
  void sort_spatially();           // renumber the spheres in Morton order of their cells
  int shift_index(const Int3& n);  // index of the lattice shift H n in shift_ (added if new)
  void add_neighbour(int i, int j, int shift);
  void remove_neighbour(int i, int j);
  void set_capacity(int cap);  // re-lay the lists at `cap` entries per sphere
  const Neighbour* list_begin(int i) const { return &nbr_[(size_t)i * (size_t)cap_]; }
  const Neighbour* list_end(int i) const { return list_begin(i) + nbn_[(size_t)i]; }
  void rescale_velocities();
  double predict_time(int i, Event& ev) const;  // sphere i must be at t_
  template <bool kMono>
  int earliest_collision(int i, double best) const;
  mutable double pair_time_ = 0;       // earliest_collision()'s time (a second return value)
  mutable std::vector<double> roots_;  // earliest_collision()'s per-candidate b, A, C and roots
  void predict(int i) {
    Event& ev = event_[(size_t)i];
    queue_.set(i, t_ + predict_time(i, ev));
  }
  void predict_all();
  double collide(int i);                // returns the virial |r_ij| J
  double shell_radius(double z) const;  // for reduced pressure z (<= 1: not known yet)
  void check_shell();                   // every cycle: new lists if the pressure calls for a smaller shell
  void update_horizon();

  int n_;
  Box box_;
  EventMDOptions opt_;
  // Spheres are stored in spatial (Morton) order, renumbered at every rebuild so that a
  // sphere's neighbours, their lists and their queue leaves sit near it in memory: in
  // input order they are scattered, and beyond N ~ 4000 every neighbour was a cache miss.
  // id_[k] is the input index of the sphere in slot k; everything public (positions,
  // diameters, collision records) is reported in input order.
  std::vector<int> id_;
  std::vector<double> d0_;  // initial diameters (slot order)
  double d0_mean_ = 1, d0_max_ = 1, d0_cube_sum_ = 0;
  bool monodisperse_ = true;
  std::vector<Sphere> sp_;
  Positions centre_, moved_;
  std::vector<Event> event_;
  EventQueue queue_;
  // Neighbour lists, flat: sphere i's list is nbr_[i cap_ .. i cap_ + nbn_[i]) (no pointer
  // chase, and lists of nearby spheres are adjacent); cap_ grows when a relist needs it.
  std::vector<Neighbour> nbr_;
  std::vector<int> nbn_;
  int cap_ = 0;
  // The lattice shifts in use since the last rebuild, and a direct index for small ones.
  Positions shift_;
  std::vector<Int3> shift_key_;
  static constexpr int kShiftRange = 3;  // components in [-3, 3] are indexed directly
  std::vector<int> shift_lookup_;
  std::unique_ptr<CellGrid> grid_;  // of the shell centres

  double t_ = 0, t_offset_ = 0;  // time since the last synchronisation, and before it
  double s_base_ = 1, k_ = 0;    // s(t) = s_base + k t
  double s_list_ = 1;            // lists valid while s < s_list (pair cutoff sigma0 s_list + 2 delta)
  double self_scale_ = kNoEvent;
  double delta_ = 0.1;  // shell radius of the current lists
  double kinetic_ = 0, kinetic_target_ = 0;
  // Pressure over the last cycle, for the shell choice.
  double virial_sum_ = 0, kinetic_sum_ = 0, recent_pressure_ = 0;
  int until_shell_check_ = 1;
  int until_rescale_ = 1;  // collisions left before a per-cycle rescale
  // The next global event (lists expire, requested stop, self contact), relative to t_.
  double horizon_ = kNoEvent, s_stop_ = 0, t_stop_ = 0;
  int horizon_kind_ = 0;
  RunLimit limit_ = RunLimit::none;
  long long collisions_ = 0, rebuilds_ = 0, relists_ = 0, rescales_ = 0, stale_ = 0;
};

}  // namespace sj
