// The in-memory particle data every tool reads and writes, independent of file format.
//
// A ParticleData holds one or more frames (snapshots) of the same N spheres, the
// per-sphere diameters, an optional contact list for the last frame, observable time
// series, and the provenance chain: one JSON record per tool that touched the data.
#pragma once
#include <array>
#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "box.hpp"
#include "vec.hpp"

namespace sj {

using json = nlohmann::json;

// One snapshot: box (with its exact shear strain), positions, optional velocities and
// optional named per-particle scalars (e.g. "contacts", "free_volume").
struct Frame {
  int64_t step = 0;
  double time = 0;
  Box box;
  Positions position;
  Positions velocity;  // empty when the state has none (athermal states)
  std::map<std::string, std::vector<double>> scalars;
};

// A time series recorded along a run (strain, energy, stress, residual force, ...).
// `value` is row-major with `width` columns per entry.
struct Series {
  std::vector<int64_t> step;
  std::vector<double> time;
  std::vector<double> value;
  int width = 1;
  void push(int64_t s, double t, double v) { step.push_back(s), time.push_back(t), value.push_back(v); }
  size_t size() const { return step.size(); }
};

// Contacts of the last frame: index pairs, and named per-contact arrays (force, gap...).
// `listed`: the file (or the tool) has a contact list, possibly empty: a DEM state whose
// contacts all opened lists none, which is not the same as a file without a list.
struct Contacts {
  std::vector<std::array<int, 2>> pairs;
  std::map<std::string, std::vector<double>> data;
  bool listed = false;
  bool empty() const { return pairs.empty(); }
  bool has_list() const { return listed || !pairs.empty(); }
};

struct ParticleData {
  std::vector<double> diameter;  // per particle; the same in every frame
  std::vector<Frame> frames;
  Contacts contacts;
  std::map<std::string, Series> observables;
  json provenance = json::array();  // oldest record first
  std::string source;               // where it was read from ("-" for stdin); for messages
  std::vector<std::string> notes;   // the reader's warnings (e.g. no diameters in the file), to be logged

  size_t size() const { return diameter.size(); }
  Frame& last() { return frames.back(); }
  const Frame& last() const { return frames.back(); }
};

// Whether the state held is finished. A tool that can stop part-way (aqs-shear: checkpoints,
// a failed minimisation, a signal) records result.state.complete in its provenance record;
// the latest record that has a state decides. Files whose chain has no such record (gen-hs,
// ls-compress outputs, foreign files) are `not_recorded`. What to do with an incomplete
// state (refuse it unless asked) is the tool's business (lib/cli).
enum class Completeness { complete, incomplete, not_recorded };
struct StateStatus {
  Completeness completeness = Completeness::not_recorded;
  std::string tool;     // the tool whose record decided ("" when not recorded)
  std::string stopped;  // why it stopped ("strain reached", "checkpoint", "minimisation failed", ...)
  bool complete() const { return completeness != Completeness::incomplete; }
};
StateStatus state_status(const ParticleData& data);

// Sum of sphere volumes over the box volume.
double packing_fraction(const std::vector<double>& diameter, const Box& box);

// Structural checks shared by all readers: N > 0, consistent sizes, finite positions and
// velocities, positive finite diameters, and check_geometry() of every frame. Throws
// DataError naming `where`.
void validate(const ParticleData& data, const std::string& where);

// Geometry every tool relies on, checked by validate() for every frame: the box is wider
// than the largest diameter in every direction (no sphere overlaps its own image), and every
// position is within kMaxBoxLengths box lengths of the box (unwrapped coordinates are fine;
// beyond that a double no longer resolves the place in the box). DataError naming the frame.
constexpr double kMaxBoxLengths = 1048576;  // 2^20: positions keep ~1e-10 of a box length
void check_geometry(const Frame& frame, const std::vector<double>& diameter, const std::string& where, size_t index);

// Hard spheres must not overlap: throws DataError naming the first offending pair when
// some pair is closer than (d_i + d_j)/2 * (1 - rel_tol).
void check_no_overlaps(const ParticleData& data, const std::string& where, double rel_tol = 1e-12);

// Two centres at the same place (distance 0) make every pair law and cavity meaningless:
// DataError naming the pair.
void check_no_coincident(const ParticleData& data, const std::string& where);

// The smallest ratio r_ij / ((d_i + d_j)/2) over all pairs in the last frame (at most
// `limit`, the search radius in units of the largest diameter; returns limit if no pair
// is closer). Below 1 means overlaps.
double min_contact_ratio(const ParticleData& data, double limit = 1.5);

}  // namespace sj
