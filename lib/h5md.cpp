#include "h5md.hpp"

#include <hdf5.h>
#include <hdf5_hl.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <map>
#include <new>

#include "errors.hpp"
#include "version.hpp"

// Jenkins' lookup3 hash, HDF5's metadata checksum: exported by libhdf5 (H5private.h), not in
// its public headers.
extern "C" uint32_t H5_checksum_lookup3(const void* data, size_t len, uint32_t initval);

namespace sj {
namespace {

// Owns one HDF5 identifier and closes it with the matching function.
class Handle {
 public:
  Handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle() {
    if (id_ >= 0) close_(id_);
  }
  operator hid_t() const { return id_; }
  bool ok() const { return id_ >= 0; }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

struct Silence {  // HDF5 prints error stacks by default; we report one line ourselves
  Silence() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }
};
const Silence silence_once;

// ---------- writing ----------

// Units. The model is in reduced units (sigma = the sphere diameter, the paper's length;
// epsilon = k_n sigma^2, the energy of the harmonic contact; tau the time unit of the DEM,
// unit mass), which have no symbols in H5MD's unit system (SI). So no dataset carries H5MD's
// `unit` attribute, which would claim a physical unit the data are not in (0.1 wrote sigma as
// "Angstrom" and tau as "ps" to please MD readers); every dataset with a dimension carries
// `reduced_unit` instead (ours, not H5MD's), and dimensionless ones `reduced_unit` "1".
// MDAnalysis refuses a file without units unless told: mda.Universe(path, convert_units=False).
// The table is by element name.
struct Unit {
  const char* reduced;  // `reduced_unit` attribute
};
const Unit kLength{"sigma"}, kTime{"tau"}, kNone{"1"}, kVelocity{"sigma tau-1"}, kRate{"tau-1"}, kEnergy{"epsilon"},
    kStress{"epsilon sigma-3"}, kForce{"epsilon sigma-1"}, kVolume{"sigma3"}, kArea{"sigma2"},
    // aqs-shear has no time: its `time` holds the shear strain, a pure number.
    kStrainAsTime{"1 (shear strain)"}, kMeanForce{"<f_n> (the mean normal force)"};

const Unit* unit_of(const std::string& name) {
  static const std::map<std::string, const Unit*> table = {
      {"position", &kLength},
      {"velocity", &kVelocity},
      {"angular_velocity", &kRate},
      {"diameter", &kLength},
      {"edges", &kLength},
      {"shear_strain", &kNone},
      {"contacts", &kNone},
      {"free_volume", &kVolume},
      {"free_surface", &kArea},
      {"shear_stress", &kStress},
      {"shear_stress_before", &kStress},
      {"shear_stress_contact", &kStress},
      {"pressure", &kStress},
      {"pressure_before", &kStress},
      {"reduced_pressure", &kNone},
      {"energy", &kEnergy},
      {"energy_before", &kEnergy},
      {"kinetic_energy", &kEnergy},
      {"rotational_energy", &kEnergy},
      {"spring_energy", &kEnergy},
      {"dissipated", &kEnergy},
      {"energy_balance", &kNone},
      {"contact_number", &kNone},
      {"contact_number_geometric", &kNone},
      {"sliding_fraction", &kNone},
      {"surviving_contacts", &kNone},
      {"msd", &kArea},
      {"max_overlap", &kLength},
      {"residual_force", &kForce},
      {"max_force", &kForce},
      {"iterations", &kNone},
      {"evaluations", &kNone},
      {"phi", &kNone},
      {"relative_growth", &kNone},
      {"force", &kForce},
      {"gap", &kLength},
      {"overlap", &kLength},
      {"normal_force", &kForce},
      {"distance", &kLength},
      {"packing_fraction", &kNone},
      {"shear_stress_symmetric", &kStress},
      {"shear_stress_zx", &kStress},
      {"sliding", &kNone},
      {"tangential_force", &kForce},
      {"tangential_force_x", &kForce},
      {"tangential_force_y", &kForce},
      {"tangential_force_z", &kForce},
      // force-balance's network is in units of its mean normal force (the LP's normalisation)
      {"balance_normal_force", &kMeanForce},
      {"balance_tangential_force", &kMeanForce},
      {"balance_tangential_force_x", &kMeanForce},
      {"balance_tangential_force_y", &kMeanForce},
      {"balance_tangential_force_z", &kMeanForce},
      {"balance_load", &kMeanForce},
      {"balance_rattler", &kNone}};
  auto it = table.find(name);
  return it == table.end() ? nullptr : it->second;
}

// What `time` holds depends on the tool that made the frames (the last such record in the
// provenance chain): aqs-shear has no time, its frames and series are labelled by the strain.
struct TimeMeaning {
  const char* quantity;
  const Unit* unit;
};
TimeMeaning time_meaning(const ParticleData& data) {
  static const TimeMeaning strain{"xz shear strain (athermal quasistatic shear has no time: time holds the strain)",
                                  &kStrainAsTime};
  static const TimeMeaning md{"simulation time", &kTime};
  static const TimeMeaning mc{"none (Monte Carlo: step counts sweeps, time is 0)", &kTime};
  for (auto it = data.provenance.rbegin(); it != data.provenance.rend(); ++it) {
    const std::string tool = it->is_object() ? it->value("tool", "") : "";
    if (tool == "aqs-shear") return strain;
    if (tool == "dem-friction" || tool == "ls-compress") return md;
    if (tool == "gen-hs") return mc;
  }
  return md;
}

// The author of a file is a person: $SHEARJAM_AUTHOR, else git's user.name (and user.email),
// else $USER, else "unknown". Looked up once per process.
std::pair<std::string, std::string> author() {
  static const std::pair<std::string, std::string> who = [] {
    auto env = [](const char* k) {
      const char* v = std::getenv(k);
      return std::string(v ? v : "");
    };
    auto git = [](const char* key) {
      std::string out;
      if (FILE* p = popen((std::string("git config --get ") + key + " 2>/dev/null").c_str(), "r")) {
        char buf[256];
        while (std::fgets(buf, sizeof buf, p)) out += buf;
        pclose(p);
      }
      while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
      return out;
    };
    std::string name = env("SHEARJAM_AUTHOR"), email = env("SHEARJAM_AUTHOR_EMAIL");
    if (name.empty()) {
      name = git("user.name");
      if (email.empty()) email = git("user.email");
    }
    if (name.empty()) name = env("USER");
    if (name.empty()) name = "unknown";
    return std::make_pair(name, email);
  }();
  return who;
}

class Writer {
 public:
  Writer() {
    Handle fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
    check(H5Pset_fapl_core(fapl, 1 << 16, 0), "set the in-memory driver");
    // The HDF5 1.10 file format: all of its metadata (superblock, object headers and the
    // chunk indexes) carries checksums, as Fletcher32 does for the data, so no flipped bit is
    // read silently. (The 1.8 format indexes chunks by version-1 B-trees, which have none: a
    // flip in a chunk address gave zeros or another chunk.) Every HDF5 since 1.10 (h5py,
    // MDAnalysis, h5dump of Debian 10 and later) reads it.
    check(H5Pset_libver_bounds(fapl, H5F_LIBVER_V110, H5F_LIBVER_V110), "select the HDF5 1.10 format");
    Handle fcpl(H5Pcreate(H5P_FILE_CREATE), H5Pclose);  // the root group: no timestamps either
    check(H5Pset_obj_track_times(fcpl, 0), "disable root group timestamps");
    file_ = H5Fcreate("shearjam-image.h5", H5F_ACC_TRUNC, fcpl, fapl);
    if (file_ < 0) throw InternalError("HDF5 could not create an in-memory file");
    gcpl_ = H5Pcreate(H5P_GROUP_CREATE);
    check(H5Pset_obj_track_times(gcpl_, 0), "disable group timestamps");
  }
  ~Writer() {
    H5Pclose(gcpl_);
    if (file_ >= 0) H5Fclose(file_);
  }

