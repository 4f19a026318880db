#include "h5md.hpp"

#include "errors.hpp"
#include "version.hpp"

#include <hdf5.h>
#include <hdf5_hl.h>

#include <cstring>
#include <functional>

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

void check(herr_t status, const char* what) {
  if (status < 0) throw InternalError(std::string("HDF5 failed to ") + what);
}

// ---------- writing ----------

class Writer {
 public:
  Writer() {
    Handle fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
    check(H5Pset_fapl_core(fapl, 1 << 16, 0), "set the in-memory driver");
    // Oldest compatible format: Debian's h5py, MDAnalysis and h5dump all read it.
    file_ = H5Fcreate("shearjam-image.h5", H5F_ACC_TRUNC, H5P_DEFAULT, fapl);
    if (file_ < 0) throw InternalError("HDF5 could not create an in-memory file");
    gcpl_ = H5Pcreate(H5P_GROUP_CREATE);
    check(H5Pset_obj_track_times(gcpl_, 0), "disable group timestamps");
    dcpl_ = H5Pcreate(H5P_DATASET_CREATE);
    check(H5Pset_obj_track_times(dcpl_, 0), "disable dataset timestamps");
  }
  ~Writer() {
    H5Pclose(gcpl_);
    H5Pclose(dcpl_);
    if (file_ >= 0) H5Fclose(file_);
  }

  hid_t group(hid_t parent, const std::string& name) {
    hid_t g = H5Gcreate2(parent, name.c_str(), H5P_DEFAULT, gcpl_, H5P_DEFAULT);
    if (g < 0) throw InternalError("HDF5 could not create group " + name);
    open_.emplace_back(g);
    return g;
  }

  void dataset(hid_t parent, const std::string& name, hid_t type, const std::vector<hsize_t>& dims,
               const void* buf) {
    Handle space(dims.empty() ? H5Screate(H5S_SCALAR) : H5Screate_simple((int)dims.size(), dims.data(), nullptr),
                 H5Sclose);
    Handle ds(H5Dcreate2(parent, name.c_str(), type, space, H5P_DEFAULT, dcpl_, H5P_DEFAULT), H5Dclose);
    if (!ds.ok()) throw InternalError("HDF5 could not create dataset " + name);
    bool empty = false;
    for (hsize_t d : dims) empty |= d == 0;
    if (!empty) check(H5Dwrite(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf), "write a dataset");
  }
  void doubles(hid_t parent, const std::string& name, const std::vector<hsize_t>& dims, const double* buf) {
    dataset(parent, name, H5T_NATIVE_DOUBLE, dims, buf);
  }

