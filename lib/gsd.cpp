#include "gsd.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <map>
#include <tuple>
#include <type_traits>
#include <utility>

#include "errors.hpp"
#include "stats.hpp"
#include "version.hpp"

namespace sj {

namespace {

using Bytes = std::vector<unsigned char>;

// The GSD file layer's numbers (GSD's file-layer specification, version 2.x).
constexpr uint64_t kMagic = 0x65DF65DF65DF65DFull;
constexpr size_t kHeaderSize = 256;  // magic .. namelist_allocated_entries (5 x 8), 2 x 4, 64 + 64 + 80
constexpr size_t kEntrySize = 32;    // frame, N, location (3 x 8), M (4), id (2), type, flags
constexpr size_t kNameBlock = 64;    // the name list is allocated in blocks of 64 bytes
constexpr size_t kNameField = 64;    // application and schema: 64 bytes each, 0-terminated
constexpr uint32_t version(uint32_t major, uint32_t minor) { return major << 16 | minor; }
constexpr uint32_t kFileLayer = version(2, 0);
constexpr uint32_t kHoomdSchema = version(1, 4);
const char* const kSchema = "hoomd";

// Chunk types (gsd_type): 1..10, and 11 (character, file layer 2.1) for text only.
enum GsdType : uint8_t { kU8 = 1, kU16, kU32, kU64, kI8, kI16, kI32, kI64, kF32, kF64, kChar };
size_t type_size(uint8_t t) {
  static const size_t size[] = {0, 1, 2, 4, 8, 1, 2, 4, 8, 4, 8, 1};
  return t < sizeof size / sizeof *size ? size[t] : 0;
}

// Little-endian, whatever the machine: GSD writes native order, and every machine that runs
// HOOMD is little-endian.
template <class T>
void put(Bytes& out, T v) {
  static_assert(std::is_integral<T>::value, "integers only");
  for (size_t k = 0; k < sizeof(T); ++k) out.push_back((unsigned char)((uint64_t)v >> (8 * k)));
}
void put_f32(Bytes& out, float v) {
  uint32_t u;
  std::memcpy(&u, &v, 4);
  put(out, u);
}
void put_f64(Bytes& out, double v) {
  uint64_t u;
  std::memcpy(&u, &v, 8);
  put(out, u);
}
uint64_t get(const unsigned char* p, size_t n) {
  uint64_t v = 0;
  for (size_t k = 0; k < n; ++k) v |= (uint64_t)p[k] << (8 * k);
  return v;
}

// ---- writing ----

// The chunks of a file as they are added; image() lays them out with the index and name list.
class ChunkWriter {
 public:
  void chunk(uint64_t frame, const std::string& name, uint8_t type, uint64_t n, uint32_t m, const Bytes& bytes) {
    if (bytes.size() != n * m * type_size(type)) throw InternalError("GSD chunk " + name + " has the wrong size");
    auto it = std::find(names_.begin(), names_.end(), name);
    if (it == names_.end()) it = names_.insert(names_.end(), name);
    entries_.push_back({frame, n, kHeaderSize + data_.size(), m, (uint16_t)(it - names_.begin()), type});
    data_.insert(data_.end(), bytes.begin(), bytes.end());
  }