  hid_t group(hid_t parent, const std::string& name) {
    hid_t g = H5Gcreate2(parent, name.c_str(), H5P_DEFAULT, gcpl_, H5P_DEFAULT);
    if (g < 0) throw InternalError("HDF5 could not create group " + name);
    open_.emplace_back(g);
    return g;
  }

  // Every non-empty array is chunked with the Fletcher32 checksum filter (the last filter, so
  // it covers the stored bytes), so a flipped bit in the data is a read error, not a different
  // number. Chunks of at most ~1 MiB (whole frames when they fit). Scalars are compact: stored
  // in their object header, which is checksummed. `extensible` (the step, time and value of a
  // time-dependent element, whose first dimension counts frames or rows): that dimension has no
  // maximum, so another writer (h5py's resize, MDAnalysis's H5MDWriter style) may append
  // frames; such a dataset is chunked even if empty.
  hid_t dataset(hid_t parent, const std::string& name, hid_t type, const std::vector<hsize_t>& dims, const void* buf,
                bool extensible = false) {
    Handle dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
    check(H5Pset_obj_track_times(dcpl, 0), "disable dataset timestamps");
    size_t count = 1;
    for (hsize_t d : dims) count *= d;
    extensible = extensible && !dims.empty();
    if (dims.empty()) {
      if (H5Tget_size(type) < 60000) check(H5Pset_layout(dcpl, H5D_COMPACT), "use a compact layout");
    } else if (count > 0 || extensible) {
      std::vector<hsize_t> chunk = dims;
      for (hsize_t& c : chunk) c = std::max<hsize_t>(1, c);
      const size_t limit = (1u << 20) / H5Tget_size(type);
      size_t size = 1;
      for (hsize_t c : chunk) size *= c;
      for (size_t k = 0; k < chunk.size() && size > limit; ++k) {
        const size_t rest = size / chunk[k];  // elements per index of this dimension
        chunk[k] = std::max<hsize_t>(1, limit / std::max<size_t>(1, rest));
        size = rest * chunk[k];
      }
      check(H5Pset_chunk(dcpl, (int)chunk.size(), chunk.data()), "set the chunk shape");
      // Large float64 arrays (positions, velocities, per-contact data) are stored losslessly
      // compressed, byte-shuffled then deflated: positions of N = 2000 states 13 % smaller
      // (positions' exponents and leading mantissa bytes repeat), the same numbers bit for bit.
      // Both filters are built into every HDF5 (h5py, MDAnalysis, h5dump read them).
      if (count >= 4096 && H5Tequal(type, H5T_NATIVE_DOUBLE) > 0) {
        check(H5Pset_shuffle(dcpl), "enable the byte shuffle filter");
        check(H5Pset_deflate(dcpl, 4), "enable deflate compression");
      }
      check(H5Pset_fletcher32(dcpl), "enable the Fletcher32 checksum");
    }
    std::vector<hsize_t> maxdims = dims;
    if (extensible) maxdims[0] = H5S_UNLIMITED;
    Handle space(dims.empty() ? H5Screate(H5S_SCALAR) : H5Screate_simple((int)dims.size(), dims.data(), maxdims.data()),
                 H5Sclose);
    hid_t ds = H5Dcreate2(parent, name.c_str(), type, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
    if (ds < 0) throw InternalError("HDF5 could not create dataset " + name);
    datasets_.emplace_back(ds);
    if (count > 0) check(H5Dwrite(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf), "write a dataset");
    return ds;
  }
  hid_t doubles(hid_t parent, const std::string& name, const std::vector<hsize_t>& dims, const double* buf,
                bool extensible = false) {
    return dataset(parent, name, H5T_NATIVE_DOUBLE, dims, buf, extensible);
  }

  // Fixed-length ASCII strings (H5MD 1.1 asks for them in its attributes).
  void string_attr(hid_t obj, const std::string& name, const std::vector<std::string>& values, bool array) {
    size_t width = 1;
    for (const auto& v : values) width = std::max(width, v.size() + 1);
    Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
    check(H5Tset_size(type, width), "size a string type");
    check(H5Tset_strpad(type, H5T_STR_NULLTERM), "terminate a string type");
    hsize_t n = values.size();
    Handle space(array ? H5Screate_simple(1, &n, nullptr) : H5Screate(H5S_SCALAR), H5Sclose);
    Handle attr(H5Acreate2(obj, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
    std::vector<char> buf(width * values.size(), '\0');
    for (size_t k = 0; k < values.size(); ++k) std::memcpy(&buf[k * width], values[k].data(), values[k].size());
    check(H5Awrite(attr, type, buf.data()), "write a string attribute");
  }
  void int_attr(hid_t obj, const std::string& name, const std::vector<int>& values, bool array) {
    hsize_t n = values.size();
    Handle space(array ? H5Screate_simple(1, &n, nullptr) : H5Screate(H5S_SCALAR), H5Sclose);
    Handle attr(H5Acreate2(obj, name.c_str(), H5T_NATIVE_INT, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
    check(H5Awrite(attr, H5T_NATIVE_INT, values.data()), "write an integer attribute");
  }
  // Variable-length strings, so that h5py reads them as str (fixed-length ones come back as
  // bytes).
  void unit_attrs(hid_t obj, const Unit* u) {
    if (u) variable_string_attr(obj, "reduced_unit", u->reduced);
  }
  void variable_string_attr(hid_t obj, const std::string& name, const std::string& value) {
    Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
    check(H5Tset_size(type, H5T_VARIABLE), "size a string type");
    check(H5Tset_cset(type, H5T_CSET_UTF8), "set UTF-8");
    Handle space(H5Screate(H5S_SCALAR), H5Sclose);
    Handle attr(H5Acreate2(obj, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
    const char* p = value.c_str();
    check(H5Awrite(attr, type, &p), "write a string attribute");
  }
  // A scalar fixed-length string (h5py reads it as bytes; json.loads takes them).
  void string_dataset(hid_t parent, const std::string& name, const std::string& text) {
    Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
    check(H5Tset_size(type, text.size() + 1), "size a string type");
    check(H5Tset_cset(type, H5T_CSET_UTF8), "set UTF-8");
    dataset(parent, name, type, {}, text.c_str());
  }

  // An H5MD time-dependent element: step, time, value. With `clock` (an element already
  // written), step and time are hard links to its datasets, as H5MD 1.1 asks of box/edges.
  hid_t element(hid_t parent, const std::string& name, const std::vector<int64_t>& step,
                const std::vector<double>& time, const TimeMeaning& meaning, const std::vector<hsize_t>& value_dims,
                const double* value, const Unit* unit, hid_t clock = -1) {
    hid_t g = group(parent, name);
    if (clock >= 0) {
      check(H5Lcreate_hard(clock, "step", g, "step", H5P_DEFAULT, H5P_DEFAULT), "link step");
      check(H5Lcreate_hard(clock, "time", g, "time", H5P_DEFAULT, H5P_DEFAULT), "link time");
    } else {
      dataset(g, "step", H5T_NATIVE_INT64, {step.size()}, step.data(), true);
      hid_t t = doubles(g, "time", {time.size()}, time.data(), true);
      unit_attrs(t, meaning.unit);
      variable_string_attr(t, "quantity", meaning.quantity);
    }
    unit_attrs(doubles(g, "value", value_dims, value, true), unit);
    return g;
  }

  void object_reference_attr(hid_t obj, const std::string& name, const std::string& target) {
    hobj_ref_t ref;
    check(H5Rcreate(&ref, file_, target.c_str(), H5R_OBJECT, -1), "reference " + target);
    Handle space(H5Screate(H5S_SCALAR), H5Sclose);
    Handle attr(H5Acreate2(obj, name.c_str(), H5T_STD_REF_OBJ, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
    check(H5Awrite(attr, H5T_STD_REF_OBJ, &ref), "write an object reference");
  }

  std::vector<unsigned char> image() {
    for (hid_t d : datasets_) H5Dclose(d);
    datasets_.clear();
    for (auto it = open_.rbegin(); it != open_.rend(); ++it) H5Gclose(*it);
    open_.clear();
    check(H5Fflush(file_, H5F_SCOPE_GLOBAL), "flush the in-memory file");
    const ssize_t size = H5Fget_file_image(file_, nullptr, 0);
    if (size <= 0) throw InternalError("HDF5 returned an empty file image");
    std::vector<unsigned char> buf((size_t)size);
    if (H5Fget_file_image(file_, buf.data(), buf.size()) != size) throw InternalError("HDF5 file image is short");
    fix_superblock_checksum(buf);
    return buf;
  }

  hid_t file() const { return file_; }

 private:
  // HDF5 1.10's H5Fget_file_image clears the "open for writing" flag of a version 2 superblock
  // in the image but leaves the checksum computed with the flag set, so no reader opens it
  // ("incorrect metadata checksum"). Recompute it (layout: signature 8, version, offset size,
  // length size, flags, 4 addresses, checksum).
  static void fix_superblock_checksum(std::vector<unsigned char>& buf) {
    if (buf.size() < 12 || (buf[8] != 2 && buf[8] != 3)) return;
    const size_t at = 12 + 4 * (size_t)buf[9];
    if (buf.size() < at + 4) return;
    const uint32_t sum = H5_checksum_lookup3(buf.data(), at, 0);
    for (int k = 0; k < 4; ++k) buf[at + k] = (unsigned char)(sum >> (8 * k));
  }
  void check(herr_t status, const std::string& what) const {
    if (status < 0) throw InternalError("HDF5 failed to " + what);
  }
  hid_t file_ = -1, gcpl_ = -1;
  std::vector<hid_t> open_, datasets_;
};

// The rows of `s` at the frames' steps (the last row of a step recorded twice); false when
// some frame's step was not recorded.
bool at_frames(const Series& s, const std::vector<int64_t>& steps, std::vector<double>& out) {
  std::map<int64_t, size_t> row;
  for (size_t k = 0; k < s.size(); ++k) row[s.step[k]] = k;
  out.clear();
  for (int64_t st : steps) {
    auto it = row.find(st);
    if (it == row.end()) return false;
    out.insert(out.end(), s.value.begin() + it->second * s.width, s.value.begin() + (it->second + 1) * s.width);
  }
  return true;
}

}  // namespace

std::vector<unsigned char> h5md_image(const ParticleData& data) {
  validate(data, data.source);
  Writer w;
  const size_t n = data.size(), t = data.frames.size();
  const TimeMeaning meaning = time_meaning(data);

  hid_t h5md = w.group(w.file(), "h5md");
  w.int_attr(h5md, "version", {1, 1}, true);
  hid_t creator = w.group(h5md, "creator");
  w.string_attr(creator, "name", {"shearjam"}, false);
  w.string_attr(creator, "version", {version_string()}, false);
  hid_t author_group = w.group(h5md, "author");
  const auto [author_name, author_email] = author();
  w.string_attr(author_group, "name", {author_name}, false);
  if (!author_email.empty()) w.string_attr(author_group, "email", {author_email}, false);

  std::vector<int64_t> steps(t);
  std::vector<double> times(t);
  for (size_t f = 0; f < t; ++f) steps[f] = data.frames[f].step, times[f] = data.frames[f].time;

  hid_t particles = w.group(w.file(), "particles");
  // One particle group, named as MDAnalysis names its own (its minimal topology reads
  // /particles/trajectory by that name), so mda.Universe(path) needs no topology.
  hid_t all = w.group(particles, "trajectory");

  auto per_particle_vectors = [&](const char* name, auto&& get) {
    std::vector<double> buf(t * n * 3);
    for (size_t f = 0; f < t; ++f)
      for (size_t i = 0; i < n; ++i)
        for (int k = 0; k < 3; ++k) buf[(f * n + i) * 3 + k] = get(data.frames[f], i, k);
    return w.element(all, name, steps, times, meaning, {t, n, 3}, buf.data(), unit_of(name));
  };
  const hid_t position =
      per_particle_vectors("position", [](const Frame& f, size_t i, int k) { return f.position[i][k]; });
  if (!data.frames[0].velocity.empty())
    per_particle_vectors("velocity", [](const Frame& f, size_t i, int k) { return f.velocity[i][k]; });

  hid_t box = w.group(all, "box");
  w.int_attr(box, "dimension", {3}, false);
  w.string_attr(box, "boundary", {"periodic", "periodic", "periodic"}, true);
  std::vector<double> edges(t * 9), strain(t);
  for (size_t f = 0; f < t; ++f) {
    const Mat3 e = data.frames[f].box.edges();
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) edges[f * 9 + r * 3 + c] = e(r, c);
    strain[f] = data.frames[f].box.shear_strain();
  }
  w.element(box, "edges", steps, times, meaning, {t, 3, 3}, edges.data(), &kLength, position);
  w.element(box, "shear_strain", steps, times, meaning, {t}, strain.data(), &kNone, position);

  // Angular velocity is one [N][3] element (dem-friction keeps it as three scalars in memory).
  const char* const omega[3] = {"angular_velocity_x", "angular_velocity_y", "angular_velocity_z"};
  const auto& first_scalars = data.frames[0].scalars;
  const bool has_omega =
      first_scalars.count(omega[0]) && first_scalars.count(omega[1]) && first_scalars.count(omega[2]);
  for (const Frame& f : data.frames)
    for (const char* name : omega)
      if (has_omega && !f.scalars.count(name)) throw InternalError(std::string(name) + " missing in some frames");
  if (has_omega)
    per_particle_vectors("angular_velocity",
                         [&](const Frame& f, size_t i, int k) { return f.scalars.at(omega[k])[i]; });
  for (const auto& [name, first] : first_scalars) {
    if (has_omega && name.rfind("angular_velocity_", 0) == 0 && name.size() == 18) continue;
    std::vector<double> buf;
    buf.reserve(t * n);
    for (const Frame& f : data.frames) {
      auto it = f.scalars.find(name);
      if (it == f.scalars.end()) throw InternalError("per-particle '" + name + "' missing in some frames");
      buf.insert(buf.end(), it->second.begin(), it->second.end());
    }
    w.element(all, name, steps, times, meaning, {t, n}, buf.data(), unit_of(name), position);
  }
  w.unit_attrs(w.doubles(all, "diameter", {n}, data.diameter.data()), &kLength);

  if (data.contacts.has_list()) {  // an empty list is written as an empty [0, 2] array
    hid_t conn = w.group(w.file(), "connectivity");
    std::vector<int> pairs;
    for (const auto& p : data.contacts.pairs) pairs.push_back(p[0]), pairs.push_back(p[1]);
    hid_t ds = w.dataset(conn, "contacts", H5T_NATIVE_INT, {data.contacts.pairs.size(), 2}, pairs.data());
    w.object_reference_attr(ds, "particles_group", "/particles/trajectory");
    if (!data.contacts.data.empty()) {
      hid_t cd = w.group(conn, "contact_data");
      for (const auto& [name, v] : data.contacts.data)
        w.unit_attrs(w.doubles(cd, name, {v.size()}, v.data()), unit_of(name));
    }
  }

  // /observables holds one row per frame (step and time are those of position), which is what
  // MDAnalysis expects (its ts.data[name] at frame k is row k): the strain of every frame, and
  // each recorded series at the frames' steps when every frame's step was recorded. The series
  // at full resolution are in /series (same layout; their own step and time).
  hid_t obs = w.group(w.file(), "observables");
  w.element(obs, "shear_strain", steps, times, meaning, {t}, strain.data(), &kNone, position);
  hid_t series = w.group(w.file(), "series");
  for (const auto& [name, s] : data.observables) {
    std::vector<hsize_t> dims{s.size()};
    if (s.width > 1) dims.push_back((hsize_t)s.width);
    if (s.value.size() != s.size() * (size_t)s.width) throw InternalError("observable '" + name + "' is ragged");
    w.element(series, name, s.step, s.time, meaning, dims, s.value.data(), unit_of(name));
    std::vector<double> rows;
    if (name != "shear_strain" && at_frames(s, steps, rows)) {
      std::vector<hsize_t> fdims{t};
      if (s.width > 1) fdims.push_back((hsize_t)s.width);
      w.element(obs, name, steps, times, meaning, fdims, rows.data(), unit_of(name), position);
    }
  }

  hid_t params = w.group(w.file(), "parameters");
  w.string_dataset(params, "provenance", data.provenance.dump(1));
  return w.image();
}

// ---------- reading ----------

namespace {

class Reader {
 public:
  Reader(const std::vector<unsigned char>& bytes, std::string where) : where_(std::move(where)) {
    // H5LT copies the buffer (flags 0) and opens it read-only.
    file_ = H5LTopen_file_image(const_cast<unsigned char*>(bytes.data()), bytes.size(), 0);
    if (file_ < 0) fail("truncated or corrupt HDF5 file");
  }
  ~Reader() {
    if (file_ >= 0) H5Fclose(file_);
  }
  [[noreturn]] void fail(const std::string& what) const { throw DataError(where_, what); }

  bool exists(hid_t loc, const std::string& path) const {
    // Check each component: H5Lexists on a nested path fails if a parent is missing.
    size_t pos = 0;
    while (true) {
      pos = path.find('/', pos + 1);
      const std::string part = path.substr(0, pos);
      // An error (not "absent") is a corrupt header on the way: refused, so that a flipped bit
      // cannot make an optional group (contacts, series) silently disappear.
      const htri_t there = H5Lexists(loc, part.c_str(), H5P_DEFAULT);
      if (there < 0) fail("cannot look up " + part + " (a corrupt header: the file is damaged)");
      if (there == 0) return false;
      if (pos == std::string::npos) return true;
      // Nothing lies below a dataset: a path through one is absent, not an error (a foreign
      // file may have a dataset where we look for a group, e.g. /connectivity).
      H5O_info_t info;
      if (H5Oget_info_by_name(loc, part.c_str(), &info, H5P_DEFAULT) < 0)
        fail("cannot open " + part + " (a corrupt header: the file is damaged)");
      if (info.type != H5O_TYPE_GROUP) return false;
    }
  }
  bool is_group(hid_t loc, const std::string& path) const {
    if (!exists(loc, path)) return false;
    H5O_info_t info;
    if (H5Oget_info_by_name(loc, path.c_str(), &info, H5P_DEFAULT) < 0)
      fail("cannot open " + path + " (a corrupt header: the file is damaged)");
    return info.type == H5O_TYPE_GROUP;
  }

  // Reads a numeric dataset as doubles (or int64); returns its dimensions.
  template <class T>
  std::vector<hsize_t> read(hid_t loc, const std::string& path, std::vector<T>& out, hid_t mem_type) const {
    if (!exists(loc, path)) fail("missing dataset " + path);
    Handle ds(H5Dopen2(loc, path.c_str(), H5P_DEFAULT), H5Dclose);
    if (!ds.ok()) fail("cannot open dataset " + path);
    Handle space(H5Dget_space(ds), H5Sclose);
    const int rank = H5Sget_simple_extent_ndims(space);
    if (rank < 0) fail("cannot read the shape of " + path);
    std::vector<hsize_t> dims((size_t)rank);
    H5Sget_simple_extent_dims(space, dims.data(), nullptr);
    size_t count = 1;
    for (hsize_t d : dims) count *= d;
    // A shape the memory cannot hold is a wrong header, not our failure.
    try {
      out.resize(count);
    } catch (const std::bad_alloc&) {
      fail("dataset " + path + " claims " + std::to_string(count) +
           " elements, more than memory can hold (a corrupt header?)");
    }
    if (count > 0 && H5Dread(ds, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
      fail(checksum_failed() ? "dataset " + path + " fails its Fletcher32 checksum (the file is corrupt)"
                             : "cannot read dataset " + path + " (truncated file?)");
    return dims;
  }
  std::vector<hsize_t> doubles(hid_t loc, const std::string& path, std::vector<double>& out) const {
    return read(loc, path, out, H5T_NATIVE_DOUBLE);
  }

  // Whether the error HDF5 just recorded is a failed Fletcher32 checksum.
  static bool checksum_failed() {
    bool found = false;
    H5Ewalk2(
        H5E_DEFAULT, H5E_WALK_DOWNWARD,
        [](unsigned, const H5E_error2_t* e, void* flag) -> herr_t {
          if (e->desc && std::strstr(e->desc, "Fletcher32")) *static_cast<bool*>(flag) = true;
          return 0;
        },
        &found);
    return found;
  }

  std::string string_dataset(const std::string& path) const {
    Handle ds(H5Dopen2(file_, path.c_str(), H5P_DEFAULT), H5Dclose);
    if (!ds.ok()) fail("cannot open " + path);
    Handle type(H5Dget_type(ds), H5Tclose);
    if (H5Tis_variable_str(type) > 0) {
      Handle mem(H5Tcopy(H5T_C_S1), H5Tclose);
      H5Tset_size(mem, H5T_VARIABLE);
      H5Tset_cset(mem, H5Tget_cset(type));
      char* p = nullptr;
      if (H5Dread(ds, mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, &p) < 0 || !p) fail("cannot read " + path);
      std::string s(p);
      H5free_memory(p);
      return s;
    }
    const size_t size = H5Tget_size(type);
    std::string s(size, '\0');
    if (H5Dread(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, s.data()) < 0) fail("cannot read " + path);
    return s.substr(0, s.find('\0'));
  }

  std::vector<std::string> children(const std::string& path) const {
    Handle g(H5Gopen2(file_, path.c_str(), H5P_DEFAULT), H5Gclose);
    if (!g.ok()) fail("cannot open group " + path);
    H5G_info_t info;
    H5Gget_info(g, &info);
    std::vector<std::string> names;
    for (hsize_t k = 0; k < info.nlinks; ++k) {
      const ssize_t len = H5Lget_name_by_idx(g, ".", H5_INDEX_NAME, H5_ITER_INC, k, nullptr, 0, H5P_DEFAULT);
      std::string name((size_t)len, '\0');
      H5Lget_name_by_idx(g, ".", H5_INDEX_NAME, H5_ITER_INC, k, name.data(), (size_t)len + 1, H5P_DEFAULT);
      names.push_back(name);
    }
    return names;
  }

  // A time-dependent element (group with value) or a fixed dataset.
  std::vector<hsize_t> element(const std::string& path, std::vector<double>& value) const {
    return is_group(file_, path) ? doubles(file_, path + "/value", value) : doubles(file_, path, value);
  }

  hid_t file() const { return file_; }
  const std::string& where() const { return where_; }

 private:
  hid_t file_ = -1;
  std::string where_;
};

// ---- h5md_parse, step by step (each step reads one part of the file and refuses what
// does not fit the positions' shape [T,N,3]) ----

// The particle group: /particles/trajectory (ours after 0.2.0, and MDAnalysis's), else
// /particles/all (0.2.0 and earlier, which also linked it as trajectory; other writers),
// else the only group under /particles.
std::string particle_group(const Reader& r) {
  if (!r.exists(r.file(), "/particles")) r.fail("not an H5MD particle file: no /particles group");
  for (const char* group : {"/particles/trajectory", "/particles/all"})
    if (r.exists(r.file(), group)) return group;
  const auto names = r.children("/particles");
  if (names.size() != 1)
    r.fail("no /particles/trajectory or /particles/all group, and not exactly one other particle group");
  return "/particles/" + names[0];
}

// Frames and particles of the file, from the shape of its positions.
struct Shape {
  size_t t = 1, n = 0;
};

Shape read_positions(const Reader& r, const std::string& group, std::vector<double>& pos) {
  const auto pdims = r.element(group + "/position", pos);
  Shape s;
  if (pdims.size() == 3 && pdims[2] == 3)
    s.t = pdims[0], s.n = pdims[1];
  else if (pdims.size() == 2 && pdims[1] == 3)
    s.n = pdims[0];
  else
    r.fail(group + "/position has shape other than [T,N,3]");
  if (s.t == 0) r.fail("no frames in " + group + "/position");
  return s;
}

// Step and time of every frame (0 where the file has none, or none of the right length).
void read_clock(const Reader& r, const std::string& group, size_t t, std::vector<int64_t>& steps,
                std::vector<double>& times) {
  steps.assign(t, 0), times.assign(t, 0.0);
  if (!r.is_group(r.file(), group + "/position")) return;
  std::vector<int64_t> s;
  std::vector<double> tm;
  if (r.exists(r.file(), group + "/position/step") &&
      r.read(r.file(), group + "/position/step", s, H5T_NATIVE_INT64).size() <= 1 && s.size() == t)
    steps = s;
  if (r.exists(r.file(), group + "/position/time") && r.doubles(r.file(), group + "/position/time", tm).size() <= 1 &&
      tm.size() == t)
    times = tm;
}

// The box edges: one box or one per frame, diagonal [3] or full [3,3] (rows a, b, c).
struct BoxEdges {
  std::vector<double> edges;
  size_t count = 1;
  bool diagonal = false;
  Mat3 rows(size_t f) const {
    const size_t ef = count == 1 ? 0 : f;
    Mat3 m = Mat3::Zero();
    if (diagonal)
      for (int k = 0; k < 3; ++k) m(k, k) = edges[ef * 3 + k];
    else
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) m(a, b) = edges[ef * 9 + a * 3 + b];
    return m;
  }
};

BoxEdges read_box_edges(const Reader& r, const std::string& group, size_t t) {
  if (!r.exists(r.file(), group + "/box/edges")) r.fail("missing " + group + "/box/edges");
  BoxEdges b;
  const auto edims = r.element(group + "/box/edges", b.edges);
  for (size_t k = 0; k + 2 < edims.size(); ++k) b.count *= edims[k];
  b.diagonal = !edims.empty() && edims.back() == 3 && (edims.size() == 1 || edims[edims.size() - 2] != 3);
  if (b.diagonal) b.count = edims.size() == 1 ? 1 : edims[0];
  if (b.count != 1 && b.count != t)
    r.fail("box edges have " + std::to_string(b.count) + " frames, positions " + std::to_string(t));
  return b;
}

// Positions, clock, box (with the shear strain, which carries the full shear history when
// the stored tilt is reduced) and velocities of every frame.
Shape read_frames(const Reader& r, const std::string& group, ParticleData& data) {
  std::vector<double> pos;
  const Shape shape = read_positions(r, group, pos);
  const size_t t = shape.t, n = shape.n;
  std::vector<int64_t> steps;
  std::vector<double> times;
  read_clock(r, group, t, steps, times);
  const BoxEdges edges = read_box_edges(r, group, t);
  std::vector<double> strain;
  if (r.exists(r.file(), group + "/box/shear_strain")) r.element(group + "/box/shear_strain", strain);
  std::vector<double> vel;
  if (r.exists(r.file(), group + "/velocity")) {
    r.element(group + "/velocity", vel);
    if (vel.size() != t * n * 3) r.fail(group + "/velocity does not match position's shape");
  }

  data.frames.resize(t);
  for (size_t f = 0; f < t; ++f) {
    Frame& fr = data.frames[f];
    fr.step = steps[f];
    fr.time = times[f];
    fr.box = Box::from_edges(edges.rows(f), r.where());
    if (strain.size() == t && !fr.box.attach_shear_strain(strain[f]))
      r.fail("shear_strain does not match the box tilt in frame " + std::to_string(f));
    fr.position.resize(n);
    for (size_t i = 0; i < n; ++i)
      fr.position[i] = Vec3(pos[(f * n + i) * 3], pos[(f * n + i) * 3 + 1], pos[(f * n + i) * 3 + 2]);
    if (!vel.empty()) {
      fr.velocity.resize(n);
      for (size_t i = 0; i < n; ++i)
        fr.velocity[i] = Vec3(vel[(f * n + i) * 3], vel[(f * n + i) * 3 + 1], vel[(f * n + i) * 3 + 2]);
    }
  }
  return shape;
}

// Per-particle scalars: any other element of shape [T,N]; the angular velocity, one [T,N,3]
// element (files before 0.2 had three scalars, read with the others), as three scalars.
void read_particle_scalars(const Reader& r, const std::string& group, Shape s, ParticleData& data) {
  const size_t t = s.t, n = s.n;
  static const char* known[] = {"box", "position", "velocity", "diameter", "species",         "image",
                                "id",  "mass",     "force",    "charge",   "angular_velocity"};
  for (const std::string& name : r.children(group)) {
    bool skip = false;
    for (const char* k : known) skip |= name == k;
    if (skip || !r.is_group(r.file(), group + "/" + name)) continue;
    std::vector<double> v;
    const auto d = r.element(group + "/" + name, v);
    if (d.size() != 2 || d[0] != t || d[1] != n) continue;
    for (size_t f = 0; f < t; ++f) data.frames[f].scalars[name].assign(v.begin() + f * n, v.begin() + (f + 1) * n);
  }

  if (r.exists(r.file(), group + "/angular_velocity")) {
    std::vector<double> w;
    const auto d = r.element(group + "/angular_velocity", w);
    if (d.size() != 3 || d[0] != t || d[1] != n || d[2] != 3)
      r.fail(group + "/angular_velocity is not a [T,N,3] array");
    for (size_t f = 0; f < t; ++f)
      for (int k = 0; k < 3; ++k) {
        std::vector<double>& col = data.frames[f].scalars[std::string("angular_velocity_") + "xyz"[k]];
        col.resize(n);
        for (size_t i = 0; i < n; ++i) col[i] = w[(f * n + i) * 3 + k];
      }
  }
}

// One set of particles per file: a time-dependent id (H5MD marks absent particles by a fill
// value) or diameter must be the same in every frame, else later frames would be read with
// the first frame's particles. Diameters absent (foreign H5MD files): unit diameters.
void read_particle_set(const Reader& r, const std::string& group, Shape s, ParticleData& data) {
  const size_t t = s.t, n = s.n;
  if (r.exists(r.file(), group + "/id") && r.is_group(r.file(), group + "/id")) {
    std::vector<int64_t> id;
    const auto d = r.read(r.file(), group + "/id/value", id, H5T_NATIVE_INT64);
    if (d.size() != 2 || d[0] != t || d[1] != n) r.fail(group + "/id is not a [T,N] array like position");
    for (size_t f = 1; f < t; ++f)
      if (!std::equal(id.begin(), id.begin() + (long)n, id.begin() + (long)(f * n)))
        r.fail("frame " + std::to_string(f) + " has other particles (" + group +
               "/id) than frame 0: one set of particles per file");
  }
  if (r.exists(r.file(), group + "/diameter")) {
    r.element(group + "/diameter", data.diameter);
    if (data.diameter.size() == t * n && t > 1) {  // time-dependent: the same in every frame
      for (size_t f = 1; f < t; ++f)
        if (!std::equal(data.diameter.begin(), data.diameter.begin() + (long)n, data.diameter.begin() + (long)(f * n)))
          r.fail("frame " + std::to_string(f) + " has other diameters than frame 0: one set of diameters per file");
      data.diameter.resize(n);
    }
    if (data.diameter.size() != n)
      r.fail(group + "/diameter has " + std::to_string(data.diameter.size()) + " entries for " + std::to_string(n) +
             " particles");
  } else {
    data.diameter.assign(n, 1.0);
  }
}

void read_contacts(const Reader& r, ParticleData& data) {
  if (!r.exists(r.file(), "/connectivity/contacts")) return;
  data.contacts.listed = true;
  std::vector<int> pairs;
  const auto d = r.read(r.file(), "/connectivity/contacts", pairs, H5T_NATIVE_INT);
  if (d.size() != 2 || d[1] != 2) r.fail("/connectivity/contacts is not an [M,2] array");
  for (size_t k = 0; k < d[0]; ++k) data.contacts.pairs.push_back({pairs[2 * k], pairs[2 * k + 1]});
  if (r.exists(r.file(), "/connectivity/contact_data"))
    for (const std::string& name : r.children("/connectivity/contact_data"))
      r.doubles(r.file(), "/connectivity/contact_data/" + name, data.contacts.data[name]);
}

// The recorded series: /series (one row per recorded step); files before 0.2 kept them in
// /observables, which now holds only rows aligned with the frames (derived, not read back).
void read_series(const Reader& r, ParticleData& data) {
  const std::string series_group = r.exists(r.file(), "/series") ? "/series" : "/observables";
  if (!r.exists(r.file(), series_group)) return;
  for (const std::string& name : r.children(series_group)) {
    const std::string p = series_group + "/" + name;
    if (!r.is_group(r.file(), p) || !r.exists(r.file(), p + "/value")) continue;
    Series s;
    const auto d = r.doubles(r.file(), p + "/value", s.value);
    s.width = d.size() >= 2 ? (int)d[1] : 1;
    const size_t len = d.empty() ? 1 : d[0];
    if (r.exists(r.file(), p + "/step")) r.read(r.file(), p + "/step", s.step, H5T_NATIVE_INT64);
    if (r.exists(r.file(), p + "/time")) r.doubles(r.file(), p + "/time", s.time);
    s.step.resize(len, 0);
    s.time.resize(len, 0.0);
    data.observables[name] = std::move(s);
  }
}

void read_provenance(const Reader& r, ParticleData& data) {
  if (!r.exists(r.file(), "/parameters/provenance")) return;
  const std::string text = r.string_dataset("/parameters/provenance");
  try {
    data.provenance = json::parse(text);
  } catch (const std::exception&) {
    r.fail("/parameters/provenance is not valid JSON");
  }
  if (!data.provenance.is_array()) data.provenance = json::array({data.provenance});
}

}  // namespace

ParticleData h5md_parse(const std::vector<unsigned char>& bytes, const std::string& where) {
  Reader r(bytes, where);
  ParticleData data;
  data.source = where;
  const std::string group = particle_group(r);
  const Shape shape = read_frames(r, group, data);
  read_particle_scalars(r, group, shape, data);
  read_particle_set(r, group, shape, data);
  read_contacts(r, data);
  read_series(r, data);
  read_provenance(r, data);
  validate(data, where);
  return data;
}

}  // namespace sj
