// Microbenchmark: one harmonic force evaluation (pair loop + list check) on a given
// configuration, median over repeats. Usage: bin/bench-force-eval FILE [REPEATS] [SKIN] [THREADS]
#include "harmonic.hpp"
#include "particle_io.hpp"

#include <algorithm>
#include <ctime>
#include <cstdio>
#include <vector>

using namespace sj;

static double wall_seconds() {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static double cpu_seconds() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: bench-force-eval FILE [REPEATS] [SKIN] [THREADS]\n");
    return 2;
  }
  const ParticleData d = read_particles(argv[1]);
  const int repeats = argc > 2 ? std::atoi(argv[2]) : 2000;
  Positions x = d.last().position;
  const double skin = argc > 3 ? std::atof(argv[3]) : 0.1;
  HarmonicSpheres sys(d.last().box, x, d.diameter, 1, 1e-5, skin);
  const int threads = argc > 4 ? std::atoi(argv[4]) : 1;
  sys.set_threads(threads);
  std::vector<double> f(3 * x.size());
  sys.energy_forces(x[0].data(), f.data());  // builds the list
  std::vector<double> t;
  for (int r = 0; r < 15; ++r) {
    // Thread CPU time, not wall time: these machines are shared, and a wall clock
    // counts the time other jobs hold the core. With threads, the wall time (of a run that
    // owns the cores) is what counts.
    const double a = threads > 1 ? wall_seconds() : cpu_seconds();
    for (int k = 0; k < repeats; ++k) sys.energy_forces(x[0].data(), f.data());
    t.push_back(((threads > 1 ? wall_seconds() : cpu_seconds()) - a) / repeats);
  }
  std::sort(t.begin(), t.end());
  const Measures m = sys.measure(x[0].data(), 1e-5);
  std::printf("{\"n\": %zu, \"threads\": %d, \"phi\": %.4f, \"skin\": %g, \"pairs_per_particle\": %.3f, \"contacts_per_particle\": %.3f, \"force_eval_us\": %.3f, \"min_us\": %.3f}\n",
              x.size(), threads, packing_fraction(d.diameter, d.last().box), skin, (double)sys.listed_pairs() / x.size(), 2.0 * m.overlapping / x.size(), 1e6 * t[t.size() / 2],
              1e6 * t[0]);
  return 0;
}