  Bytes image() const {
    // The index is sorted by frame, then name id: GSD 2 readers find a chunk by binary search.
    std::vector<Entry> index = entries_;
    std::stable_sort(index.begin(), index.end(),
                     [](const Entry& a, const Entry& b) { return std::tie(a.frame, a.id) < std::tie(b.frame, b.id); });
    Bytes names;
    for (const std::string& n : names_) names.insert(names.end(), n.begin(), n.end()), names.push_back(0);
    // At least one 0 after the last name (the empty name ends the list), padded to whole blocks.
    const size_t name_blocks = names.size() / kNameBlock + 1;
    names.resize(name_blocks * kNameBlock, 0);

    Bytes out;
    out.reserve(kHeaderSize + data_.size() + index.size() * kEntrySize + names.size());
    const uint64_t index_at = kHeaderSize + data_.size();
    put(out, kMagic);
    put(out, index_at);
    put(out, (uint64_t)index.size());
    put(out, (uint64_t)(index_at + index.size() * kEntrySize));
    put(out, (uint64_t)name_blocks);
    put(out, kHoomdSchema);
    put(out, kFileLayer);
    const std::string application = std::string("shearjam ") + version_number();
    for (const std::string& field : {application, std::string(kSchema)}) {
      Bytes f(kNameField, 0);
      std::memcpy(f.data(), field.data(), std::min(field.size(), kNameField - 1));
      out.insert(out.end(), f.begin(), f.end());
    }
    out.resize(kHeaderSize, 0);  // reserved
    out.insert(out.end(), data_.begin(), data_.end());
    for (const Entry& e : index) {
      put(out, e.frame);
      put(out, e.n);
      put(out, e.location);
      put(out, e.m);
      put(out, e.id);
      put(out, e.type);
      put(out, (uint8_t)0);  // flags
    }
    out.insert(out.end(), names.begin(), names.end());
    return out;
  }

