// force-balance: can a packing's contacts carry a force network in static equilibrium with
// Coulomb friction mu, from the geometry alone? Feasibility at --mu, or the least mu
// (--find-mu) bracketed between an inscribed and a circumscribed polygonal friction cone,
// by linear programming (lib/force_balance, COIN-OR CLP; docs/force-balance.md).
#include <cmath>
#include <limits>
#include <memory>

#include "cli.hpp"
#include "force_balance.hpp"
#include "force_witness.hpp"
#include "particle_io.hpp"
#include "stats.hpp"
#include "table.hpp"

using namespace sj;

namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kPi = 3.14159265358979323846;

// What the run asks of each frame.
struct Request {
  bool find_mu = false;
  double mu = 0;
  int facets = 16;
  bool inscribed = true, circumscribed = true;  // the polygons to solve (--cone)
  MuSearchSettings search;
  bool backbone = false;
  double balance_tol = 0;
  LpStrategy strategy;
  std::string guess = "auto";  // --guess: file, none or auto
  WitnessSettings witness;
  bool witness_search = false;  // --mu-search witness: --find-mu's tests by witness searches
  bool lp_fallback = false;     // --lp-fallback: the LP decides a witness test left open
};

// One frame's answer.
struct FrameResult {
  size_t frame = 0;
  long spheres = 0, contacts = 0, rattlers = 0, lp_spheres = 0, lp_contacts = 0;
  std::string contact_source;
  std::string verdict;  // for the true Coulomb cone: feasible, infeasible or undecided
  double mu = kNaN;     // the friction coefficient of the returned network
  std::string solution_cone = "none";
  // --mu: feasibility in each polygon (-1 not solved); --find-mu: the brackets.
  int inscribed_feasible = -1, circumscribed_feasible = -1;
  double inscribed_lo = kNaN, inscribed_hi = kNaN, circumscribed_lo = kNaN, circumscribed_hi = kNaN;
  double gap = kNaN;  // (upper bound - lower bound) / upper bound on the true mu_min
  long backbone = -1;
  int backbone_wrap_rank = -1, wrap_rank = 0;
  LpWork work;
  BalanceResidual residual;
  ContactNetwork network;
  ContactForces forces;
  std::vector<char> rattler;   // geometric rattler, or (with --backbone) outside the backbone
  std::string guess = "none";  // the file's forces tried as a witness first (--guess), or none
  Witness witness;
  // --find-mu from the file's forces (find_mu_min_from_guess): the true cone's bracket.
  bool guessed_search = false;
  GuessedMuSearch search;
  double exact_lo = kNaN, exact_hi = kNaN;
};

// The file's own contact forces as the witness's guess (--guess): dem-friction's
// normal_force with tangential_force_x/_y/_z (the force on j), or aqs-shear's harmonic
// `force` (normal only). Only for the file's own contact list, whose order the network keeps.
// Empty when the file has no forces.
ContactForces file_guess(const ParticleData& data, size_t contacts, std::string& kind) {
  ContactForces g;
  const auto& d = data.contacts.data;
  auto column = [&](const char* name) -> const std::vector<double>* {
    auto it = d.find(name);
    return it != d.end() && it->second.size() == contacts ? &it->second : nullptr;
  };
  const std::vector<double>* fn = column("normal_force");
  if (!fn) fn = column("force");
  if (!fn) return g;
  const std::vector<double>*fx = column("tangential_force_x"), *fy = column("tangential_force_y"),
        *fz = column("tangential_force_z");
  const bool tangential = fx && fy && fz;
  kind = tangential ? "file normal and tangential forces" : "file normal forces";
  g.normal.resize(contacts), g.tangential.assign(contacts, Vec3::Zero());
  for (size_t c = 0; c < contacts; ++c) {
    g.normal[c] = std::isfinite((*fn)[c]) ? std::max((*fn)[c], 0.0) : 0.0;  // a stretched contact pulls: no load
    if (tangential) g.tangential[c] = Vec3((*fx)[c], (*fy)[c], (*fz)[c]);
  }
  return g;
}

// A guess from geometry alone (--guess uniform), for states without forces (an AQS steady state
// below jamming, geometric contacts): the same normal force on every contact, no tangential
// force. Douglas-Rachford's first step projects it onto the balanced networks, so the search
// starts from the balanced network nearest a uniform load (least squares).
ContactForces uniform_guess(size_t contacts) {
  ContactForces g;
  g.normal.assign(contacts, 1.0), g.tangential.assign(contacts, Vec3::Zero());
  return g;
}

