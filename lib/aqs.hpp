// Athermal quasistatic shear (the paper's Methods): repeat
//   (1) an affine simple-shear step x += dgamma z in a Lees-Edwards (tilted) box,
//   (2) energy minimisation at fixed box to |F|_2 <= ftol,
// measuring energy, pressure, shear stress and contact numbers before the minimisation
// (where the paper measures stress: minimised states carry almost none) and after it.
//
// The strain after step k is computed as gamma_0 + k dgamma, never accumulated, so a
// million steps of 5e-12 land on the right strain.
#pragma once
#include <string>
#include <vector>

#include "harmonic.hpp"
#include "minimize.hpp"

namespace sj {

struct AqsOptions {
  double dgamma = 5e-5;
  double contact_tol = 1e-5;  // geometric contacts: r < sigma_ij + contact_tol
  MinimizeOptions min;
};

struct AqsStep {
  long step = 0;  // steps since the start of the run chain (survives --resume)
  double strain = 0;
  Measures before, after;
  MinimizeResult min;
};

class AqsShear {
 public:
  // `step0` steps of `dgamma` have already been done from `strain0` (for resumed runs).
  AqsShear(HarmonicSpheres& system, Positions& x, const AqsOptions& options, double strain0, long step0);
  // One AQS step; throws NotDoneError if the minimiser cannot reach ftol.
  const AqsStep& step();
  // Minimise at the current strain without shearing (the state before step 1).
  const AqsStep& relax();
  const AqsStep& last() const { return last_; }
  double strain_of(long step) const { return strain0_ + (double)step * options_.dgamma; }
  long steps() const { return step_; }

 private:
  void minimise_and_measure();
  HarmonicSpheres& system_;
  Positions& x_;
  AqsOptions options_;
  double strain0_;
  long step_;
  AqsStep last_;
  MinimizeWorkspace work_;
};

// Refuses what cannot be integrated as asked: a strain step below the resolution of the
// positions (the affine displacement dgamma * lz must be well above the spacing of
// doubles at the box size), or a force tolerance below the round-off floor.
void check_strain_step(double dgamma, const Box& box);

}  // namespace sj