 private:
  struct Entry {
    uint64_t frame, n, location;
    uint32_t m;
    uint16_t id;
    uint8_t type;
  };
  std::vector<std::string> names_;
  std::vector<Entry> entries_;
  Bytes data_;
};

// HOOMD's box: [Lx, Ly, Lz, xy, xz, yz] with tilt factors (b_x/Ly, c_x/Lz, c_y/Lz; ours are lengths).
std::array<float, 6> hoomd_box(const Box& b) {
  return {(float)b.lx(),           (float)b.ly(), (float)b.lz(), (float)(b.xy() / b.ly()), (float)(b.xz() / b.lz()),
          (float)(b.yz() / b.lz())};
}

// HOOMD's position of r: in the box centred at the origin, every fractional coordinate in
// [-1/2, 1/2), in float32, and the box vectors taken off (the image). float32 rounding can put a
// coordinate on the upper face (outside: HOOMD refuses it) or below the lower one: such a
// coordinate is moved by one float inwards, z first (y's bounds depend on z, x's on both).
struct Centred {
  float r[3];
  int32_t image[3];
};
Centred centred(const Box& box, const std::array<float, 6>& hoomd, const Vec3& r) {
  Vec3 s = box.fractional(r);
  Centred c;
  for (int k = 0; k < 3; ++k) {
    double n = std::floor(s[k]);
    s[k] -= n;
    if (s[k] >= 1) s[k] = 0, n += 1;  // -1e-17 - floor(-1e-17) rounds to 1
    s[k] -= 0.5;
    c.image[k] = (int32_t)n;
  }
  const Vec3 x = box.cartesian(s);
  for (int k = 0; k < 3; ++k) c.r[k] = (float)x[k];
  // HOOMD's bounds (its schema's particles/position), from the box as stored.
  const double lx = hoomd[0], ly = hoomd[1], lz = hoomd[2], xy = hoomd[3], xz = hoomd[4], yz = hoomd[5];
  auto fit = [](float& v, double lo, double hi) {
    for (int step = 0; step < 8 && !(v >= lo && v < hi); ++step)
      v = std::nextafter(v, v < lo ? std::numeric_limits<float>::max() : -std::numeric_limits<float>::max());
  };
  fit(c.r[2], -lz / 2, lz / 2);
  fit(c.r[1], -ly / 2 + yz * c.r[2], ly / 2 + yz * c.r[2]);
  const double shift = (xz - xy * yz) * c.r[2] + xy * c.r[1];
  fit(c.r[0], -lx / 2 + shift, lx / 2 + shift);
  return c;
}

}  // namespace

bool looks_like_gsd(const std::vector<unsigned char>& bytes) {
  return bytes.size() >= 8 && get(bytes.data(), 8) == kMagic;
}

bool begins_like_gsd(const std::vector<unsigned char>& bytes) {
  if (bytes.empty() || bytes.size() >= kHeaderSize) return false;
  for (size_t k = 0; k < std::min<size_t>(bytes.size(), 8); ++k)
    if (bytes[k] != (unsigned char)(kMagic >> (8 * k))) return false;
  return true;
}

std::vector<unsigned char> gsd_image(const ParticleData& data) {
  validate(data, data.source);
  const size_t n = data.size();
  if (n > std::numeric_limits<uint32_t>::max())
    throw DataError(data.source, "GSD holds at most 2^32 - 1 particles (particles/N is uint32)");
  ChunkWriter w;
  // A chunk a frame lacks is frame 0's for a reader: velocities and images go into every frame
  // once any frame has them (zeros where a frame has none, HOOMD's default).
  bool velocities = false, images = false;
  for (const Frame& f : data.frames) {
    velocities |= !f.velocity.empty();
    for (const Vec3& r : f.position) {
      const Vec3 s = f.box.fractional(r);
      images |= !(s.minCoeff() >= 0 && s.maxCoeff() < 1);
    }
  }
  for (size_t k = 0; k < data.frames.size(); ++k) {
    const Frame& f = data.frames[k];
    const Box& b = f.box;
    if (f.step < 0)
      throw DataError(data.source, "frame " + std::to_string(k) + " has step " + std::to_string(f.step) +
                                       ": GSD's configuration/step is unsigned");
    Bytes bytes;
    put(bytes, (uint64_t)f.step);
    w.chunk(k, "configuration/step", kU64, 1, 1, bytes);
    if (k == 0) w.chunk(k, "configuration/dimensions", kU8, 1, 1, Bytes{3});
    const std::array<float, 6> hoomd = hoomd_box(b);
    bytes.clear();
    for (float v : hoomd) put_f32(bytes, v);
    w.chunk(k, "configuration/box", kF32, 6, 1, bytes);
    if (k == 0) {
      bytes.clear();
      put(bytes, (uint32_t)n);
      w.chunk(k, "particles/N", kU32, 1, 1, bytes);
      w.chunk(k, "particles/types", kI8, 1, 2, Bytes{'A', 0});
      w.chunk(k, "particles/typeid", kU32, n, 1, Bytes(4 * n, 0));
      bytes.clear();
      for (double d : data.diameter) put_f32(bytes, (float)d);
      w.chunk(k, "particles/diameter", kF32, n, 1, bytes);
    }
    Bytes position, image;
    for (const Vec3& r : f.position) {
      const Centred c = centred(b, hoomd, r);
      for (int a = 0; a < 3; ++a) put_f32(position, c.r[a]), put(image, c.image[a]);
    }
    w.chunk(k, "particles/position", kF32, n, 3, position);
    if (velocities) {
      bytes.clear();
      for (size_t i = 0; i < n; ++i)
        for (int a = 0; a < 3; ++a) put_f32(bytes, f.velocity.empty() ? 0.0f : (float)f.velocity[i][a]);
      w.chunk(k, "particles/velocity", kF32, n, 3, bytes);
    }
    if (images) w.chunk(k, "particles/image", kI32, n, 3, image);
    // Our exact values, as HOOMD keeps user data: log chunks.
    bytes.clear();
    for (double v : {b.lx(), b.ly(), b.lz(), b.xy(), b.xz(), b.yz()}) put_f64(bytes, v);
    w.chunk(k, "log/shearjam/box", kF64, 6, 1, bytes);
    if (k == 0) {
      bytes.clear();
      for (double d : data.diameter) put_f64(bytes, d);
      w.chunk(k, "log/shearjam/diameter", kF64, n, 1, bytes);
      const std::string prov = data.provenance.dump();
      if (!prov.empty()) w.chunk(k, "log/shearjam/provenance", kU8, prov.size(), 1, Bytes(prov.begin(), prov.end()));
    }
    bytes.clear();
    put_f64(bytes, b.shear_strain());
    w.chunk(k, "log/shearjam/shear_strain", kF64, 1, 1, bytes);
    bytes.clear();
    put_f64(bytes, f.time);
    w.chunk(k, "log/shearjam/time", kF64, 1, 1, bytes);
  }
  return w.image();
}

// ---- reading ----

namespace {

class GsdReader {
 public:
  struct Entry {
    uint64_t frame, n, location;
    uint32_t m;
    uint16_t id;
    uint8_t type;
  };