// The contact network of a frame: the file's list (last frame only) or geometric.
ContactNetwork network_of(const ParticleData& data, size_t k, const std::string& which, double tol,
                          const std::string& where, std::string& source) {
  const Frame& f = data.frames[k];
  const bool last = k + 1 == data.frames.size();
  const bool use_file = which == "file" || (which == "auto" && last && data.contacts.has_list());
  if (use_file) {
    if (!data.contacts.has_list())
      throw DataError(where, "--contacts-from file: the file has no contact list (/connectivity/contacts)");
    if (!last)
      throw UsageError(
          "--contacts-from file: the file's contacts belong to its last frame; use --frames last or --contacts-from "
          "geometric");
    source = "file";
    return listed_network(f.box, f.position, data.diameter, data.contacts.pairs, where);
  }
  source = "geometric";
  if (!std::isfinite(tol))
    throw UsageError("--tol is required for geometric contacts (the contact tolerance; see gofr --find-tol)" +
                     std::string(which == "auto" ? ": the file has no contact list" : ""));
  return geometric_network(f.box, f.position, data.diameter, tol);
}

FrameResult analyse_frame(const ParticleData& data, size_t k, const Request& q, const std::string& which, double tol,
                          const std::string& where, const Run& run) {
  FrameResult r;
  r.frame = k;
  r.network = network_of(data, k, which, tol, where, r.contact_source);
  const ContactNetwork& net = r.network;
  r.spheres = net.spheres, r.contacts = (long)net.contacts.size();
  ContactForces guess;
  if (q.guess == "uniform") {
    guess = uniform_guess(net.contacts.size());
    r.guess = "uniform normal forces";
  } else if (q.guess != "none" && r.contact_source == "file") {
    guess = file_guess(data, net.contacts.size(), r.guess);
  }
  if (q.guess == "file" && guess.normal.empty())
    throw DataError(where, "--guess file: the file's contact list has no forces (normal_force or force)");
  if (q.witness_search && guess.normal.empty())
    throw DataError(where,
                    "--mu-search witness: the file's contact list has no forces (normal_force or force) "
                    "to start from (--guess uniform starts from geometry alone)");

  const double shrink = std::cos(kPi / q.facets);  // circumscribed(mu) = inscribed(mu / shrink)

  // The LPs, built when first needed: frictionless (its own rattler rule) and frictional.
  std::unique_ptr<GeometricRattlers> rattlers0, rattlers;
  std::unique_ptr<ForceBalanceLp> lp0, lp;
  auto frictionless_lp = [&]() -> ForceBalanceLp& {
    if (!lp0) {
      rattlers0.reset(new GeometricRattlers(find_geometric_rattlers(net, true, q.balance_tol == 0)));
      lp0.reset(new ForceBalanceLp(net, *rattlers0, true, 0, q.strategy, q.balance_tol));
    }
    return *lp0;
  };
  auto frictional_lp = [&]() -> ForceBalanceLp& {
    if (!lp) {
      rattlers.reset(new GeometricRattlers(find_geometric_rattlers(net, false)));
      lp.reset(new ForceBalanceLp(net, *rattlers, false, q.facets, q.strategy, q.balance_tol));
    }
    return *lp;
  };

  // The LP whose network is returned, and at which mu / polygon.
  ForceBalanceLp* chosen = nullptr;
  ConePolygon chosen_polygon = ConePolygon::inscribed;
  // --mu with the file's forces: first the balanced network near them (lib/force_witness), in
  // the true cone |f_t| <= mu f_n. Found, it is the answer (feasible) and no LP runs; else the LP
  // decides. Not with --network least-friction: that asks for one particular network, the LP's.
  if (!q.find_mu && !guess.normal.empty() && q.search.choice == NetworkChoice::vertex) {
    ForceBalanceLp& l = q.mu == 0 ? frictionless_lp() : frictional_lp();
    r.witness = balanced_network_near(net, q.mu == 0 ? *rattlers0 : *rattlers, guess, q.mu, q.witness);
    run.progress("frame " + std::to_string(k) + ": witness " + r.witness.stopped + " after " +
                 std::to_string(r.witness.rounds) + " rounds, " + num(r.witness.seconds) + " s (guess balanced to " +
                 num(r.witness.guess_residual_force) + " of its mean force)" +
                 (r.witness.found || r.witness.infeasible ? "" : "; the LP decides"));
    if (r.witness.infeasible) {
      // The opposite certificate (lib/force_witness.hpp): no network in the true cone, so none in
      // the inscribed polygon either; the circumscribed one is not decided by it.
      chosen = &l;
      r.verdict = "infeasible", r.mu = q.mu, r.forces = r.witness.forces;  // zero
      if (q.inscribed || q.mu == 0) r.inscribed_feasible = 0;
      if (q.mu == 0) r.circumscribed_feasible = 0;
    }
    if (r.witness.found) {
      chosen = &l;
      r.verdict = "feasible", r.mu = q.mu, r.solution_cone = "exact", r.forces = r.witness.forces;
      // Inside the circumscribed polygon; inside the inscribed one only if mu = 0 (no polygon).
      if (q.circumscribed) r.circumscribed_feasible = 1;
      if (q.mu == 0) r.inscribed_feasible = 1;
    }
  }
  if (r.witness.found || r.witness.infeasible) {
    // answered above
  } else if (!q.find_mu && q.mu == 0) {
    chosen = &frictionless_lp();
    const bool ok = chosen->solve(0, ConePolygon::inscribed);
    r.verdict = ok ? "feasible" : "infeasible";
    r.inscribed_feasible = r.circumscribed_feasible = ok;  // mu = 0: no polygon, the exact cone
    r.mu = 0, r.solution_cone = "exact";
    r.forces = chosen->forces();
  } else if (!q.find_mu) {
    ForceBalanceLp& f = frictional_lp();
    chosen = &f;
    r.mu = q.mu;
    // The verdict from feasibility solves (the vertex network); the least-friction network,
    // when asked for, afterwards: a frictionless one if the geometry has one (the cheap
    // frictionless LP), else the frictional LP's second solve.
    if (q.inscribed) r.inscribed_feasible = f.solve(q.mu, ConePolygon::inscribed);
    if (r.inscribed_feasible == 1) {
      r.verdict = "feasible", r.solution_cone = "inscribed";
      if (q.circumscribed) r.circumscribed_feasible = 1;  // the inscribed polygon is inside it
    } else if (q.circumscribed) {
      r.circumscribed_feasible = f.solve(q.mu, ConePolygon::circumscribed);
      r.verdict = r.circumscribed_feasible ? "undecided" : "infeasible";
      if (r.circumscribed_feasible) r.solution_cone = "circumscribed", chosen_polygon = ConePolygon::circumscribed;
    } else {
      r.verdict = "undecided";
    }
    r.forces = f.forces();  // zero when no polygon balanced
    if (r.solution_cone != "none" && q.search.choice == NetworkChoice::least_friction) {
      // (The rattlers and the backbone stay those of the frictional LP at mu.)
      if (frictionless_lp().solve(0, ConePolygon::inscribed)) {
        r.forces = lp0->forces();
      } else if (f.solve(q.mu, chosen_polygon, NetworkChoice::least_friction)) {
        r.forces = f.forces();
      }
    }
  } else if (q.witness_search) {
    // --find-mu from the file's forces: every test a witness search in the true cone first
    // (its network lowers hi, its certificate raises lo), the LP only where neither is reached.
    // The bracket is the true cone's, so the polygon brackets are not computed.
    frictionless_lp(), frictional_lp();  // (their rattler rules; no LP is solved unless needed)
    r.search = find_mu_min_from_guess(
        net, *rattlers0, *rattlers, frictionless_lp, frictional_lp, q.facets, guess, q.search, q.witness, q.lp_fallback,
        [&](const std::string& what) { run.progress("frame " + std::to_string(k) + ": " + what); });
    r.guessed_search = true;
    const MuBracket& b = r.search.bracket;
    r.exact_lo = b.lo, r.exact_hi = b.hi;
    if (b.frictionless) {
      r.verdict = "feasible", r.mu = 0, r.solution_cone = "exact", r.gap = 0;
      r.inscribed_lo = r.inscribed_hi = r.circumscribed_lo = r.circumscribed_hi = 0;
      chosen = lp0.get();
    } else if (b.unbounded) {
      r.verdict = "infeasible";
      chosen = lp.get();
    } else if (std::isinf(b.hi)) {
      r.verdict = "undecided";  // a test decided nothing before any network was found
      chosen = lp.get();
    } else {
      r.verdict = "feasible", r.mu = b.hi, r.solution_cone = "exact";
      r.gap = (b.hi - b.lo) / b.hi;
      chosen = lp.get();
    }
    r.forces = b.forces;
  } else {
    // One bisection: on the inscribed polygon unless only the circumscribed one is asked for.
    // The other bracket follows exactly (circumscribed at mu = inscribed at mu / cos(pi/K)).
    MuSearchSettings s = q.search;
    s.polygon = q.inscribed ? ConePolygon::inscribed : ConePolygon::circumscribed;
    const MuBracket b = find_mu_min(&frictionless_lp(), frictional_lp(), s);
    const double to_circ = s.polygon == ConePolygon::inscribed ? shrink : 1.0;
    const double to_insc = s.polygon == ConePolygon::inscribed ? 1.0 : 1.0 / shrink;
    if (q.inscribed) r.inscribed_lo = b.lo * to_insc, r.inscribed_hi = b.hi * to_insc;
    if (q.circumscribed) r.circumscribed_lo = b.lo * to_circ, r.circumscribed_hi = b.hi * to_circ;
    // The true mu_min is in [lower, upper]: lower from the circumscribed polygon, upper from the inscribed.
    const double lower = b.lo * to_circ, upper = b.hi * to_insc;
    if (b.frictionless) {
      r.verdict = "feasible", r.mu = 0, r.solution_cone = "exact", r.gap = 0;
      chosen = lp0.get();
    } else if (b.unbounded) {
      r.verdict = "infeasible";  // at every mu up to the ceiling (times cos(pi/K) for the inscribed search)
      chosen = lp.get();
    } else {
      r.verdict = "feasible";
      r.mu = b.hi, r.solution_cone = cone_polygon_name(s.polygon), chosen_polygon = s.polygon;
      r.gap = q.inscribed && q.circumscribed ? (upper - lower) / upper : kNaN;
      chosen = lp.get();
    }
    r.forces = b.forces;
  }

  const GeometricRattlers& geo = chosen == lp0.get() ? *rattlers0 : *rattlers;
  r.rattlers = geo.count, r.lp_spheres = chosen->spheres(), r.lp_contacts = chosen->contacts();
  r.rattler = geo.removed;
  if (q.backbone && r.solution_cone != "none") {
    const ForceBalanceLp::Backbone bb = chosen->backbone(chosen->frictionless() ? 0.0 : r.mu, chosen_polygon);
    r.backbone = bb.size, r.backbone_wrap_rank = bb.wrap_rank;
    for (size_t s = 0; s < bb.loaded.size(); ++s) r.rattler[s] = !bb.loaded[s];
  } else if (q.backbone) {
    r.backbone = 0, r.backbone_wrap_rank = 0;
    r.rattler.assign(r.rattler.size(), 1);
  }
  if (lp0) r.work += lp0->work();
  if (lp) r.work += lp->work();
  r.residual = balance_residual(net, r.forces);
  r.wrap_rank = loaded_wrap_rank(net, r.forces);
  return r;
}

