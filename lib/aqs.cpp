#include "aqs.hpp"

#include <cmath>
#include <sstream>

#include "errors.hpp"

namespace sj {

void check_strain_step(double dgamma, const Box& box) {
  if (!(dgamma > 0) || !std::isfinite(dgamma)) throw UsageError("--dgamma must be positive and finite");
  // A particle at height z moves by dgamma z; positions go up to ~2 L (tilted box). Ask
  // for at least 256 units in the last place at the box size, so that the affine step is
  // resolved to better than 0.4 %.
  const double size = 2 * std::max({box.lx(), box.ly(), box.lz()});
  const double ulp = std::nextafter(size, 2 * size) - size;
  const double typical = dgamma * 0.5 * box.lz();
  if (typical < 256 * ulp) {
    std::ostringstream m;
    m << "--dgamma " << dgamma << " moves particles by ~" << typical << ", below the resolution of positions (" << ulp
      << " at |x| ~ " << size
      << "): the affine step would be lost in round-off; use --dgamma >= " << 256 * ulp / (0.5 * box.lz());
    throw NotDoneError(m.str());
  }
  if (dgamma > 0.1) throw NotDoneError("--dgamma above 0.1 is not quasistatic; use smaller steps");
}

AqsShear::AqsShear(HarmonicSpheres& system, Positions& x, const AqsOptions& options, double strain0, long step0)
    : system_(system), x_(x), options_(options), strain0_(strain0), step_(step0) {
  check_strain_step(options.dgamma, system.box());
}

void AqsShear::minimise_and_measure() {
  double* x = flat(x_);
  last_.min = minimize(system_, x, options_.min, work_);
  last_.after = system_.measure(x, options_.contact_tol);
  if (!last_.min.converged) {
    std::ostringstream m;
    m << "minimisation at strain " << last_.strain << " (step " << last_.step << ") stopped by " << last_.min.stopped
      << " at |F|_2 = " << last_.min.residual << " > --ftol " << options_.min.ftol << " after " << last_.min.evaluations
      << " force evaluations; the round-off floor here is about "
      << 1e-16 * std::sqrt((double)x_.size()) * last_.after.force_scale << ": raise --ftol or --max-iterations";
    throw NotDoneError(m.str());
  }
}

const AqsStep& AqsShear::relax() {
  last_ = AqsStep{};
  last_.step = step_;
  last_.strain = system_.box().shear_strain();
  last_.before = system_.measure(flat(x_), options_.contact_tol);
  minimise_and_measure();
  return last_;
}

const AqsStep& AqsShear::step() {
  ++step_;
  last_ = AqsStep{};
  last_.step = step_;
  last_.strain = strain_of(step_);
  system_.shear_to(last_.strain, x_);
  last_.before = system_.measure(flat(x_), options_.contact_tol);
  minimise_and_measure();
  return last_;
}

}  // namespace sj