  GsdReader(const Bytes& bytes, const std::string& where) : b_(bytes), where_(where) {
    if (b_.size() < kHeaderSize)
      fail("truncated GSD file: " + std::to_string(b_.size()) + " bytes, shorter than the " +
           std::to_string(kHeaderSize) + "-byte header");
    if (get(b_.data(), 8) != kMagic) fail("not a GSD file (bad magic number)");
    const uint64_t index_at = get(&b_[8], 8), index_entries = get(&b_[16], 8);
    const uint64_t names_at = get(&b_[24], 8), name_blocks = get(&b_[32], 8);
    const uint32_t schema_version = (uint32_t)get(&b_[40], 4), layer = (uint32_t)get(&b_[44], 4);
    if (layer < version(1, 0) || layer >= version(3, 0))
      fail("GSD file layer version " + version_text(layer) + " (this reader knows 1.x and 2.x)");
    const std::string schema = field(112);
    if (schema != kSchema) fail("a GSD file of schema '" + schema + "', not HOOMD-blue's 'hoomd'");
    if (schema_version < version(1, 0) || schema_version >= version(2, 0))
      fail("hoomd schema version " + version_text(schema_version) + " (this reader knows 1.x)");

    // Both blocks inside the file first: a cut file is "truncated", whichever block it cut.
    if (!fits(index_at, index_entries, kEntrySize)) fail("the GSD index lies beyond the end of the file (truncated?)");
    if (!fits(names_at, name_blocks, kNameBlock) || name_blocks == 0)
      fail("the GSD name list lies beyond the end of the file (truncated?)");

    // The name list: 0-terminated names (file layer 1: one per 64-byte block), ended by an empty name.
    const size_t names_end = names_at + name_blocks * kNameBlock;
    if (b_[names_end - 1] != 0) fail("corrupt GSD name list (not 0-terminated)");
    for (size_t at = names_at; at < names_end && b_[at] != 0;) {
      const size_t len = std::strlen(reinterpret_cast<const char*>(&b_[at]));
      const std::string name(reinterpret_cast<const char*>(&b_[at]), len);
      if (ids_.count(name)) fail("corrupt GSD name list (the name '" + name + "' twice)");
      const size_t id = names_.size();
      if (id > std::numeric_limits<uint16_t>::max()) fail("corrupt GSD name list (more than 65536 names)");
      ids_[name] = (uint16_t)id;
      names_.push_back(name);
      at += layer < version(2, 0) ? kNameBlock : len + 1;
    }

    // The index: entries up to the first with location 0.
    for (uint64_t k = 0; k < index_entries; ++k) {
      const unsigned char* p = &b_[index_at + k * kEntrySize];
      Entry e{get(p, 8), get(p + 8, 8), get(p + 16, 8), (uint32_t)get(p + 24, 4), (uint16_t)get(p + 28, 2), p[30]};
      if (e.location == 0) break;
      const std::string at = "GSD index entry " + std::to_string(k);
      if (type_size(e.type) == 0) fail("corrupt " + at + " (type " + std::to_string(e.type) + ")");
      if (p[31] != 0) fail("corrupt " + at + " (flags " + std::to_string(p[31]) + ")");
      if (e.id >= names_.size()) fail("corrupt " + at + " (name id " + std::to_string(e.id) + ")");
      if (e.frame >= index_entries || (!entries_.empty() && e.frame < entries_.back().frame))
        fail("corrupt " + at + " (frame " + std::to_string(e.frame) + ")");
      const std::string what = "chunk " + names_[e.id] + " of frame " + std::to_string(e.frame);
      if (e.m == 0 || e.n > std::numeric_limits<uint64_t>::max() / e.m ||
          !fits(e.location, e.n * e.m, type_size(e.type)))
        fail("the " + what + " lies beyond the end of the file (truncated?)");
      if (!chunks_.emplace(std::make_pair(e.frame, e.id), entries_.size()).second) fail("the " + what + " twice");
      entries_.push_back(e);
    }
    frames_ = entries_.empty() ? 0 : entries_.back().frame + 1;
  }

  uint64_t frames() const { return frames_; }
  const std::string& where() const { return where_; }
  [[noreturn]] void fail(const std::string& what) const { throw DataError(where_, what); }

