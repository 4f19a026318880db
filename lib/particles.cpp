#include "particles.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "errors.hpp"
#include "neighbors.hpp"

namespace sj {

double packing_fraction(const std::vector<double>& diameter, const Box& box) {
  double v = 0;
  for (double d : diameter) v += M_PI / 6 * d * d * d;
  return v / box.volume();
}

void validate(const ParticleData& data, const std::string& where) {
  const size_t n = data.diameter.size();
  if (n == 0) throw DataError(where, "no particles (N = 0)");
  if (data.frames.empty()) throw DataError(where, "no frames");
  for (size_t i = 0; i < n; ++i)
    if (!(data.diameter[i] > 0) || !std::isfinite(data.diameter[i]))
      throw DataError(where, "diameter of particle " + std::to_string(i) + " is not a positive number");
  for (size_t f = 0; f < data.frames.size(); ++f) {
    const Frame& fr = data.frames[f];
    if (fr.position.size() != n)
      throw DataError(where, "frame " + std::to_string(f) + " has " + std::to_string(fr.position.size()) +
                                 " positions for " + std::to_string(n) + " particles");
    if (!fr.velocity.empty() && fr.velocity.size() != n)
      throw DataError(where, "frame " + std::to_string(f) + " has a velocity count that differs from N");
    for (size_t i = 0; i < n; ++i)
      if (!fr.position[i].allFinite())
        throw DataError(where, "position of particle " + std::to_string(i) + " is NaN or infinite");
    for (size_t i = 0; i < fr.velocity.size(); ++i)
      if (!fr.velocity[i].allFinite())
        throw DataError(where, "velocity of particle " + std::to_string(i) + " is NaN or infinite");
    for (const auto& [name, v] : fr.scalars)
      if (v.size() != n) throw DataError(where, "per-particle '" + name + "' has the wrong length");
    check_geometry(fr, data.diameter, where, f);
  }
  for (const auto& p : data.contacts.pairs)
    if (p[0] < 0 || p[1] < 0 || (size_t)p[0] >= n || (size_t)p[1] >= n)
      throw DataError(where, "contact list names a particle that does not exist");
  for (const auto& [name, v] : data.contacts.data)
    if (v.size() != data.contacts.pairs.size())
      throw DataError(where, "per-contact '" + name + "' has the wrong length");
}

void check_geometry(const Frame& fr, const std::vector<double>& diameter, const std::string& where, size_t index) {
  const std::string frame = "frame " + std::to_string(index) + ": ";
  const double d_max = *std::max_element(diameter.begin(), diameter.end());
  const Vec3 w = fr.box.perpendicular_widths();
  if (!(w.minCoeff() > d_max)) {
    std::ostringstream msg;
    msg.precision(10);
    msg << frame << "the box is " << w.minCoeff() << " wide, not wider than the largest sphere diameter " << d_max
        << " (a sphere would overlap its own periodic image)";
    throw DataError(where, msg.str());
  }
  for (size_t i = 0; i < fr.position.size(); ++i) {
    const Vec3 s = fr.box.fractional(fr.position[i]);
    if (!(s.cwiseAbs().maxCoeff() <= kMaxBoxLengths)) {
      std::ostringstream msg;
      msg.precision(10);
      msg << frame << "particle " << i << " is " << s.cwiseAbs().maxCoeff() << " box lengths from the box (more than "
          << kMaxBoxLengths << ": its position has lost the digits that place it in the box)";
      throw DataError(where, msg.str());
    }
  }
}

namespace {
struct ClosestPair {
  double ratio;
  int i, j;
};
ClosestPair closest_pair(const ParticleData& data, double limit) {
  const Frame& f = data.last();
  const double dmax = *std::max_element(data.diameter.begin(), data.diameter.end());
  ClosestPair best{limit, -1, -1};
  CellGrid grid(f.box, limit * dmax);
  grid.assign(f.position);
  grid.for_each_pair([&](int i, int j, const Int3&, const Vec3&, double r2) {
    const double ratio = std::sqrt(r2) / (0.5 * (data.diameter[i] + data.diameter[j]));
    if (ratio < best.ratio) best = {ratio, i, j};
  });
  return best;
}
}  // namespace

double min_contact_ratio(const ParticleData& data, double limit) { return closest_pair(data, limit).ratio; }

void check_no_coincident(const ParticleData& data, const std::string& where) {
  const ClosestPair c = closest_pair(data, 1.0);
  if (c.i >= 0 && !(c.ratio > 0))
    throw DataError(where, "particles " + std::to_string(c.i) + " and " + std::to_string(c.j) +
                               " are at the same place (distance 0)");
}

void check_no_overlaps(const ParticleData& data, const std::string& where, double rel_tol) {
  const ClosestPair c = closest_pair(data, 1.0);
  if (c.i >= 0 && c.ratio < 1 - rel_tol) {
    std::ostringstream msg;
    msg.precision(10);
    msg << "hard spheres " << c.i << " and " << c.j << " overlap (distance " << c.ratio
        << " of contact); not a valid hard-sphere configuration";
    throw DataError(where, msg.str());
  }
}

StateStatus state_status(const ParticleData& data) {
  StateStatus st;
  if (!data.provenance.is_array()) return st;
  for (auto it = data.provenance.rbegin(); it != data.provenance.rend(); ++it) {
    if (!it->is_object() || !it->contains("result") || !(*it)["result"].is_object()) continue;
    const json& result = (*it)["result"];
    if (!result.contains("state") || !result["state"].is_object()) continue;
    const json& state = result["state"];
    st.tool = it->value("tool", "");
    st.stopped = state.value("stopped", "");
    const bool done = state.contains("complete") && state["complete"].is_boolean() && state["complete"].get<bool>();
    st.completeness = done ? Completeness::complete : Completeness::incomplete;
    return st;
  }
  return st;
}

}  // namespace sj
