// The DEM's contact law over a block of contacts in vector lanes (internal to lib/dem.cpp;
// included by tests/unit/test_dem_law.cpp, which checks the fast law against the full one and
// the block against one contact at a time). Not a public interface: everything is in an
// unnamed namespace, so each includer gets its own copy.
#pragma once
#include <cmath>
#include <cstddef>

#include "simd.hpp"

namespace sj {
namespace {

// The contact law runs over blocks of this many contacts: a block's inputs (BlockIn) and what
// it gives its spheres (BlockOut), ~12 kB together, stay in the first-level cache (32 was
// faster than 16, 64 and 128: bench/RESULTS.md "Session 11").
constexpr size_t kBlock = 32;

struct Law {
  double kn, kt, mu, h, cn, ct;  // cn, ct: m_eff zeta_n, m_eff zeta_t
  bool clip;
};

// What the law reads per contact, gathered from the pairs and spheres into contiguous arrays
// (so the lanes load them as vectors: a vector gather costs more than the scalar loads).
struct BlockIn {
  double dx[kBlock], dy[kBlock], dz[kBlock];  // d = r_j - r_i + image
  double sigma[kBlock], ri[kBlock], rj[kBlock];
  double vx[kBlock], vy[kBlock], vz[kBlock];  // v_i - v_j, predicted velocities
  double ax[kBlock], ay[kBlock], az[kBlock];  // R_i w_i + R_j w_j, predicted
  double ux[kBlock], uy[kBlock], uz[kBlock];  // the same two at the half step (history only)
  double bx[kBlock], by[kBlock], bz[kBlock];
  double sx[kBlock], sy[kBlock], sz[kBlock];  // spring before the step (history only)
};
// What it gives per contact: what the scatter pass adds to the spheres and the forces that
// measure() and contacts() read.
struct BlockOut {
  double fx[kBlock], fy[kBlock], fz[kBlock];     // force on i (on j: minus it)
  double fdx[kBlock], fdy[kBlock], fdz[kBlock];  // its non-spring part: dashpots, clip
  double tix[kBlock], tiy[kBlock], tiz[kBlock];  // torque on i, R_i n x F_t
  double tjx[kBlock], tjy[kBlock], tjz[kBlock];  // torque on j, R_j n x F_t
  double dix[kBlock], diy[kBlock], diz[kBlock];  // their non-spring parts
  double djx[kBlock], djy[kBlock], djz[kBlock];
  double sx[kBlock], sy[kBlock], sz[kBlock];                    // spring after the step (history only)
  double u_normal[kBlock], u_tangential[kBlock], loss[kBlock];  // spring energies, sliding loss
  double fn[kBlock], ftx[kBlock], fty[kBlock], ftz[kBlock];     // normal, tangential force on i
  double sliding[kBlock];                                       // 1 at the Coulomb limit, else 0
  double redo[kBlock];  // 1: the fast law does not hold for this contact (kFast only)
};

// A row (one contact) of a block copied to another block's row: the contacts the fast law
// leaves to the full one go there and back.
template <typename Block, size_t kRows>
void copy_row(double (Block::*const (&rows)[kRows])[kBlock], const Block& from, size_t a, Block& to, size_t b) {
  for (auto row : rows) (to.*row)[b] = (from.*row)[a];
}
constexpr double (BlockIn::*kInRows[])[kBlock] = {
    &BlockIn::dx, &BlockIn::dy, &BlockIn::dz, &BlockIn::sigma, &BlockIn::ri, &BlockIn::rj, &BlockIn::vx,
    &BlockIn::vy, &BlockIn::vz, &BlockIn::ax, &BlockIn::ay,    &BlockIn::az, &BlockIn::ux, &BlockIn::uy,
    &BlockIn::uz, &BlockIn::bx, &BlockIn::by, &BlockIn::bz,    &BlockIn::sx, &BlockIn::sy, &BlockIn::sz};
constexpr double (BlockOut::*kOutRows[])[kBlock] = {
    &BlockOut::fx,  &BlockOut::fy,  &BlockOut::fz,  &BlockOut::fdx,      &BlockOut::fdy,          &BlockOut::fdz,
    &BlockOut::tix, &BlockOut::tiy, &BlockOut::tiz, &BlockOut::tjx,      &BlockOut::tjy,          &BlockOut::tjz,
    &BlockOut::dix, &BlockOut::diy, &BlockOut::diz, &BlockOut::djx,      &BlockOut::djy,          &BlockOut::djz,
    &BlockOut::sx,  &BlockOut::sy,  &BlockOut::sz,  &BlockOut::u_normal, &BlockOut::u_tangential, &BlockOut::loss,
    &BlockOut::fn,  &BlockOut::ftx, &BlockOut::fty, &BlockOut::ftz,      &BlockOut::sliding};

// The law's parts, one physical step each, as LAMMPS splits its granular models into normal
// and tangential sub-models (GRANULAR/gran_sub_mod_*.cpp): each decides one scalar of a contact
// (a force, a factor, whether it slides), and the block loop below applies it to the contact's
// vectors. They take and return only doubles and structs of at most 16 bytes: a larger struct
// is passed through memory, and a local of the omp simd loop whose address is taken becomes a
// per-lane array (OpenMP lowering runs before inlining), which stops the loop from being
// vectorised. Inlined (SJ_LANE), they cost what one body cost, and their arithmetic is the
// law's, term for term (tests/data/dem_law_golden.txt holds its bits).
#define SJ_LANE __attribute__((always_inline)) inline

// Normal force: Hooke's spring kn delta and the dashpot m_eff zeta_n d(delta)/dt, where
// vn = d(delta)/dt; with law.clip never attractive (a separating contact whose dashpot would
// pull gets 0).
struct NormalForce {
  double fn, fspring;
};
SJ_LANE NormalForce normal_force(double kn, double cn, bool clip, double delta, double vn) {
  const double fspring = kn * delta;
  const double fn = fspring + cn * vn;
  return {(clip & (fn < 0)) ? 0 : fn, fspring};
}

// Spring rotation: the stored spring s turned rigidly into the current tangent plane, its
// length kept (no energy change): after removing the normal part sn n from s (|s|^2 = s2), the
// length is restored by 1/sqrt(1 - c), c = sn^2/s2. c is the squared angle the normal turned in
// one step (~1e-10 in a packing): the series to c^3 is exact to round-off below 1e-4 and saves
// a square root. The fast law takes the series only, and marks a contact beyond it (redo).
// A spring (almost) along the normal has no tangential direction to keep: a round-off
// spring of a head-on contact (|s| ~ 1e-22). It is dropped (keep false) and its energy
// counted as lost (the balance stays closed). A zero spring is "dropped" too, losing nothing.
constexpr double kSeriesLimit = 1e-4;
SJ_LANE double keep_length_series(double c) { return 1 + c * (0.5 + c * (0.375 + c * 0.3125)); }
SJ_LANE bool spring_kept(double s2, double sn) { return sn * sn < (1 - 1e-6) * s2; }
SJ_LANE double turn_angle2(double s2, double sn, bool keep) { return sn * sn / (keep ? s2 : 1); }
template <bool kFast>
SJ_LANE double keep_length_factor(double c) {
  const double series = keep_length_series(c);
  if constexpr (kFast) {
    return series;
  } else {
    const double exact = 1 / std::sqrt(1 - c);
    return c < kSeriesLimit ? series : exact;
  }
}

// Spring advance: the tangential displacement of one step is h times the tangential part of
// the half-step relative velocity of the contact point (applied in the loop, component by
// component: h (u - (u.n) n)).

// Coulomb's cap: a tangential force above mu |F_n| (f2 = |F_t|^2, limit = mu |F_n|) is scaled
// to the limit, its direction kept. The fast law scales nothing: a contact that slides is
// marked for the full law instead.
SJ_LANE bool beyond_coulomb(double f2, double limit) { return f2 > limit * limit; }
SJ_LANE double coulomb_scale(double f2, double limit) {
  const double to_limit = limit / std::sqrt(f2);  // computed in every lane, used where it slides
  return beyond_coulomb(f2, limit) ? to_limit : 1;
}

// The spring after a slip, by the sliding rule (SlidingRule).
// Capped: the spring is rescaled to the Coulomb limit (kt |s| <= mu |F_n|: |s| <= smax =
// limit / kt, s2 = |s|^2); below the limit (the dashpot made the excess) it is kept.
SJ_LANE bool spring_beyond_cap(bool slides, double s2, double smax) { return slides & (s2 > smax * smax); }
SJ_LANE double spring_cap_factor(bool reset, double s2, double smax) {
  const double to_cap = smax / std::sqrt(s2);
  return reset ? to_cap : 1;
}
// LAMMPS gran/hooke/history (written out in the loop, three components): the spring is set
// so that spring and dashpot together give the Coulomb force, s = -(F_t + m_eff zeta_t v_t) /
// kt; a contact with no spring at all slides without a tangential force.

// What a slip dissipated: the work done on the spring over the step, kt (s_start + s_end)/2 . ds
// (the trapezoid that Verlet's kinetic energy registers; work = that dot product / 2), minus the
// change of its energy (change = (|s_end|^2 - |s_start|^2) / 2; negative when the LAMMPS rule
// stores energy taken from the dashpot).
SJ_LANE double slip_loss(double kt, double work, double change) { return kt * (work - change); }

// The contact law of the m contacts of a block, every contact in its own vector lane: no
// branch, each "if" of the law is a select between both outcomes (so clipping and the
// rotation of the springs cost the same whatever their pattern). Sums over contacts are left
// to the scalar scatter pass, in list order, so the result does not depend on the width of
// the lanes: every clone gives the same bits.
//
// kFast: the law of a contact that does not slide and whose spring turned by less than
// sqrt(kSeriesLimit) (nearly every contact of a packing), without the square roots and
// divisions of Coulomb's limit and of a large turn; a contact for which that does not hold is
// marked in out.redo, and pair_loop passes it to the full law (kFast = false). Both give
// the same bits for a contact the fast law holds for.
template <bool kTangential, bool kHistory, bool kAdvance, bool kLammpsRule, bool kFast>
SJ_VECTOR_CLONES void contact_law(const Law& law, const BlockIn& in, size_t m, BlockOut& out) {
  static_assert(kTangential || (!kHistory && !kFast), "a history or a fast law needs a tangential force");
  static_assert(kHistory || (!kAdvance && !kLammpsRule), "advancing and resetting need a spring");
  const double kn = law.kn, kt = law.kt, mu = law.mu, h = law.h, cn = law.cn, ct = law.ct;
  const bool clip = law.clip;
#pragma omp simd
  for (size_t b = 0; b < m; ++b) {
    const double r2 = in.dx[b] * in.dx[b] + in.dy[b] * in.dy[b] + in.dz[b] * in.dz[b];
    const double r = std::sqrt(r2), inv_r = 1 / r;
    const double nx = in.dx[b] * inv_r, ny = in.dy[b] * inv_r, nz = in.dz[b] * inv_r;
    const double delta = in.sigma[b] - r;
    const double ri = in.ri[b], rj = in.rj[b];
    // Relative velocity of i's contact point (predicted velocities).
    double vx = in.vx[b], vy = in.vy[b], vz = in.vz[b];
    if constexpr (kTangential) {  // + (R_i w_i + R_j w_j) x n
      const double ax = in.ax[b], ay = in.ay[b], az = in.az[b];
      vx += ay * nz - az * ny, vy += az * nx - ax * nz, vz += ax * ny - ay * nx;
    }
    const double vn = vx * nx + vy * ny + vz * nz;  // d(delta)/dt
    const NormalForce normal = normal_force(kn, cn, clip, delta, vn);
    const double fspring = normal.fspring, fn = normal.fn;
    out.u_normal[b] = 0.5 * fspring * delta;
    double fix = -fn * nx, fiy = -fn * ny, fiz = -fn * nz;
    const double fdn = fspring - fn;  // the non-spring part of the normal force (dashpot, clip)
    double fdx = fdn * nx, fdy = fdn * ny, fdz = fdn * nz;
    double ftx = 0, fty = 0, ftz = 0, slide = 0;
    double redo = 0;
    if constexpr (kTangential) {
      const double vtx = vx - vn * nx, vty = vy - vn * ny, vtz = vz - vn * nz;
      double sx = 0, sy = 0, sz = 0, s0x = 0, s0y = 0, s0z = 0, dsx = 0, dsy = 0, dsz = 0, loss = 0;
      if constexpr (kHistory) {
        sx = in.sx[b], sy = in.sy[b], sz = in.sz[b];
        if constexpr (kAdvance) {
          // Spring rotation into the current tangent plane (spring_kept, keep_length_factor).
          const double s2 = sx * sx + sy * sy + sz * sz, sn = sx * nx + sy * ny + sz * nz;
          const bool keep = spring_kept(s2, sn);
          const double c = turn_angle2(s2, sn, keep), factor = keep_length_factor<kFast>(c);
          if constexpr (kFast) redo = (keep ? c : 0) >= kSeriesLimit ? 1 : 0;
          sx = keep ? (sx - sn * nx) * factor : 0, sy = keep ? (sy - sn * ny) * factor : 0,
          sz = keep ? (sz - sn * nz) * factor : 0;
          loss = keep ? 0 : 0.5 * kt * s2;
          s0x = sx, s0y = sy, s0z = sz;
          // Spring advance: the tangential displacement of this step, from the half-step
          // velocities u + (R_i w_i + R_j w_j) x n.
          double ux = in.ux[b], uy = in.uy[b], uz = in.uz[b];
          const double ax = in.bx[b], ay = in.by[b], az = in.bz[b];
          ux += ay * nz - az * ny, uy += az * nx - ax * nz, uz += ax * ny - ay * nx;
          const double un = ux * nx + uy * ny + uz * nz;
          dsx = h * (ux - un * nx), dsy = h * (uy - un * ny), dsz = h * (uz - un * nz);
          sx += dsx, sy += dsy, sz += dsz;
        }
        ftx = -kt * sx - ct * vtx, fty = -kt * sy - ct * vty, ftz = -kt * sz - ct * vtz;
      } else {
        ftx = -ct * vtx, fty = -ct * vty, ftz = -ct * vtz;
      }
      // Coulomb's cap (beyond_coulomb, coulomb_scale).
      const double limit = mu * std::fabs(fn), f2 = ftx * ftx + fty * fty + ftz * ftz;
      bool slides = beyond_coulomb(f2, limit);
      if constexpr (kFast) {
        redo = slides ? 1 : redo;
        slides = false;
      } else {
        const double scale = coulomb_scale(f2, limit);
        ftx *= scale, fty *= scale, ftz *= scale;
      }
      slide = slides ? 1 : 0;
      double fdtx = ftx, fdty = fty, fdtz = ftz;  // the non-spring part of the tangential force
      if constexpr (kHistory) {
        // The spring after a slip (SlidingRule), then what sliding dissipated (slip_loss).
        bool reset = false;
        if constexpr (kFast) {
          // (nothing slides)
        } else if constexpr (kLammpsRule) {
          // LAMMPS's reset (see above spring_cap); no spring at all: no tangential force.
          const bool empty = (sx == 0) & (sy == 0) & (sz == 0), none = slides & empty, set = slides & !empty;
          ftx = none ? 0 : ftx, fty = none ? 0 : fty, ftz = none ? 0 : ftz;
          const double rx = -(ftx + ct * vtx) / kt, ry = -(fty + ct * vty) / kt, rz = -(ftz + ct * vtz) / kt;
          sx = set ? rx : sx, sy = set ? ry : sy, sz = set ? rz : sz;
          fdtx = ftx, fdty = fty, fdtz = ftz;
          reset = slides;
        } else {
          // Capped (spring_beyond_cap, spring_cap_factor).
          const double s2 = sx * sx + sy * sy + sz * sz, smax = limit / kt;
          reset = spring_beyond_cap(slides, s2, smax);
          const double g = spring_cap_factor(reset, s2, smax);
          sx *= g, sy *= g, sz *= g;
        }
        const double s2 = sx * sx + sy * sy + sz * sz;
        if constexpr (kAdvance) {  // (a re-evaluation without a step dissipates nothing: it is not counted)
          const double work = 0.5 * ((s0x + sx) * dsx + (s0y + sy) * dsy + (s0z + sz) * dsz);
          const double change = 0.5 * (s2 - (s0x * s0x + s0y * s0y + s0z * s0z));
          loss += reset ? slip_loss(kt, work, change) : 0;
        }
        out.sx[b] = sx, out.sy[b] = sy, out.sz[b] = sz;
        out.u_tangential[b] = 0.5 * kt * s2;
        fdtx += kt * sx, fdty += kt * sy, fdtz += kt * sz;
      } else {
        out.u_tangential[b] = 0;
      }
      out.loss[b] = loss;
      fix += ftx, fiy += fty, fiz += ftz;
      fdx += fdtx, fdy += fdty, fdz += fdtz;
      const double qx = ny * ftz - nz * fty, qy = nz * ftx - nx * ftz, qz = nx * fty - ny * ftx;  // n x F_t
      const double px = ny * fdtz - nz * fdty, py = nz * fdtx - nx * fdtz, pz = nx * fdty - ny * fdtx;
      out.tix[b] = ri * qx, out.tiy[b] = ri * qy, out.tiz[b] = ri * qz;
      out.tjx[b] = rj * qx, out.tjy[b] = rj * qy, out.tjz[b] = rj * qz;
      out.dix[b] = ri * px, out.diy[b] = ri * py, out.diz[b] = ri * pz;
      out.djx[b] = rj * px, out.djy[b] = rj * py, out.djz[b] = rj * pz;
    } else {
      out.u_tangential[b] = 0, out.loss[b] = 0;
    }
    out.fx[b] = fix, out.fy[b] = fiy, out.fz[b] = fiz;
    out.fdx[b] = fdx, out.fdy[b] = fdy, out.fdz[b] = fdz;
    out.fn[b] = fn, out.ftx[b] = ftx, out.fty[b] = fty, out.ftz[b] = ftz, out.sliding[b] = slide;
    if constexpr (kFast) out.redo[b] = redo;
  }
}

#undef SJ_LANE

}  // namespace
}  // namespace sj
