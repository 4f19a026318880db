// Geometric contacts and what Table I and Fig. 4d of the paper are made of: contact-number
// distribution, mean Z, rattlers, Z without rattlers, global Q6, and the fabric tensor.
//
// A contact is a pair closer than (d_i + d_j)/2 + tol, with tol explicit (the paper reads
// it off g(r): `gofr --log-bins --find-tol`). Rattlers are spheres that cannot carry load
// in a frictionless packing: fewer than D + 1 = 4 contacts, or all contacts in one closed
// half space (some direction n with n.u >= 0 for every contact direction u, so the sphere
// can move along -n without pressing on anyone). Removing a rattler removes its contacts
// from its neighbours, which may make them rattlers: the iterative rule repeats until
// nothing changes. Table I's rattlers are the simpler single pass Z <= 3.
#pragma once
#include <limits>
#include <string>
#include <vector>

#include "box.hpp"
#include "vec.hpp"

namespace sj {

struct Contact {
  int i, j;    // i <= j (i == j: a sphere touching its own periodic image)
  Int3 shift;  // image of j: d = r_j - r_i + box.image(shift)
  Vec3 u;      // unit vector from i towards that image of j
  double gap;  // r - (d_i + d_j)/2; negative for overlaps
};

// More expected contact pairs than this are refused (UsageError naming --tol) before the search.
constexpr double kMaxContactPairs = 5e7;
// Every pair with r < (d_i + d_j)/2 + tol, each once. Throws UsageError for tol < 0.
std::vector<Contact> find_contacts(const Box& box, const Positions& pos, const std::vector<double>& diameter,
                                   double tol);

// Per-sphere contact counts.
std::vector<int> contact_numbers(int n, const std::vector<Contact>& contacts);

// True when every direction lies in one closed half space through the origin (a rattler
// by geometry): no positive combination of the directions balances. `eps` is the
// tolerance on n.u (directions are unit vectors). Empty or fewer than 4: true.
bool in_one_half_space(const std::vector<Vec3>& directions, double eps = 1e-10);

enum class RattlerRule {
  iterative,  // fewer than 4 contacts or all in one half space, removed until none is left
  table1,     // the paper's Table I: Z <= 3, one pass
};
RattlerRule parse_rattler_rule(const std::string& name);  // "iterative" or "table1"

struct Rattlers {
  std::vector<char> is_rattler;  // per sphere
  long count = 0;
  int passes = 0;  // removal passes (1 for table1)
};
Rattlers find_rattlers(int n, const std::vector<Contact>& contacts, RattlerRule rule);

// Fabric tensor R = (1/N) sum_{i != j} u u^T over contacts (each contact counted from both
// ends, so trace R = Z), its eigenvalues C1 >= C2 >= C3, principal directions (columns of
// `directions`, in the same order), and the anisotropy (C1 - C3) / (C1 + C2 + C3).
struct Fabric {
  Mat3 tensor = Mat3::Zero();
  Vec3 eigenvalues = Vec3::Zero();
  Mat3 directions = Mat3::Identity();
  double anisotropy = 0;
};
Fabric fabric_tensor(int n, const std::vector<Contact>& contacts);
Fabric fabric_of(const Mat3& tensor);  // eigen-decomposition of a given (e.g. averaged) tensor

// Everything fabric reports for one configuration.
struct ContactAnalysis {
  long n = 0, contacts = 0;
  double z = 0;                      // mean contact number 2 C / N
  std::vector<double> distribution;  // P(Z = k), k = 0 .. max
  RattlerRule rule = RattlerRule::iterative;
  Rattlers rattlers;
  double rattler_fraction = 0;
  // Z of the non-rattlers: iterative rule, 2 x contacts among non-rattlers / their number
  // (the load-bearing network); table1 rule, the mean full Z of the non-rattlers (Table I).
  // NaN when every sphere is a rattler.
  double z_non_rattler = 0;
  double q6 = 0;  // global Steinhardt Q6 over bonds shorter than q6_cutoff
  long q6_bonds = 0;
  double q6_cutoff = 0;
  double q6_local = std::numeric_limits<double>::quiet_NaN();  // mean local q6 (if asked)
  Fabric fabric;
};
// q6_cutoff <= 0 means "the contacts": mean diameter + tol.
// local_q6 adds the mean of the per-sphere q6 over spheres with bonds (a second pass).
ContactAnalysis analyse_contacts(const Box& box, const Positions& pos, const std::vector<double>& diameter, double tol,
                                 RattlerRule rule, double q6_cutoff = 0, bool local_q6 = false);

}  // namespace sj
