#include "dem_compress.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "errors.hpp"

namespace sj {

namespace {
std::string num(double v) {  // four digits are enough in a message
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}
}  // namespace

void check_iso_params(const IsoParams& p, const DemParams& dem) {
  if (!(p.growth_rate > 0 && p.growth_rate <= 0.1)) throw UsageError("--growth-rate must be in (0, 0.1]");
  if (!(p.p_target > 0 && p.p_target <= 0.1)) throw UsageError("--pressure must be in (0, 0.1] (units kn / sigma)");
  if (!(p.ke_tol > 0 && p.ke_tol < 1)) throw UsageError("--ke-tol must be in (0, 1)");
  if (!(p.max_time > 0) || !std::isfinite(p.max_time)) throw UsageError("--max-time must be positive");
  if (dem.zeta_n == 0 && dem.zeta_t == 0 && dem.eta == 0 && dem.mu == 0)
    throw UsageError(
        "a compression without dissipation (zeta-n = 0, eta = 0, mu = 0) never comes to rest: give "
        "--zeta-n or --eta");
}

IsoResult compress_to_jamming(DemSystem& sys, const IsoParams& p, const IsoObserver& each_check) {
  IsoResult r;
  const double block = (double)p.check_every * sys.dt();
  double contact_p = -sys.measure().stress_contact.trace() / 3;
  for (;;) {
    // The growth rate falls to zero as the pressure approaches the target, so that near
    // jamming the packing is compressed in steps much smaller than the overlaps it holds.
    const double drive = std::max(0.0, 1 - contact_p / p.p_target);
    if (drive > 0) {
      sys.grow(std::exp(p.growth_rate * drive * block));
      r.growth_time += drive * block;
    }
    for (long k = 0; k < p.check_every; ++k) sys.step();
    const DemMeasures m = sys.measure();
    const double phi = packing_fraction(sys.diameter(), sys.box());
    contact_p = -m.stress_contact.trace() / 3;
    const double elastic = m.normal_spring + m.tangential_spring;
    const double moving = m.kinetic;
    if (each_check) each_check(sys, phi, contact_p);
    if (contact_p >= p.p_target) ++r.holds;
    if (contact_p >= 0.5 * p.p_target && elastic > 0 && moving < p.ke_tol * elastic) {
      r.phi = phi, r.pressure = contact_p, r.kinetic_ratio = moving / elastic;
      r.contact_number = 2.0 * (double)m.contacts / (double)sys.positions().size();
      r.time = sys.time(), r.steps = sys.steps();
      return r;
    }
    if (phi > p.phi_max)
      throw NotDoneError("grown to phi = " + num(phi) + " without jamming (above close packing " + num(p.phi_max) +
                         "): the packing never held pressure at rest");
    if (sys.time() > p.max_time)
      throw NotDoneError("not jammed within --max-time " + num(p.max_time) + " (phi = " + num(phi) + ", pressure " +
                         num(contact_p) + ", kinetic/elastic " + num(elastic > 0 ? moving / elastic : 0.0) +
                         "): raise --max-time or --growth-rate, or add damping");
  }
}

}  // namespace sj