json frame_json(const FrameResult& r) {
  auto value = [](double x) { return std::isnan(x) ? json(nullptr) : json(x); };
  auto flag = [](int x) { return x < 0 ? json(nullptr) : json(x == 1); };
  return json{{"frame", r.frame},
              {"n", r.spheres},
              {"contacts", r.contacts},
              {"contact_source", r.contact_source},
              {"geometric_rattlers", r.rattlers},
              {"lp_spheres", r.lp_spheres},
              {"lp_contacts", r.lp_contacts},
              {"verdict", r.verdict},
              {"mu", value(r.mu)},
              {"solution_cone", r.solution_cone},
              {"inscribed_feasible", flag(r.inscribed_feasible)},
              {"circumscribed_feasible", flag(r.circumscribed_feasible)},
              {"inscribed", {{"lo", value(r.inscribed_lo)}, {"hi", value(r.inscribed_hi)}}},
              {"circumscribed", {{"lo", value(r.circumscribed_lo)}, {"hi", value(r.circumscribed_hi)}}},
              {"exact", {{"lo", value(r.exact_lo)}, {"hi", value(r.exact_hi)}}},
              {"mu_min_relative_gap", value(r.gap)},
              {"mu_search", !r.guessed_search ? json(nullptr)
                                              : json{{"tests", r.search.bracket.tests},
                                                     {"witness_tests", r.search.witness_tests},
                                                     {"found", r.search.found},
                                                     {"certified", r.search.certified},
                                                     {"lp_tests", r.search.lp_tests},
                                                     {"rounds", r.search.rounds},
                                                     {"dual_rounds", r.search.dual_rounds},
                                                     {"solves", r.search.solves},
                                                     {"anderson_rejected", r.search.rejected},
                                                     {"witness_seconds", r.search.witness_seconds},
                                                     {"stalled", r.search.bracket.stalled}}},
              {"backbone", r.backbone < 0 ? json(nullptr) : json(r.backbone)},
              {"backbone_fraction", r.backbone < 0 ? json(nullptr) : json((double)r.backbone / (double)r.spheres)},
              {"backbone_wrap_rank", r.backbone_wrap_rank < 0 ? json(nullptr) : json(r.backbone_wrap_rank)},
              {"wrap_rank", r.wrap_rank},
              {"guess", r.guess},
              {"witness", r.guess == "none" ? json(nullptr)
                                            : json{{"found", r.witness.found},
                                                   {"stopped", r.witness.stopped},
                                                   {"rounds", r.witness.rounds},
                                                   {"anderson_rejected", r.witness.rejected},
                                                   {"dual_rounds", r.witness.dual_rounds},
                                                   {"solves", r.witness.solves},
                                                   {"seconds", r.witness.seconds},
                                                   {"guess_residual_force", r.witness.guess_residual_force},
                                                   {"guess_residual_torque", r.witness.guess_residual_torque},
                                                   {"cone_violation", r.witness.cone_violation},
                                                   {"infeasible", r.witness.infeasible},
                                                   {"certificate_margin", r.witness.certificate_margin},
                                                   {"certificate_tries", r.witness.certificate_tries}}},
              {"lp_solves", r.work.solves},
              {"iterations", r.work.iterations},
              {"lp_retries", r.work.retries},
              {"lp_seconds", r.work.seconds},
              {"residual_force", r.residual.force},
              {"residual_torque", r.residual.torque},
              {"friction_ratio_max", r.residual.friction_ratio}};
}