  // The chunk `name` of `frame`, nullptr when it has none.
  const Entry* find(uint64_t frame, const std::string& name) const {
    auto id = ids_.find(name);
    if (id == ids_.end()) return nullptr;
    auto it = chunks_.find(std::make_pair(frame, id->second));
    return it == chunks_.end() ? nullptr : &entries_[it->second];
  }
  // The schema's rule: a chunk a frame lacks is frame 0's.
  const Entry* chunk(uint64_t frame, const std::string& name) const {
    const Entry* e = find(frame, name);
    return e ? e : find(0, name);
  }
  const std::string& name(const Entry& e) const { return names_[e.id]; }

  // Every value of a numeric chunk as a double (HOOMD's are float32; a file may hold others).
  std::vector<double> reals(const Entry& e) const {
    if (e.type == kChar) fail("the chunk " + name(e) + " holds text, not numbers");
    const size_t size = type_size(e.type), count = e.n * e.m;
    std::vector<double> v(count);
    const unsigned char* p = &b_[e.location];
    for (size_t k = 0; k < count; ++k, p += size) {
      const uint64_t u = get(p, size);
      switch (e.type) {
        case kF32: {
          float f;
          const uint32_t u32 = (uint32_t)u;
          std::memcpy(&f, &u32, 4);
          v[k] = f;
          break;
        }
        case kF64:
          std::memcpy(&v[k], &u, 8);
          break;
        case kI8:
          v[k] = (int8_t)u;
          break;
        case kI16:
          v[k] = (int16_t)u;
          break;
        case kI32:
          v[k] = (int32_t)u;
          break;
        case kI64:
          v[k] = (double)(int64_t)u;
          break;
        default:
          v[k] = (double)u;
      }
    }
    return v;
  }
  // The one value of a 1x1 integer chunk (N, step).
  uint64_t count(const Entry& e) const {
    if (e.n * e.m != 1) fail("the chunk " + name(e) + " has " + std::to_string(e.n * e.m) + " values, not 1");
    if (e.type == kF32 || e.type == kF64 || e.type == kChar) fail("the chunk " + name(e) + " is not an integer");
    const uint64_t u = get(&b_[e.location], type_size(e.type));
    const bool is_signed = e.type >= kI8 && e.type <= kI64;
    if (is_signed && (u >> (8 * type_size(e.type) - 1)) & 1) fail("the chunk " + name(e) + " is negative");
    return u;
  }
  std::string text(const Entry& e) const {
    if (type_size(e.type) != 1) fail("the chunk " + name(e) + " is not bytes");
    const char* p = reinterpret_cast<const char*>(&b_[e.location]);
    return std::string(p, std::find(p, p + e.n * e.m, '\0'));
  }

 private:
  // count items of `size` bytes at `at` lie inside the file (no overflow).
  bool fits(uint64_t at, uint64_t count, uint64_t size) const {
    if (at > b_.size() || (size && count > (b_.size() - at) / size)) return false;
    return true;
  }
  std::string field(size_t at) const {
    const char* p = reinterpret_cast<const char*>(&b_[at]);
    return std::string(p, std::find(p, p + kNameField, '\0'));
  }
  static std::string version_text(uint32_t v) { return std::to_string(v >> 16) + "." + std::to_string(v & 0xffff); }