  void string_attr(hid_t obj, const std::string& name, const std::vector<std::string>& values, bool array) {
    Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(type, H5T_VARIABLE);
    H5Tset_cset(type, H5T_CSET_UTF8);
    hsize_t n = values.size();
    Handle space(array ? H5Screate_simple(1, &n, nullptr) : H5Screate(H5S_SCALAR), H5Sclose);
    Handle attr(H5Acreate2(obj, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
    std::vector<const char*> ptrs;
    for (const auto& v : values) ptrs.push_back(v.c_str());
    check(H5Awrite(attr, type, ptrs.data()), "write a string attribute");
  }
  void int_attr(hid_t obj, const std::string& name, const std::vector<int>& values, bool array) {
    hsize_t n = values.size();
    Handle space(array ? H5Screate_simple(1, &n, nullptr) : H5Screate(H5S_SCALAR), H5Sclose);
    Handle attr(H5Acreate2(obj, name.c_str(), H5T_NATIVE_INT, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
    check(H5Awrite(attr, H5T_NATIVE_INT, values.data()), "write an integer attribute");
  }
  void string_dataset(hid_t parent, const std::string& name, const std::string& text) {
    Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(type, H5T_VARIABLE);
    H5Tset_cset(type, H5T_CSET_UTF8);
    const char* p = text.c_str();
    dataset(parent, name, type, {}, &p);
  }

  // An H5MD time-dependent element: step, time, value.
  void element(hid_t parent, const std::string& name, const std::vector<int64_t>& step,
               const std::vector<double>& time, const std::vector<hsize_t>& value_dims, const double* value) {
    hid_t g = group(parent, name);
    dataset(g, "step", H5T_NATIVE_INT64, {step.size()}, step.data());
    doubles(g, "time", {time.size()}, time.data());
    doubles(g, "value", value_dims, value);
  }

  std::vector<unsigned char> image() {
    for (auto it = open_.rbegin(); it != open_.rend(); ++it) H5Gclose(*it);
    open_.clear();
    check(H5Fflush(file_, H5F_SCOPE_GLOBAL), "flush the in-memory file");
    const ssize_t size = H5Fget_file_image(file_, nullptr, 0);
    if (size <= 0) throw InternalError("HDF5 returned an empty file image");
    std::vector<unsigned char> buf((size_t)size);
    if (H5Fget_file_image(file_, buf.data(), buf.size()) != size) throw InternalError("HDF5 file image is short");
    return buf;
  }

  hid_t file() const { return file_; }

 private:
  hid_t file_ = -1, gcpl_ = -1, dcpl_ = -1;
  std::vector<hid_t> open_;
};

}  // namespace

std::vector<unsigned char> h5md_image(const ParticleData& data) {
  validate(data, data.source);
  Writer w;
  const size_t n = data.size(), t = data.frames.size();

  hid_t h5md = w.group(w.file(), "h5md");
  w.int_attr(h5md, "version", {1, 1}, true);
  hid_t creator = w.group(h5md, "creator");
  w.string_attr(creator, "name", {"shearjam"}, false);
  w.string_attr(creator, "version", {version_string()}, false);
  hid_t author = w.group(h5md, "author");
  w.string_attr(author, "name", {"shearjam"}, false);

  std::vector<int64_t> steps(t);
  std::vector<double> times(t);
  for (size_t f = 0; f < t; ++f) steps[f] = data.frames[f].step, times[f] = data.frames[f].time;

  hid_t particles = w.group(w.file(), "particles");
  hid_t all = w.group(particles, "all");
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
  w.element(box, "edges", steps, times, {t, 3, 3}, edges.data());
  w.element(box, "shear_strain", steps, times, {t}, strain.data());

  auto per_particle_vectors = [&](const char* name, Positions Frame::*member) {
    std::vector<double> buf(t * n * 3);
    for (size_t f = 0; f < t; ++f)
      for (size_t i = 0; i < n; ++i)
        for (int k = 0; k < 3; ++k) buf[(f * n + i) * 3 + k] = (data.frames[f].*member)[i][k];
    w.element(all, name, steps, times, {t, n, 3}, buf.data());
  };
  per_particle_vectors("position", &Frame::position);
  if (!data.frames[0].velocity.empty()) per_particle_vectors("velocity", &Frame::velocity);
  for (const auto& [name, first] : data.frames[0].scalars) {
    std::vector<double> buf;
    buf.reserve(t * n);
    for (const Frame& f : data.frames) {
      auto it = f.scalars.find(name);
      if (it == f.scalars.end()) throw InternalError("per-particle '" + name + "' missing in some frames");
      buf.insert(buf.end(), it->second.begin(), it->second.end());
    }
    w.element(all, name, steps, times, {t, n}, buf.data());
  }
  w.doubles(all, "diameter", {n}, data.diameter.data());

  if (!data.contacts.empty()) {
    hid_t conn = w.group(w.file(), "connectivity");
    std::vector<int> pairs;
    for (const auto& p : data.contacts.pairs) pairs.push_back(p[0]), pairs.push_back(p[1]);
    w.dataset(conn, "contacts", H5T_NATIVE_INT, {data.contacts.pairs.size(), 2}, pairs.data());
    Handle ds(H5Dopen2(conn, "contacts", H5P_DEFAULT), H5Dclose);
    w.string_attr(ds, "particles_group", {"/particles/all"}, false);
    if (!data.contacts.data.empty()) {
      hid_t cd = w.group(conn, "contact_data");
      for (const auto& [name, v] : data.contacts.data) w.doubles(cd, name, {v.size()}, v.data());
    }
  }

  if (!data.observables.empty()) {
    hid_t obs = w.group(w.file(), "observables");
    for (const auto& [name, s] : data.observables) {
      std::vector<hsize_t> dims{s.size()};
      if (s.width > 1) dims.push_back((hsize_t)s.width);
      if (s.value.size() != s.size() * (size_t)s.width) throw InternalError("observable '" + name + "' is ragged");
      w.element(obs, name, s.step, s.time, dims, s.value.data());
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
      if (H5Lexists(loc, part.c_str(), H5P_DEFAULT) <= 0) return false;
      if (pos == std::string::npos) return true;
    }
  }
  bool is_group(hid_t loc, const std::string& path) const {
    H5O_info_t info;
    if (H5Oget_info_by_name(loc, path.c_str(), &info, H5P_DEFAULT) < 0) return false;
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
    out.resize(count);
    if (count > 0 && H5Dread(ds, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
      fail("cannot read dataset " + path + " (truncated file?)");
    return dims;
  }
  std::vector<hsize_t> doubles(hid_t loc, const std::string& path, std::vector<double>& out) const {
    return read(loc, path, out, H5T_NATIVE_DOUBLE);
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

}  // namespace

ParticleData h5md_parse(const std::vector<unsigned char>& bytes, const std::string& where) {
  Reader r(bytes, where);
  ParticleData data;
  data.source = where;
  if (!r.exists(r.file(), "/particles")) r.fail("not an H5MD particle file: no /particles group");
  std::string group = "/particles/all";
  if (!r.exists(r.file(), group)) {
    const auto names = r.children("/particles");
    if (names.size() != 1) r.fail("no /particles/all group, and not exactly one other particle group");
    group = "/particles/" + names[0];
  }

  std::vector<double> pos;
  const auto pdims = r.element(group + "/position", pos);
  size_t t = 1, n = 0;
  if (pdims.size() == 3 && pdims[2] == 3)
    t = pdims[0], n = pdims[1];
  else if (pdims.size() == 2 && pdims[1] == 3)
    n = pdims[0];
  else
    r.fail(group + "/position has shape other than [T,N,3]");
  if (t == 0) r.fail("no frames in " + group + "/position");

  std::vector<int64_t> steps(t, 0);
  std::vector<double> times(t, 0.0);
  if (r.is_group(r.file(), group + "/position")) {
    std::vector<int64_t> s;
    std::vector<double> tm;
    if (r.exists(r.file(), group + "/position/step") &&
        r.read(r.file(), group + "/position/step", s, H5T_NATIVE_INT64).size() <= 1 && s.size() == t)
      steps = s;
    if (r.exists(r.file(), group + "/position/time") && r.doubles(r.file(), group + "/position/time", tm).size() <= 1 &&
        tm.size() == t)
      times = tm;
  }

  if (!r.exists(r.file(), group + "/box/edges")) r.fail("missing " + group + "/box/edges");
  std::vector<double> edges;
  const auto edims = r.element(group + "/box/edges", edges);
  size_t ecount = 1;
  for (size_t k = 0; k + 2 < edims.size(); ++k) ecount *= edims[k];
  const bool diagonal = !edims.empty() && edims.back() == 3 && (edims.size() == 1 || edims[edims.size() - 2] != 3);
  if (diagonal) ecount = edims.size() == 1 ? 1 : edims[0];
  if (ecount != 1 && ecount != t) r.fail("box edges have " + std::to_string(ecount) + " frames, positions " + std::to_string(t));
  std::vector<double> strain;
  if (r.exists(r.file(), group + "/box/shear_strain")) r.element(group + "/box/shear_strain", strain);

  std::vector<double> vel;
  if (r.exists(r.file(), group + "/velocity")) {
    const auto vdims = r.element(group + "/velocity", vel);
    if (vel.size() != t * n * 3) r.fail(group + "/velocity does not match position's shape");
    (void)vdims;
  }

  data.frames.resize(t);
  for (size_t f = 0; f < t; ++f) {
    Frame& fr = data.frames[f];
    fr.step = steps[f];
    fr.time = times[f];
    const size_t ef = ecount == 1 ? 0 : f;
    Mat3 rows = Mat3::Zero();
    if (diagonal)
      for (int k = 0; k < 3; ++k) rows(k, k) = edges[ef * 3 + k];
    else
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) rows(a, b) = edges[ef * 9 + a * 3 + b];
    fr.box = Box::from_edges(rows, where);
    // The tilt stored may be reduced; the strain carries the full shear history.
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

  // Per-particle scalars: any other element of shape [T,N].
  static const char* known[] = {"box", "position", "velocity", "diameter", "species", "image", "id", "mass",
                                "force", "charge"};
  for (const std::string& name : r.children(group)) {
    bool skip = false;
    for (const char* k : known) skip |= name == k;
    if (skip || !r.is_group(r.file(), group + "/" + name)) continue;
    std::vector<double> v;
    const auto d = r.element(group + "/" + name, v);
    if (d.size() != 2 || d[0] != t || d[1] != n) continue;
    for (size_t f = 0; f < t; ++f) data.frames[f].scalars[name].assign(v.begin() + f * n, v.begin() + (f + 1) * n);
  }

  if (r.exists(r.file(), group + "/diameter")) {
    r.element(group + "/diameter", data.diameter);
    if (data.diameter.size() == t * n && t > 1) data.diameter.resize(n);  // time-dependent: first frame
    if (data.diameter.size() != n) r.fail(group + "/diameter has " + std::to_string(data.diameter.size()) + " entries for " + std::to_string(n) + " particles");
  } else {
    data.diameter.assign(n, 1.0);  // foreign H5MD files: unit diameters
  }

  if (r.exists(r.file(), "/connectivity/contacts")) {
    std::vector<int> pairs;
    const auto d = r.read(r.file(), "/connectivity/contacts", pairs, H5T_NATIVE_INT);
    if (d.size() != 2 || d[1] != 2) r.fail("/connectivity/contacts is not an [M,2] array");
    for (size_t k = 0; k < d[0]; ++k) data.contacts.pairs.push_back({pairs[2 * k], pairs[2 * k + 1]});
    if (r.exists(r.file(), "/connectivity/contact_data"))
      for (const std::string& name : r.children("/connectivity/contact_data"))
        r.doubles(r.file(), "/connectivity/contact_data/" + name, data.contacts.data[name]);
  }

  if (r.exists(r.file(), "/observables"))
    for (const std::string& name : r.children("/observables")) {
      const std::string p = "/observables/" + name;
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

  if (r.exists(r.file(), "/parameters/provenance")) {
    const std::string text = r.string_dataset("/parameters/provenance");
    try {
      data.provenance = json::parse(text);
    } catch (const std::exception&) {
      r.fail("/parameters/provenance is not valid JSON");
    }
    if (!data.provenance.is_array()) data.provenance = json::array({data.provenance});
  }
  validate(data, where);
  return data;
}

}  // namespace sj