// The input state with the returned network: per contact (H5MD /connectivity/contact_data,
// the layout dem-friction writes, under balance_* names so the file's own forces stay) the
// normal force, |f_t| and f_t's components, in units of the mean normal force; per sphere
// (H5MD and extended XYZ) the load sum_c f_n and whether it is a rattler.
ParticleData with_forces(const ParticleData& in, const FrameResult& r) {
  ParticleData out = in;
  out.frames = {in.last()};
  const ContactNetwork& net = r.network;
  const bool same_list = r.contact_source == "file";  // the file's pairs, in its order
  if (!same_list) out.contacts = Contacts();
  out.contacts.pairs.clear();
  out.contacts.listed = true;
  for (const BranchContact& c : net.contacts) out.contacts.pairs.push_back({c.i, c.j});
  auto& d = out.contacts.data;
  d["balance_normal_force"] = r.forces.normal;
  std::vector<double> ft(net.contacts.size()), fx(ft.size()), fy(ft.size()), fz(ft.size());
  std::vector<double> load((size_t)net.spheres, 0.0);
  for (size_t c = 0; c < ft.size(); ++c) {
    const Vec3& t = r.forces.tangential[c];
    ft[c] = t.norm(), fx[c] = t[0], fy[c] = t[1], fz[c] = t[2];
    load[(size_t)net.contacts[c].i] += r.forces.normal[c], load[(size_t)net.contacts[c].j] += r.forces.normal[c];
  }
  d["balance_tangential_force"] = ft;
  d["balance_tangential_force_x"] = fx, d["balance_tangential_force_y"] = fy, d["balance_tangential_force_z"] = fz;
  Frame& f = out.frames[0];
  f.scalars["balance_load"] = load;
  std::vector<double> rattler(r.rattler.begin(), r.rattler.end());
  f.scalars["balance_rattler"] = rattler;
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  Cli cli(
      "force-balance", "[--mu MU | --find-mu] [options] [FILE] [-o OUT]",
      "Can the contacts carry forces in static equilibrium with Coulomb friction mu, from geometry alone?\n"
      "Unknowns per contact: f_n >= 0 along the branch vector and f_t perpendicular to it, |f_t| <= mu f_n;\n"
      "zero net force and torque on every sphere (contact points on the surfaces); mean f_n = 1. In a\n"
      "periodic box a balanced network must wrap the box, so feasible means a system-spanning\n"
      "load-bearing network. The cone |f_t| <= mu f_n becomes a K-gon (--facets): inscribed (feasible in it\n"
      "=> feasible) or circumscribed (infeasible in it => infeasible); the verdict for the true cone is\n"
      "feasible, infeasible or undecided (between the two). mu = 0 is exact (no polygon). --find-mu: the\n"
      "least mu by bisection in log mu to --mu-rtol, as brackets [lo, hi] for both polygons (they differ\n"
      "by the factor cos(pi/K)); the true mu_min is between circumscribed lo and inscribed hi. Neither\n"
      "--mu nor --find-mu: --find-mu.\n"
      "Contacts: the file's list (aqs-shear --contacts, dem-friction; last frame) or geometric,\n"
      "r < (d_i + d_j)/2 + --tol. Spheres with fewer than 2 contacts (and at mu = 0 those whose 2 or 3\n"
      "contact normals cannot balance) are rattlers, removed recursively before the LP; --backbone also\n"
      "finds the spheres that some balanced network loads (the others are rattlers by force balance).\n"
      "The returned network (particle outputs; at mu, or for --find-mu at the bracket's upper end) is\n"
      "the LP's vertex (a minimal network), or with --network least-friction the one minimising the total\n"
      "|f_t| (frictionless if the geometry allows). LP: COIN-OR CLP, dual simplex, warm-started. With --mu\n"
      "and forces in the file (dem-friction's; --guess), first the balanced network nearest them in the\n"
      "true cone (Douglas-Rachford splitting between the balance equations and the cones): found, it is the answer\n"
      "(a certificate: feasible) and no LP runs. Where none exists its steps give the opposite certificate,\n"
      "a virtual motion opening every contact by more than mu |slip| (Farkas): infeasible, no LP either.\n"
      "Neither, the LP decides. Without forces (geometric contacts), --guess uniform starts the same search\n"
      "from the same normal force on every contact (at N = 2000 several times faster than the LP far\n"
      "from mu_min).\n"
      "Output: csv or json, a row per frame (verdict, brackets, rattlers, backbone, LP solves, time,\n"
      "residuals), or h5md / xyz: the frame with per-contact balance_normal_force, balance_tangential_force\n"
      "(and _x _y _z; H5MD only) and per-sphere balance_load, balance_rattler. Forces in units of the mean\n"
      "normal force. Error measure: the relative gap (hi_inscribed - lo_circumscribed) / hi_inscribed and\n"
      "the returned network's largest net force and torque/radius over the mean normal force.");
  cli.positional("FILE", "input particle file (H5MD or extended XYZ); '-' for stdin")
      .input_options()
      .option("output", "PATH", "-", "output file; '-' or absent means stdout", 'o')
      .option("format", "FMT", "auto",
              "csv, json, h5md or xyz; auto: by extension (.csv .json .h5 .h5md .xyz .extxyz), else csv")
      .option("mu", "MU", "", "test feasibility at this friction coefficient (>= 0)")
      .flag("find-mu", "find the least friction coefficient that balances (the default)")
      .option("facets", "K", "16", "facets of the polygonal friction cone (>= 3)")
      .option("cone", "WHICH", "both", "polygon(s) to solve: inscribed, circumscribed or both")
      .option("mu-rtol", "R", "1e-2", "--find-mu: stop when hi / lo <= 1 + R")
      .option("mu-floor", "MU", "1e-4", "--find-mu: the smallest mu tried (feasible there: mu_min in (0, MU])")
      .option("mu-ceiling", "MU", "1e3", "--find-mu: the largest mu tried (infeasible there: verdict infeasible)")
      .option("contacts-from", "FROM", "auto",
              "file (the file's contact list), geometric, or auto (file if it has one)")
      .option("tol", "TOL", "", "contact tolerance beyond contact, in length units (required with geometric contacts)")
      .flag("backbone", "also find the load-bearing backbone (one more LP; rattlers by force balance)")
      .option("frames", "WHICH", "last", "frames to analyse: last or all (all: csv or json output only)")
      .option("network", "WHICH", "vertex",
              "the network returned: vertex (the LP's basic solution, or the witness's network when --guess finds "
              "one) or least-friction (min total |f_t|: more LPs, no witness)")
      .option("guess", "G", "auto",
              "--mu: before the LP, look for a balanced network near the file's contact forces (dem-friction's, "
              "aqs-shear's); found, it is the answer: file, uniform (the same normal force on every contact, for "
              "states without forces), none, or auto (file when the contacts are the file's and carry forces)")
      .option("witness-rounds", "R", "3000",
              "--guess: the most Douglas-Rachford rounds tried before the LP (~6 ms each at N = 2000)")
      .option("anderson", "M", "5",
              "--guess: Anderson acceleration of the Douglas-Rachford rounds (the network's search and the "
              "certificate's) from the last M steps (0: plain rounds)")
      .option("certificate-every", "R", "25",
              "--guess: rounds between tries of the infeasibility certificate (one round's cost each); 0: never")
      .option("mu-search", "S", "lp",
              "--find-mu's tests: lp (the polygon LPs) or witness (Douglas-Rachford from --guess, the file's forces "
              "or uniform: a network found lowers hi, a certificate raises lo, in the true cone; undecided near "
              "mu_min)")
      .flag("witness-full-rounds",
            "--guess: run each witness search to --witness-rounds, not stopping where its cone violation stalls "
            "(slower; near mu_min it may still find the network)")
      .option("dual-rounds", "R", "3000",
              "where a witness search ends undecided, the most rounds of the search for a motion that certifies "
              "no network exists (0: none); --mu-search witness, and --mu --guess when given (there the default "
              "is 0: the LP decides)")
      .flag("lp-fallback",
            "--mu-search witness: the LP decides each test the witness leaves open (a tighter bracket near "
            "mu_min; minutes per test at N = 2000)")
      .option("lp-method", "M", "dual", "CLP simplex: dual or primal (performance only)")
      .flag("presolve", "use CLP's presolve on cold starts (performance only)")
      .flag("no-warm-start", "start every LP solve from scratch (performance only)")
      .option("time-limit", "S", "0",
              "give up after S seconds of LP solving on a frame's network (exit 1, nothing written; 0: no limit)")
      .option("balance-tol", "EPS", "0",
              "accept net forces and torques/radius up to EPS x the mean normal force (not with --backbone)")

      .example("force-balance --mu 0 jammed.h5md")
      .example("force-balance --find-mu --facets 32 --format json sheared.h5md -o mu.json")
      .example(
          "dem-compress --mu 1 --zeta-n 3 fluid.h5md | force-balance --contacts-from geometric --tol 1e-4 - -o mu.csv")
      .example("force-balance --mu 0.5 --backbone --network least-friction jammed.h5md -o forces.h5md")
      .example("force-balance --contacts-from geometric --tol 1e-6 --frames all --find-mu run.h5md -o mu_min.csv");
  return run_tool(cli, argc, argv, [&](Run& run) {
    Request q;
    if (cli.has("mu") && cli.on("find-mu")) throw UsageError("give --mu or --find-mu, not both");
    q.find_mu = !cli.has("mu");
    if (cli.has("mu")) {
      q.mu = cli.real("mu");
      if (!(q.mu >= 0 && std::isfinite(q.mu))) throw UsageError("--mu must be finite and >= 0, not " + cli.str("mu"));
    }
    const long long facets = cli.integer("facets");
    if (facets < 3 || facets > 4096) throw UsageError("--facets must be in [3, 4096], not " + cli.str("facets"));
    q.facets = (int)facets;
    const std::string cone = cli.str("cone");
    if (cone != "both") {
      const ConePolygon p = parse_cone_polygon(cone);
      q.inscribed = p == ConePolygon::inscribed, q.circumscribed = !q.inscribed;
    }
    q.search.rtol = positive_real(cli, "mu-rtol");
    q.search.mu_floor = positive_real(cli, "mu-floor"), q.search.mu_ceiling = positive_real(cli, "mu-ceiling");
    if (!(q.search.mu_floor < q.search.mu_ceiling) || !std::isfinite(q.search.mu_ceiling))
      throw UsageError("--mu-floor must be below --mu-ceiling (both finite)");
    q.backbone = cli.on("backbone");
    q.strategy.method = parse_lp_method(cli.str("lp-method"));
    q.strategy.presolve = cli.on("presolve"), q.strategy.warm_start = !cli.on("no-warm-start");
    q.strategy.time_limit = cli.real("time-limit");
    if (!(q.strategy.time_limit >= 0) || !std::isfinite(q.strategy.time_limit))
      throw UsageError("--time-limit must be a non-negative number of seconds, not '" + cli.str("time-limit") + "'");
    q.guess = cli.str("guess");
    q.lp_fallback = cli.on("lp-fallback");
    q.witness.stop_without_progress = !cli.on("witness-full-rounds");
    const long long dual = cli.integer("dual-rounds");
    if (dual < 0 || dual > 100000)
      throw UsageError("--dual-rounds must be in [0, 100000], not " + cli.str("dual-rounds"));
    // --find-mu --mu-search witness searches for the certificate by default; --mu only when asked
    // (its undecided witness goes to the LP, which at N = 256 decides in about a second).
    if (q.find_mu || cli.has("dual-rounds")) q.witness.dual_rounds = (int)dual;
    const long long rounds = cli.integer("witness-rounds");
    if (rounds < 1 || rounds > 100000)
      throw UsageError("--witness-rounds must be in [1, 100000], not " + cli.str("witness-rounds"));
    q.witness.max_rounds = (int)rounds;
    const long long memory = cli.integer("anderson");
    if (memory < 0 || memory > 50) throw UsageError("--anderson must be in [0, 50], not " + cli.str("anderson"));
    q.witness.anderson_memory = (int)memory;
    const long long every = cli.integer("certificate-every");
    if (every < 0 || every > 100000)
      throw UsageError("--certificate-every must be in [0, 100000], not " + cli.str("certificate-every"));
    q.witness.certificate_every = (int)every;
    if (q.guess != "auto" && q.guess != "file" && q.guess != "none" && q.guess != "uniform")
      throw UsageError("--guess must be file, uniform, none or auto, not '" + q.guess + "'");
    q.search.choice = parse_network_choice(cli.str("network"));
    const std::string mu_search = cli.str("mu-search");
    if (mu_search != "lp" && mu_search != "witness")
      throw UsageError("--mu-search must be lp or witness, not '" + mu_search + "'");
    q.witness_search = mu_search == "witness";
    if (q.witness_search && (!q.find_mu || q.guess == "none" || q.search.choice != NetworkChoice::vertex))
      throw UsageError(
          "--mu-search witness is a --find-mu search from the file's forces (not with --mu, --guess "
          "none or --network least-friction)");
    if (q.lp_fallback && !q.witness_search) throw UsageError("--lp-fallback belongs to --mu-search witness");
    // An explicit guess that nothing would use is refused, not ignored: the LP search over mu
    // starts from its own bases, and --network least-friction is an LP's answer.
    if ((q.guess == "file" || q.guess == "uniform") && q.find_mu && !q.witness_search)
      throw UsageError("--guess " + q.guess +
                       " seeds a witness search: with --find-mu add --mu-search witness "
                       "(the LP search uses no guess)");
    if ((q.guess == "file" || q.guess == "uniform") && q.search.choice != NetworkChoice::vertex)
      throw UsageError("--guess " + q.guess + " cannot give --network least-friction (an LP's network): drop one");
    q.balance_tol = cli.real("balance-tol");
    if (!(q.balance_tol >= 0 && q.balance_tol < 1)) throw UsageError("--balance-tol must be in [0, 1)");
    if (q.balance_tol > 0) q.witness.certificate_every = 0;  // the certificate is for exact balance only
    if (q.backbone && q.balance_tol > 0) throw UsageError("--backbone needs exact balance (--balance-tol 0)");
    const std::string which = cli.str("contacts-from");
    if (which != "auto" && which != "file" && which != "geometric")
      throw UsageError("--contacts-from must be file, geometric or auto, not '" + which + "'");
    // As fabric's and percolate's, no default: the tolerance belongs to the protocol (gofr
    // --find-tol); NaN until a frame needs geometric contacts (network_of refuses then).
    const double tol = cli.has("tol") ? cli.real("tol") : std::nan("");
    if (cli.has("tol") && !(tol >= 0 && std::isfinite(tol))) throw UsageError("--tol must be finite and non-negative");
    const bool all_frames = use_all_frames(cli);
    const std::string out_path = cli.str("output");
    const Format format = choose_output_format(
        cli.str("format"), out_path, {Format::csv, Format::json_doc, Format::h5md, Format::extxyz}, Format::csv);
    if (is_particle_format(format) && all_frames)
      throw UsageError("--frames all: a particle output holds one frame's forces; use csv or json (or --frames last)");

    const std::string input = cli.input(), where = display_name(input);
    const ParticleData in = read_input(cli, input);
    for (const std::string& note : in.notes) run.log("warning: " + note);
    check_no_coincident(in, where);

    std::vector<FrameResult> results;
    const size_t first = all_frames ? 0 : in.frames.size() - 1;
    for (size_t k = first; k < in.frames.size(); ++k) {
      results.push_back(analyse_frame(in, k, q, which, tol, where, run));
      run.progress("frame " + std::to_string(k), (double)(k + 1 - first) / (double)(in.frames.size() - first));
    }

    LpWork work;
    long witnesses_found = 0, infeasibility_certificates = 0;
    double witness_seconds = 0;
    double gap = kNaN, residual_force = 0, residual_torque = 0;
    json frames = json::array();
    Table table({"frame",
                 "n",
                 "contacts",
                 "contact_source",
                 "geometric_rattlers",
                 "lp_spheres",
                 "lp_contacts",
                 "verdict",
                 "mu",
                 "solution_cone",
                 "inscribed_lo",
                 "inscribed_hi",
                 "circumscribed_lo",
                 "circumscribed_hi",
                 "exact_lo",
                 "exact_hi",
                 "mu_min_relative_gap",
                 "backbone",
                 "backbone_fraction",
                 "wrap_rank",
                 "lp_solves",
                 "iterations",
                 "lp_seconds",
                 "residual_force",
                 "residual_torque",
                 "friction_ratio_max",
                 "witness",
                 "witness_seconds"});
    table.comment(cli.command_line());
    table.comment(
        "facets " + std::to_string(q.facets) + ", cone " + cone + (q.find_mu ? "" : ", mu " + num(q.mu)) +
        "; forces in units of the mean normal force; verdict for the true Coulomb cone; mu: of the " +
        "returned network; true mu_min in [circumscribed_lo, inscribed_hi], or (--find-mu from the file's forces) " +
        "in [exact_lo, exact_hi]");
    for (const FrameResult& r : results) {
      work += r.work;
      witnesses_found += r.witness.found + r.search.found;
      witness_seconds += r.witness.seconds + r.search.witness_seconds;
      infeasibility_certificates += r.witness.infeasible + r.search.certified;
      if (!std::isnan(r.gap)) gap = std::isnan(gap) ? r.gap : std::max(gap, r.gap);
      residual_force = std::max(residual_force, r.residual.force);
      residual_torque = std::max(residual_torque, r.residual.torque);
      frames.push_back(frame_json(r));
      table.row({(long)r.frame,
                 r.spheres,
                 r.contacts,
                 r.contact_source,
                 r.rattlers,
                 r.lp_spheres,
                 r.lp_contacts,
                 r.verdict,
                 r.mu,
                 r.solution_cone,
                 r.inscribed_lo,
                 r.inscribed_hi,
                 r.circumscribed_lo,
                 r.circumscribed_hi,
                 r.exact_lo,
                 r.exact_hi,
                 r.gap,
                 r.backbone,
                 r.backbone < 0 ? kNaN : (double)r.backbone / (double)r.spheres,
                 (long)r.wrap_rank,
                 r.work.solves,
                 r.work.iterations,
                 r.work.seconds,
                 r.residual.force,
                 r.residual.torque,
                 r.residual.friction_ratio,
                 r.guess == "none"  ? std::string("none")
                 : r.guessed_search ? std::to_string(r.search.found) + " found, " + std::to_string(r.search.certified) +
                                          " certified, " + std::to_string(r.search.lp_tests) + " to the LP"
                 : r.witness.found      ? std::string("found")
                 : r.witness.infeasible ? std::string("certified infeasible")
                                        : std::string("not found"),
                 r.guessed_search ? r.search.witness_seconds : r.witness.seconds});
    }
    const json work_json{{"frames", results.size()},
                         {"n", in.size()},
                         {"lp_solves", work.solves},
                         {"iterations", work.iterations},
                         {"lp_retries", work.retries},
                         {"lp_seconds", work.seconds},
                         {"witness_seconds", witness_seconds},
                         {"witnesses_found", witnesses_found},
                         {"infeasibility_certificates", infeasibility_certificates},
                         {"facets", q.facets},
                         {"mode", q.find_mu ? "find-mu" : "mu"},
                         {"verdict", results.back().verdict},
                         {"mu", std::isnan(results.back().mu) ? json(nullptr) : json(results.back().mu)}};
    const json error_json{{"measure",
                           "mu_min_relative_gap: (inscribed hi - circumscribed lo) / inscribed hi, or (--find-mu "
                           "from the file's forces) (exact hi - exact lo) / exact hi, the "
                           "relative width of the interval holding the true mu_min; residual_force, "
                           "residual_torque: the returned network's largest net force and torque/radius on "
                           "a sphere over the mean normal force"},
                          {"mu_min_relative_gap", std::isnan(gap) ? json(nullptr) : json(gap)},
                          {"residual_force", residual_force},
                          {"residual_torque", residual_torque}};
    if (is_particle_format(format)) {
      ParticleData out = with_forces(in, results.back());
      out.source = out_path;
      run.stamp(out, &in, json{{"work", work_json}, {"error", error_json}, {"frame", frames.back()}});
      write_particles(out_path, out, format);
    } else {
      write_table(out_path, format, table,
                  json{{"file", where}, {"facets", q.facets}, {"cone", cone}, {"frames", frames}});
    }
    run.summary(work_json, error_json);
  });
}
