#include "extxyz.hpp"

#include <Eigen/QR>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <set>
#include <sstream>

#include "errors.hpp"
#include "stats.hpp"

namespace sj {

namespace {
void append_number(std::string& out, double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  out += buf;
}
}  // namespace

std::string extxyz_text(const ParticleData& data) {
  validate(data, data.source);
  std::string out;
  const size_t n = data.size();
  for (const Frame& f : data.frames) {
    out += std::to_string(n) + "\nLattice=\"";
    const Mat3 e = f.box.edges();
    for (int k = 0; k < 9; ++k) {
      if (k) out += ' ';
      append_number(out, e(k / 3, k % 3));
    }
    out += "\" Properties=species:S:1:pos:R:3:radius:R:1";
    if (!f.velocity.empty()) out += ":vel:R:3";
    for (const auto& s : f.scalars) out += ":" + s.first + ":R:1";
    out += " pbc=\"T T T\" shear_strain=";
    append_number(out, f.box.shear_strain());
    out += " step=" + std::to_string(f.step) + " time=";
    append_number(out, f.time);
    out += '\n';
    for (size_t i = 0; i < n; ++i) {
      out += 'X';
      for (int k = 0; k < 3; ++k) out += ' ', append_number(out, f.position[i][k]);
      out += ' ', append_number(out, 0.5 * data.diameter[i]);
      if (!f.velocity.empty())
        for (int k = 0; k < 3; ++k) out += ' ', append_number(out, f.velocity[i][k]);
      for (const auto& s : f.scalars) out += ' ', append_number(out, s.second[i]);
      out += '\n';
    }
  }
  return out;
}

namespace {

// key=value pairs of the comment line; values may be "quoted".
std::map<std::string, std::string> parse_header(const std::string& line, const std::string& where, size_t lineno) {
  std::map<std::string, std::string> kv;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && std::isspace((unsigned char)line[i])) ++i;
    if (i >= line.size()) break;
    size_t k = i;
    while (k < line.size() && line[k] != '=' && !std::isspace((unsigned char)line[k])) ++k;
    std::string key = line.substr(i, k - i), value;
    if (k < line.size() && line[k] == '=') {
      ++k;
      if (k < line.size() && line[k] == '"') {
        const size_t end = line.find('"', k + 1);
        if (end == std::string::npos)
          throw DataError(where, "line " + std::to_string(lineno) + ": unterminated quote in extended XYZ header");
        value = line.substr(k + 1, end - k - 1);
        k = end + 1;
      } else {
        size_t end = k;
        while (end < line.size() && !std::isspace((unsigned char)line[end])) ++end;
        value = line.substr(k, end - k);
        k = end;
      }
    } else {
      value = "T";  // a bare key is a true flag
    }
    for (auto& c : key) c = (char)std::tolower((unsigned char)c);
    kv[key] = value;
    i = k;
  }
  return kv;
}

double to_double(const std::string& s, const std::string& where, size_t lineno) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end == s.c_str() || *end != '\0')
    throw DataError(where, "line " + std::to_string(lineno) + ": '" + s + "' is not a number");
  return v;
}

struct Property {
  std::string name;
  char type;
  int count;
};

// Rotates a general lattice (rows a, b, c) and the positions into restricted triclinic form.
Box restricted_box(Mat3 rows, Positions& pos, const std::string& where) {
  const double scale = rows.cwiseAbs().maxCoeff();
  const bool restricted = std::abs(rows(0, 1)) <= 1e-12 * scale && std::abs(rows(0, 2)) <= 1e-12 * scale &&
                          std::abs(rows(1, 2)) <= 1e-12 * scale;
  if (!restricted) {
    if (rows.determinant() <= 0) throw DataError(where, "Lattice is left-handed or degenerate");
    Eigen::HouseholderQR<Mat3> qr(rows.transpose());
    Mat3 q = qr.householderQ(), r = qr.matrixQR().triangularView<Eigen::Upper>();
    for (int k = 0; k < 3; ++k)
      if (r(k, k) < 0) r.row(k) *= -1, q.col(k) *= -1;
    rows = r.transpose();
    for (Vec3& p : pos) p = (p.transpose() * q).transpose();
    rows(0, 1) = rows(0, 2) = rows(1, 2) = 0;
  }
  // The same lattice in its reduced basis (tilts within half a box length): a cube tilted by
  // exactly 10 box lengths is a cube, not a box 0.4 wide (its perpendicular widths are the
  // reduced basis's).
  const Box box = Box::from_edges(rows, where);
  return box.is_reduced() ? box : box.reduced();
}

}  // namespace