  const Bytes& b_;
  std::string where_;
  std::vector<std::string> names_;
  std::map<std::string, uint16_t> ids_;
  std::vector<Entry> entries_;
  std::map<std::pair<uint64_t, uint16_t>, size_t> chunks_;
  uint64_t frames_ = 0;
};

// a agrees with b to float32 rounding (2^-24 relative, with room for a tilt factor times a
// length) on the scale `scale`.
bool agrees(double a, double b, double scale) { return std::abs(a - b) <= 1e-6 * scale; }

}  // namespace

ParticleData gsd_parse(const std::vector<unsigned char>& bytes, const std::string& where,
                       std::vector<std::string>& notes) {
  const GsdReader g(bytes, where);
  if (g.frames() == 0) g.fail("a GSD file without frames");
  ParticleData data;
  data.source = where;
  const std::string where_note = where + ": ";
  bool noted_box = false, noted_strain = false, noted_diameter = false, noted_mass = false, float32 = false;
  double largest = 0;  // the largest |coordinate| read from float32 (its resolution, for the note)
  bool any_velocity = false;
  for (uint64_t k = 0; k < g.frames(); ++k)
    if (g.chunk(k, "particles/velocity")) any_velocity = true;

  for (uint64_t k = 0; k < g.frames(); ++k) {
    const std::string frame = "frame " + std::to_string(k);
    const GsdReader::Entry* e = g.chunk(k, "particles/N");
    const uint64_t n = e ? g.count(*e) : 0;
    if (n == 0) g.fail(frame + " has no particles (particles/N is 0 or absent)");
    if (k > 0 && n != data.size())
      g.fail(frame + " has " + std::to_string(n) + " particles, frame 0 has " + std::to_string(data.size()) +
             ": one set of particles per file");
    if ((e = g.chunk(k, "configuration/dimensions")) && g.count(*e) != 3)
      g.fail(frame + " is " + std::to_string(g.count(*e)) + "-dimensional: shearjam's spheres are 3D");
    // A per-particle chunk must have N rows of `cols` values: N is the same in every chunk.
    auto rows = [&](const GsdReader::Entry& c, uint32_t cols) {
      if (c.n != n || c.m != cols)
        g.fail("the chunk " + g.name(c) + " of " + frame + " is " + std::to_string(c.n) + "x" + std::to_string(c.m) +
               ", but particles/N is " + std::to_string(n) + " (" + std::to_string(n) + "x" + std::to_string(cols) +
               " expected)");
      return g.reals(c);
    };

    Frame f;
    if ((e = g.chunk(k, "configuration/step"))) {
      const uint64_t step = g.count(*e);
      if (step > (uint64_t)std::numeric_limits<int64_t>::max()) g.fail(frame + ": configuration/step is too large");
      f.step = (int64_t)step;
    }
    if ((e = g.chunk(k, "log/shearjam/time"))) {
      const auto t = g.reals(*e);
      if (t.size() == 1 && std::isfinite(t[0])) f.time = t[0];
    }

    // The box as HOOMD stores it (tilt factors), then ours (tilts as lengths), exact from our log
    // chunk when that agrees with it.
    std::vector<double> hb = {1, 1, 1, 0, 0, 0};  // the schema's default
    if ((e = g.chunk(k, "configuration/box"))) {
      hb = g.reals(*e);
      if (hb.size() != 6) g.fail(frame + ": configuration/box has " + std::to_string(hb.size()) + " values, not 6");
    }
    Box box;
    try {
      box = Box(hb[0], hb[1], hb[2], hb[3] * hb[1], hb[4] * hb[2], hb[5] * hb[2]);
    } catch (const DataError& err) {
      g.fail(frame + ": configuration/box: " + err.what());
    }
    const double scale = std::max({box.lx(), box.ly(), box.lz()});
    if ((e = g.chunk(k, "log/shearjam/box"))) {
      const auto x = g.reals(*e);
      bool same = x.size() == 6;
      const double ours[6] = {box.lx(), box.ly(), box.lz(), box.xy(), box.xz(), box.yz()};
      for (size_t a = 0; same && a < 6; ++a) same = agrees(x[a], ours[a], scale);
      if (same) {
        box = Box(x[0], x[1], x[2], x[3], x[4], x[5]);
      } else if (!noted_box) {
        noted_box = true;
        notes.push_back(where_note + "log/shearjam/box disagrees with configuration/box (" + frame +
                        "; the file was changed by another program?): the box taken from configuration/box");
      }
    }

    // Positions: HOOMD's box is centred at the origin, ours has a corner there; the shift is half
    // the box vectors of the box as the file gives it (before any reduction).
    e = g.chunk(k, "particles/position");
    if (!e) g.fail(frame + " has no particles/position (nor has frame 0)");
    const std::vector<double> x = rows(*e, 3);
    float32 |= e->type == kF32;
    const Vec3 half = box.cartesian(Vec3(0.5, 0.5, 0.5));
    const Box cell = box.is_reduced() ? box : box.reduced();
    f.position.resize(n);
    for (size_t i = 0; i < n; ++i) {
      const Vec3 r(x[3 * i], x[3 * i + 1], x[3 * i + 2]);
      if (!r.allFinite()) g.fail(frame + ": particle " + std::to_string(i) + " has a NaN or infinite position");
      largest = std::max(largest, r.cwiseAbs().maxCoeff());
      f.position[i] = cell.wrap_if_outside(r + half);
    }
    f.box = cell;

    // The strain: ours when it is the tilt's (up to box flips, to float32 rounding), else xz/lz.
    if ((e = g.chunk(k, "log/shearjam/shear_strain"))) {
      const auto s = g.reals(*e);
      bool kept = s.size() == 1 && f.box.attach_shear_strain(s[0]);
      if (!kept && s.size() == 1 && std::isfinite(s[0])) {
        Box sheared = f.box;
        sheared.set_shear_strain(s[0]);
        const double flips = (sheared.xz() - f.box.xz()) / f.box.lx();
        if (agrees(sheared.xz() - f.box.xz(), std::nearbyint(flips) * f.box.lx(), scale) && f.box.xy() == 0 &&
            f.box.yz() == 0) {
          // The tilt from the exact strain and the float32 lz: the same lattice to float32 rounding.
          f.box = sheared, kept = true;
          for (Vec3& r : f.position) r = f.box.wrap_if_outside(r);
        }
      }
      if (!kept && !noted_strain) {
        noted_strain = true;
        notes.push_back(where_note + "log/shearjam/shear_strain disagrees with the box tilt (" + frame +
                        "): the strain taken as xz/lz");
      }
    }

    if ((e = g.chunk(k, "particles/velocity"))) {
      const std::vector<double> v = rows(*e, 3);
      f.velocity.resize(n);
      for (size_t i = 0; i < n; ++i) f.velocity[i] = Vec3(v[3 * i], v[3 * i + 1], v[3 * i + 2]);
    } else if (any_velocity) {
      f.velocity.assign(n, Vec3::Zero());  // the schema's default where a later frame has them
    }

    std::vector<double> diameter(n, 1.0);
    if ((e = g.chunk(k, "particles/diameter"))) {
      diameter = rows(*e, 1);
      if (const GsdReader::Entry* exact = g.chunk(k, "log/shearjam/diameter")) {
        const std::vector<double> d = exact->n == n && exact->m == 1 ? g.reals(*exact) : std::vector<double>();
        bool same = d.size() == n;
        for (size_t i = 0; same && i < n; ++i) same = agrees(d[i], diameter[i], std::abs(diameter[i]));
        if (same) diameter = d;
      }
    } else if (!noted_diameter) {
      noted_diameter = true;
      notes.push_back("no particles/diameter in " + where + ": every diameter taken as 1");
    }
    if (k == 0)
      data.diameter = diameter;
    else if (diameter != data.diameter)
      g.fail(frame + " has other diameters than frame 0: one set of diameters per file");
    if ((e = g.chunk(k, "particles/mass")) && !noted_mass) {
      const std::vector<double> m = rows(*e, 1);
      if (std::any_of(m.begin(), m.end(), [](double v) { return v != 1; })) {
        noted_mass = true;
        notes.push_back("masses other than 1 in " + where + ": shearjam's tools take every mass as 1");
      }
    }
    data.frames.push_back(std::move(f));
  }

  if (const GsdReader::Entry* e = g.find(0, "log/shearjam/provenance")) {
    try {
      data.provenance = json::parse(g.text(*e));
    } catch (const json::exception&) {
      g.fail("log/shearjam/provenance is not valid JSON");
    }
    if (!data.provenance.is_array()) data.provenance = json::array({data.provenance});
  }
  if (float32)
    notes.push_back("positions in " + where + " are GSD float32: resolved to ~" + num(largest * 0x1p-24) +
                    " (2^-24 of the largest coordinate), not to the digits of an H5MD state");
  validate(data, where);
  return data;
}

}  // namespace sj