ParticleData extxyz_parse(const std::string& text, const std::string& where) {
  ParticleData data;
  data.source = where;
  std::set<std::string> warned_columns;  // columns not kept, named once per file
  std::istringstream in(text);
  std::string line;
  size_t lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;  // blank lines between frames
    char* end = nullptr;
    const long long n = std::strtoll(line.c_str(), &end, 10);
    if (end == line.c_str() || std::string(end).find_first_not_of(" \t\r") != std::string::npos)
      throw DataError(where, "line " + std::to_string(lineno) + ": expected a particle count, found '" + line + "'");
    if (n <= 0) throw DataError(where, "line " + std::to_string(lineno) + ": particle count must be positive");
    const size_t count_line = lineno;
    if (!std::getline(in, line)) throw DataError(where, "truncated: no header line after the particle count");
    ++lineno;
    const auto kv = parse_header(line, where, lineno);
    auto lat = kv.find("lattice");
    if (lat == kv.end())
      throw DataError(where, "line " + std::to_string(lineno) + ": no Lattice= (a periodic box is required)");
    std::istringstream ls(lat->second);
    Mat3 rows;
    for (int k = 0; k < 9; ++k) {
      std::string tok;
      if (!(ls >> tok)) throw DataError(where, "line " + std::to_string(lineno) + ": Lattice needs 9 numbers");
      rows(k / 3, k % 3) = to_double(tok, where, lineno);
    }
    std::vector<Property> props;
    {
      auto pr = kv.find("properties");
      std::string spec = pr == kv.end() ? "species:S:1:pos:R:3" : pr->second;
      std::istringstream ps(spec);
      std::string name, type, count;
      while (std::getline(ps, name, ':') && std::getline(ps, type, ':') && std::getline(ps, count, ':')) {
        for (auto& c : name) c = (char)std::tolower((unsigned char)c);
        props.push_back({name, type.empty() ? 'R' : type[0], std::atoi(count.c_str())});
      }
      bool has_pos = false;
      for (auto& p : props) has_pos |= p.name == "pos" && p.count == 3;
      if (!has_pos) throw DataError(where, "line " + std::to_string(lineno) + ": Properties has no pos:R:3");
      // A column kept as a per-particle value becomes an H5MD element of /particles/trajectory: a
      // name those already use (box, position, ...) or that is no HDF5 name is a data error
      // naming it (it was an internal error at the write, or a file gofr then refused).
      for (const Property& p : props) {
        if (p.name == "pos" || p.name == "radius" || p.name == "diameter" || p.type == 'S' || p.type == 'L') continue;
        const bool velocity = (p.name == "vel" || p.name == "velo" || p.name == "velocities") && p.count == 3;
        if (velocity) continue;
        const bool reserved = p.name == "box" || p.name == "position" || p.name == "velocity" || p.name == "image" ||
                              p.name == "species" || p.name == "id" || p.name == "angular_velocity" ||
                              p.name.rfind("angular_velocity_", 0) == 0;
        const bool bad_name =
            p.name.empty() || p.name == "." || p.name == ".." || p.name.find_first_of("/.") != std::string::npos;
        if (p.count == 1 && (reserved || bad_name))
          throw DataError(where, "line " + std::to_string(lineno) + ": the column '" + p.name + "' cannot be kept (" +
                                     (bad_name ? "not a name HDF5 groups can have"
                                               : "a name the particle files use for their own data") +
                                     "): rename it");
        if (p.count != 1 && !warned_columns.count(p.name)) {
          warned_columns.insert(p.name);
          data.notes.push_back(where + ": column '" + p.name + "' (" + std::to_string(p.count) +
                               " components) is not kept");
        }
      }
    }
    // The count must fit in what is left of the text (each of the n lines has its columns, a
    // character and a separator each): a wrong count is refused here, before any allocation.
    {
      long long columns = 0;
      for (const Property& p : props) columns += std::max(1, p.count);
      const long long at = (long long)in.tellg();
      const long long left = at < 0 ? 0 : (long long)text.size() - at;
      if (n > (left + 1) / (2 * columns))
        throw DataError(where, "line " + std::to_string(count_line) + ": the particle count " + std::to_string(n) +
                                   " cannot be right (a wrong count, or the file is truncated): " + std::to_string(n) +
                                   " lines of " + std::to_string(columns) + " columns need at least " +
                                   num(2.0 * (double)n * (double)columns - 1) + " bytes, and the file has " +
                                   std::to_string(left) + " left");
    }
    Frame f;
    f.position.resize((size_t)n);
    std::vector<double> diameter((size_t)n, 1.0);
    bool has_vel = false;
    for (auto& p : props) has_vel |= (p.name == "vel" || p.name == "velo" || p.name == "velocities") && p.count == 3;
    if (has_vel) f.velocity.resize((size_t)n);
    for (long long i = 0; i < n; ++i) {
      if (!std::getline(in, line))
        throw DataError(where,
                        "truncated: expected " + std::to_string(n) + " particle lines, found " + std::to_string(i));
      ++lineno;
      std::istringstream cs(line);
      for (const Property& p : props) {
        for (int c = 0; c < p.count; ++c) {
          std::string tok;
          if (!(cs >> tok)) throw DataError(where, "line " + std::to_string(lineno) + ": too few columns");
          if (p.type == 'S' || p.type == 'L') continue;
          const double v = to_double(tok, where, lineno);
          if (p.name == "pos")
            f.position[i][c] = v;
          else if (p.name == "radius")
            diameter[i] = 2 * v;
          else if (p.name == "diameter")
            diameter[i] = v;
          else if (has_vel && (p.name == "vel" || p.name == "velo" || p.name == "velocities"))
            f.velocity[i][c] = v;
          else if (p.count == 1) {
            auto& col = f.scalars[p.name];
            col.resize((size_t)n);
            col[i] = v;
          }
        }
      }
      // Nothing after the declared columns: without Properties= a fifth column (a radius, by
      // the look of it) was dropped and d = 1 assumed.
      std::string extra;
      if (cs >> extra)
        throw DataError(where, "line " + std::to_string(lineno) + ": more columns than " +
                                   (kv.count("properties") ? "Properties= declares"
                                                           : "the default species:S:1:pos:R:3 (the header has no "
                                                             "Properties=; radii need e.g. "
                                                             "Properties=species:S:1:pos:R:3:radius:R:1)") +
                                   ": '" + extra + "'");
    }
    f.box = restricted_box(rows, f.position, where);
    if (auto s = kv.find("shear_strain"); s != kv.end())
      if (!f.box.attach_shear_strain(to_double(s->second, where, lineno)))
        throw DataError(where, "shear_strain does not match the Lattice tilt");
    if (auto s = kv.find("step"); s != kv.end()) f.step = (int64_t)to_double(s->second, where, lineno);
    if (auto s = kv.find("time"); s != kv.end()) f.time = to_double(s->second, where, lineno);
    // One set of particles per file: later frames are read with the first frame's diameters.
    const std::string frame = "frame " + std::to_string(data.frames.size());
    if (data.frames.empty())
      data.diameter = diameter;
    else if ((size_t)n != data.size())
      throw DataError(where, frame + " (line " + std::to_string(count_line) + ") has " + std::to_string(n) +
                                 " particles, frame 0 has " + std::to_string(data.size()) +
                                 ": one set of particles per file");
    else if (diameter != data.diameter)
      throw DataError(where, frame + " (line " + std::to_string(count_line) +
                                 ") has other diameters than frame 0: one set of diameters per file");
    data.frames.push_back(std::move(f));
  }
  if (data.frames.empty()) throw DataError(where, "empty extended XYZ input");
  validate(data, where);
  return data;
}

}  // namespace sj
