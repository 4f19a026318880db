#include "lammps_io.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <sstream>

#include "errors.hpp"
#include "stats.hpp"
#include "version.hpp"

namespace sj {
namespace {

std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::string line;
  std::istringstream in(text);
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    lines.push_back(line);
  }
  return lines;
}

// The line without its "# comment", as whitespace-separated words.
std::vector<std::string> words(const std::string& line) {
  std::istringstream in(line.substr(0, line.find('#')));
  std::vector<std::string> w;
  std::string s;
  while (in >> s) w.push_back(s);
  return w;
}

bool blank(const std::string& line) { return words(line).empty(); }

class Parser {
 public:
  Parser(std::string where) : where_(std::move(where)) {}
  [[noreturn]] void fail(size_t lineno, const std::string& what) const {
    throw DataError(where_, "line " + std::to_string(lineno + 1) + ": " + what);
  }
  double real(const std::string& s, size_t lineno) const {
    char* end = nullptr;
    const double v = std::strtod(s.c_str(), &end);
    if (s.empty() || *end != '\0' || !std::isfinite(v)) fail(lineno, "'" + s + "' is not a finite number");
    return v;
  }
  // A coordinate: the number; its text's significant digits and its size (times `unit`, the
  // box edge for scaled coordinates) are kept for coarsest_resolution(). Writers that strip
  // trailing zeros (%g writes 3.00000 as "3") hide a token's own precision, so the precision is
  // that of the file's longest coordinate, applied to its largest.
  double coordinate(const std::string& s, size_t lineno, double unit = 1) {
    const double v = real(s, lineno);
    int digits = 0;
    bool leading = true;
    for (char ch : s.substr(0, s.find_first_of("eE"))) {
      if (ch < '0' || ch > '9') continue;
      if (ch == '0' && leading) continue;
      leading = false, ++digits;
    }
    if (digits > digits_) digits_ = digits;
    ++tokens_;
    if (s.find_first_of(".eE") != std::string::npos) decimal_ = true;
    largest_ = std::max(largest_, std::abs(v) * unit);
    return v;
  }
  // The place value of the last digit of the largest coordinate at the file's precision.
  double coarsest_resolution() const {
    // Integer coordinates only (a lattice written by hand) are exact, whatever their digits; and
    // a few short tokens ("0.5") say nothing of the writer's precision (with %g one coordinate in
    // ten loses a trailing zero, so 12 tokens of 6 digits show 6 digits but for 1e-12).
    if (!decimal_ || digits_ == 0 || !(largest_ > 0) || tokens_ < kTokensToJudge) return 0;
    return std::pow(10.0, std::floor(std::log10(largest_)) - (digits_ - 1));
  }
  int significant_digits() const { return digits_; }
  long long integer(const std::string& s, size_t lineno) const {
    char* end = nullptr;
    const long long v = std::strtoll(s.c_str(), &end, 10);
    if (s.empty() || *end != '\0') fail(lineno, "'" + s + "' is not an integer");
    return v;
  }
  const std::string& where() const { return where_; }

 private:
  static constexpr long kTokensToJudge = 12;  // 4 spheres
  int digits_ = 0;
  long tokens_ = 0;
  double largest_ = 0;
  bool decimal_ = false;
  std::string where_;
};

// Our box and the offset to subtract from LAMMPS positions.
struct LammpsBox {
  double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
  double xy = 0, xz = 0, yz = 0;
  Box box(const std::string& where) const {
    try {
      return Box(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2], xy, xz, yz);
    } catch (const DataError& e) {
      throw DataError(where, e.what());
    }
  }
};

// The strain written in our own title lines ("shear_strain = G"); NaN when absent.
double strain_in_title(const std::string& title) {
  const size_t k = title.find("shear_strain = ");
  if (k == std::string::npos) return std::nan("");
  return std::strtod(title.c_str() + k + 15, nullptr);
}

// Position in our box (origin 0) from a LAMMPS position, wrapped into the cell.
Vec3 to_ours(const Box& box, const LammpsBox& lb, const Vec3& r) {
  return box.wrap_if_outside(Vec3(r[0] - lb.lo[0], r[1] - lb.lo[1], r[2] - lb.lo[2]));
}

// Positions written with too few digits cannot resolve contacts: the paper's tolerance is
// 1e-5 sigma and g(r) is read down to r - sigma ~ 1e-10. LAMMPS's default dump format (%g, six
// significant digits) leaves 1e-5 in a box of 10; a warning says so, and how to write them.
constexpr double kCoarsestResolution = 1e-7;  // in units of the mean diameter

void precision_note(const Parser& p, const ParticleData& data, std::vector<std::string>& notes) {
  double mean_d = 0;
  for (double d : data.diameter) mean_d += d / (double)data.size();
  if (!(p.coarsest_resolution() > kCoarsestResolution * mean_d)) return;
  notes.push_back("positions in " + p.where() + " carry only " + num(p.coarsest_resolution()) + " (" +
                  std::to_string(p.significant_digits()) + " significant digits), above " + num(kCoarsestResolution) +
                  " of a diameter: contacts at a tolerance of 1e-5 are not resolved; write dumps with "
                  "dump_modify format float %.17g");
}

void finish(ParticleData& data, double title_strain, const std::string& where, std::vector<std::string>& notes) {
  if (std::isfinite(title_strain))
    for (Frame& f : data.frames)
      if (!f.box.attach_shear_strain(title_strain))
        notes.push_back("the title's shear_strain does not match the box tilt: strain taken as xz/lz");
  validate(data, where);
}

}  // namespace

bool looks_like_lammps_dump(const std::string& head) {
  size_t k = head.find_first_not_of(" \t\r\n");
  return k != std::string::npos && head.compare(k, 5, "ITEM:") == 0;
}

bool looks_like_lammps_data(const std::string& head) {
  // The first line is a free title; an "N atoms" line follows among the header lines.
  const auto lines = split_lines(head);
  for (size_t k = 1; k < lines.size() && k < 40; ++k) {
    const auto w = words(lines[k]);
    if (w.size() == 2 && w[1] == "atoms" && w[0].find_first_not_of("0123456789") == std::string::npos) return true;
  }
  return false;
}

ParticleData lammps_data_parse(const std::string& text, const std::string& where, std::vector<std::string>& notes) {
  Parser p(where);
  const auto lines = split_lines(text);
  if (lines.empty()) throw DataError(where, "empty LAMMPS data file");
  LammpsBox lb;
  long long natoms = -1;
  bool have[3] = {false, false, false};
  size_t k = 1;
  // Header: "value(s) keyword(s)" lines up to the first section name.
  for (; k < lines.size(); ++k) {
    const auto w = words(lines[k]);
    if (w.empty()) continue;
    const std::string& last = w.back();
    if (w.size() == 2 && last == "atoms") {
      natoms = p.integer(w[0], k);
    } else if (w.size() == 4 && (w[2] == "xlo" || w[2] == "ylo" || w[2] == "zlo")) {
      const int a = w[2][0] - 'x';
      lb.lo[a] = p.real(w[0], k), lb.hi[a] = p.real(w[1], k), have[a] = true;
    } else if (w.size() == 6 && w[3] == "xy" && w[4] == "xz" && w[5] == "yz") {
      lb.xy = p.real(w[0], k), lb.xz = p.real(w[1], k), lb.yz = p.real(w[2], k);
    } else if (std::isalpha((unsigned char)w[0][0])) {
      break;  // a section: Masses, Atoms, Velocities, ...
    }         // other header lines (atom types, bonds, ...) are of no concern here
  }
  if (natoms <= 0) throw DataError(where, "LAMMPS data file without a positive 'N atoms' line");
  if (!have[0] || !have[1] || !have[2]) throw DataError(where, "LAMMPS data file without xlo xhi, ylo yhi and zlo zhi");
  const Box box = lb.box(where);
  const size_t n = (size_t)natoms;

  std::map<long long, size_t> index;  // atom id -> row, in id order
  std::vector<long long> ids;
  std::vector<std::pair<size_t, std::vector<std::string>>> atoms, velocities;  // (line, words)
  std::map<long long, double> type_mass;
  std::string style;
  while (k < lines.size()) {
    const auto w = words(lines[k]);
    if (w.empty()) {
      ++k;
      continue;
    }
    const std::string section = w[0];
    const size_t hash = lines[k].find('#');
    const auto hint_words = hash == std::string::npos ? std::vector<std::string>{} : words(lines[k].substr(hash + 1));
    const std::string hint = hint_words.empty() ? "" : hint_words[0];  // "Atoms # sphere"
    ++k;
    std::vector<std::pair<size_t, std::vector<std::string>>> rows;
    while (k < lines.size() && blank(lines[k])) ++k;
    while (k < lines.size() && !blank(lines[k])) rows.emplace_back(k, words(lines[k])), ++k;
    if (section == "Atoms") {
      style = hint;
      for (auto& [ln, r] : rows) {
        if (style.empty())
          style = r.size() == 5 || r.size() == 8 ? "atomic" : r.size() == 7 || r.size() == 10 ? "sphere" : "";
        if (style != "atomic" && style != "sphere")
          p.fail(ln, "atom_style '" + style + "' is not supported (sphere or atomic)");
        const size_t want = style == "sphere" ? 7 : 5;
        if (r.size() != want && r.size() != want + 3)
          p.fail(ln, "expected " + std::to_string(want) + " or " + std::to_string(want + 3) +
                         " columns for atom_style " + style);
        const long long id = p.integer(r[0], ln);
        if (index.count(id)) p.fail(ln, "atom id " + r[0] + " appears twice");
        index[id] = 0;
        atoms.emplace_back(ln, r);
        ids.push_back(id);
      }
    } else if (section == "Velocities") {
      for (auto& [ln, r] : rows) {
        if (r.size() != 4 && r.size() != 7) p.fail(ln, "Velocities lines need id vx vy vz [wx wy wz]");
        velocities.emplace_back(ln, r);
      }
    } else if (section == "Masses") {
      for (auto& [ln, r] : rows) {
        if (r.size() < 2) p.fail(ln, "Masses lines need type mass");
        type_mass[p.integer(r[0], ln)] = p.real(r[1], ln);
      }
    }  // other sections (Bonds, Ellipsoids, ...) carry nothing we use
  }
  if (atoms.size() != n)
    throw DataError(
        where, "the Atoms section has " + std::to_string(atoms.size()) + " lines for " + std::to_string(n) + " atoms");
  std::sort(ids.begin(), ids.end());
  for (size_t i = 0; i < n; ++i) index[ids[i]] = i;

  ParticleData data;
  data.source = where;
  data.diameter.assign(n, 1.0);
  Frame f;
  f.box = box;
  f.position.assign(n, Vec3::Zero());
  bool masses_not_one = false;
  for (const auto& [ln, r] : atoms) {
    const size_t i = index[std::atoll(r[0].c_str())];
    const size_t c = style == "sphere" ? 4 : 2;  // first coordinate column
    Vec3 x(p.coordinate(r[c], ln), p.coordinate(r[c + 1], ln), p.coordinate(r[c + 2], ln));
    if (r.size() == c + 6)
      x += box.image(Int3((int)p.integer(r[c + 3], ln), (int)p.integer(r[c + 4], ln), (int)p.integer(r[c + 5], ln)));
    f.position[i] = to_ours(box, lb, x);
    if (style == "sphere") {
      const double d = p.real(r[2], ln), density = p.real(r[3], ln);
      data.diameter[i] = d;
      if (std::abs(density * M_PI / 6 * d * d * d - 1) > 1e-9) masses_not_one = true;
    } else {
      const long long type = p.integer(r[1], ln);
      if (type_mass.count(type) && std::abs(type_mass[type] - 1) > 1e-9) masses_not_one = true;
    }
  }
  if (style == "atomic")
    notes.push_back("no diameters in " + where + " (atom_style atomic): every diameter taken as 1");
  if (masses_not_one) notes.push_back("masses other than 1 in " + where + ": shearjam's tools take every mass as 1");
  if (!velocities.empty()) {
    if (velocities.size() != n) throw DataError(where, "the Velocities section does not have one line per atom");
    f.velocity.assign(n, Vec3::Zero());
    const bool rotation = velocities[0].second.size() == 7;
    for (const char* name : {"angular_velocity_x", "angular_velocity_y", "angular_velocity_z"})
      if (rotation) f.scalars[name].assign(n, 0.0);
    for (const auto& [ln, r] : velocities) {
      auto it = index.find(std::atoll(r[0].c_str()));
      if (it == index.end()) throw DataError(where, "Velocities name atom " + r[0] + ", which is not in Atoms");
      f.velocity[it->second] = Vec3(p.real(r[1], ln), p.real(r[2], ln), p.real(r[3], ln));
      if (rotation && r.size() == 7)
        for (int a = 0; a < 3; ++a)
          f.scalars[std::string("angular_velocity_") + "xyz"[a]][it->second] = p.real(r[4 + a], ln);
    }
  }
  data.frames.push_back(std::move(f));
  precision_note(p, data, notes);
  finish(data, strain_in_title(lines[0]), where, notes);
  return data;
}

ParticleData lammps_dump_parse(const std::string& text, const std::string& where, std::vector<std::string>& notes) {
  Parser p(where);
  const auto lines = split_lines(text);
  ParticleData data;
  data.source = where;
  size_t k = 0;
  bool radius_note = false;
  while (k < lines.size()) {
    if (blank(lines[k])) {
      ++k;
      continue;
    }
    // One snapshot: TIMESTEP, [TIME], NUMBER OF ATOMS, BOX BOUNDS, ATOMS.
    Frame f;
    long long natoms = -1;
    LammpsBox lb;
    std::vector<std::string> columns;
    while (k < lines.size() && columns.empty()) {
      const std::string& line = lines[k];
      if (line.rfind("ITEM:", 0) != 0) p.fail(k, "expected an ITEM: line of a LAMMPS dump");
      const std::string item = line.substr(5);
      const auto iw = words(item);
      if (item.find("TIMESTEP") != std::string::npos) {
        f.step = p.integer(words(lines.at(k + 1)).at(0), k + 1), k += 2;
      } else if (item.find("TIME") != std::string::npos && item.find("TIMESTEP") == std::string::npos) {
        f.time = p.real(words(lines.at(k + 1)).at(0), k + 1), k += 2;
      } else if (item.find("NUMBER OF ATOMS") != std::string::npos) {
        natoms = p.integer(words(lines.at(k + 1)).at(0), k + 1), k += 2;
      } else if (item.find("BOX BOUNDS") != std::string::npos) {
        const bool triclinic = item.find("xy") != std::string::npos;
        double bound_lo[3], bound_hi[3], tilt[3] = {0, 0, 0};
        for (int a = 0; a < 3; ++a) {
          if (k + 1 + a >= lines.size()) p.fail(k, "BOX BOUNDS needs three lines");
          const auto w = words(lines[k + 1 + a]);
          if (w.size() != (triclinic ? 3u : 2u))
            p.fail(k + 1 + a, "BOX BOUNDS lines need lo hi" + std::string(triclinic ? " tilt" : ""));
          bound_lo[a] = p.real(w[0], k + 1 + a), bound_hi[a] = p.real(w[1], k + 1 + a);
          if (triclinic) tilt[a] = p.real(w[2], k + 1 + a);
        }
        lb.xy = tilt[0], lb.xz = tilt[1], lb.yz = tilt[2];
        // The bounds are those of the cell's bounding box (LAMMPS dump documentation).
        const double xmin = std::min({0.0, lb.xy, lb.xz, lb.xy + lb.xz}),
                     xmax = std::max({0.0, lb.xy, lb.xz, lb.xy + lb.xz});
        lb.lo[0] = bound_lo[0] - xmin, lb.hi[0] = bound_hi[0] - xmax;
        lb.lo[1] = bound_lo[1] - std::min(0.0, lb.yz), lb.hi[1] = bound_hi[1] - std::max(0.0, lb.yz);
        lb.lo[2] = bound_lo[2], lb.hi[2] = bound_hi[2];
        k += 4;
      } else if (iw.size() >= 1 && iw[0] == "ATOMS") {
        columns.assign(iw.begin() + 1, iw.end());
        ++k;
      } else {
        p.fail(k, "unknown dump item '" + item + "'");
      }
    }
    if (columns.empty()) p.fail(k ? k - 1 : 0, "snapshot without an ITEM: ATOMS line");
    if (natoms <= 0) p.fail(k - 1, "snapshot without a positive NUMBER OF ATOMS");
    std::map<std::string, size_t> col;
    for (size_t c = 0; c < columns.size(); ++c) col[columns[c]] = c;
    if (!col.count("id")) p.fail(k - 1, "dump without an id column");
    std::string kind;  // which coordinate columns
    for (const char* s : {"x", "xu", "xs", "xsu"}) {
      const std::string x = s, y = "y" + x.substr(1), z = "z" + x.substr(1);
      if (col.count(x) && col.count(y) && col.count(z)) {
        kind = x;
        break;
      }
    }
    if (kind.empty()) p.fail(k - 1, "dump needs coordinates: x y z, xu yu zu, xs ys zs or xsu ysu zsu");
    const bool scaled = kind == "xs" || kind == "xsu";
    const bool images = col.count("ix") && col.count("iy") && col.count("iz") && (kind == "x" || kind == "xs");
    const bool vel = col.count("vx") && col.count("vy") && col.count("vz");
    const bool has_radius = col.count("radius"), has_diameter = col.count("diameter");
    const Box box = lb.box(where);
    const size_t n = (size_t)natoms;
    if (k + n > lines.size()) p.fail(lines.size() - 1, "snapshot at step " + std::to_string(f.step) + " is truncated");
    std::vector<std::pair<long long, size_t>> order;  // (id, line)
    for (size_t i = 0; i < n; ++i) {
      const auto w = words(lines[k + i]);
      if (w.size() != columns.size()) p.fail(k + i, "expected " + std::to_string(columns.size()) + " columns");
      order.emplace_back(p.integer(w[col["id"]], k + i), k + i);
    }
    std::sort(order.begin(), order.end());
    for (size_t i = 1; i < n; ++i)
      if (order[i].first == order[i - 1].first)
        p.fail(order[i].second, "atom id " + std::to_string(order[i].first) + " appears twice");
    std::vector<double> diameter(n, 1.0);
    f.box = box;
    f.position.resize(n);
    if (vel) f.velocity.resize(n);
    for (size_t i = 0; i < n; ++i) {
      const size_t ln = order[i].second;
      const auto w = words(lines[ln]);
      auto at = [&](const std::string& name) { return p.real(w[col[name]], ln); };
      const std::string sfx = kind.substr(1);
      // Scaled coordinates are fractions of the box: their resolution in lengths is times its edges.
      auto coord = [&](const std::string& name, double edge) {
        return p.coordinate(w[col[name]], ln, scaled ? edge : 1);
      };
      Vec3 x(coord(kind, box.lx()), coord("y" + sfx, box.ly()), coord("z" + sfx, box.lz()));
      if (scaled) x = box.cartesian(x) + Vec3(lb.lo[0], lb.lo[1], lb.lo[2]);
      if (images) x += box.image(Int3((int)at("ix"), (int)at("iy"), (int)at("iz")));
      f.position[i] = to_ours(box, lb, x);
      if (vel) f.velocity[i] = Vec3(at("vx"), at("vy"), at("vz"));
      if (has_diameter)
        diameter[i] = at("diameter");
      else if (has_radius)
        diameter[i] = 2 * at("radius");
    }
    if (!has_radius && !has_diameter) radius_note = true;
    if (data.frames.empty()) {
      data.diameter = diameter;
    } else {
      if (f.position.size() != data.size())
        p.fail(k, "snapshot at step " + std::to_string(f.step) + " has " + std::to_string(n) + " atoms, the first " +
                      std::to_string(data.size()));
      if (diameter != data.diameter)
        p.fail(k, "snapshot at step " + std::to_string(f.step) +
                      " has other diameters than the first (one set of diameters per file)");
    }
    data.frames.push_back(std::move(f));
    k += n;
  }
  if (data.frames.empty()) throw DataError(where, "LAMMPS dump without snapshots");
  if (radius_note) notes.push_back("no radius or diameter column in " + where + ": every diameter taken as 1");
  precision_note(p, data, notes);
  finish(data, std::nan(""), where, notes);
  return data;
}

std::string lammps_data_text(const ParticleData& data) {
  validate(data, data.source);
  const Frame& f = data.last();
  const Box& b = f.box;
  const size_t n = data.size();
  char buf[512];
  auto num = [&](double v) {
    std::snprintf(buf, sizeof buf, "%.17g", v);
    return std::string(buf);
  };
  std::string out = "LAMMPS data file from shearjam " + std::string(version_number()) +
                    ", atom_style sphere, step = " + std::to_string(f.step) +
                    ", shear_strain = " + num(b.shear_strain()) + "\n\n";
  out += std::to_string(n) + " atoms\n1 atom types\n\n";
  out += "0 " + num(b.lx()) + " xlo xhi\n0 " + num(b.ly()) + " ylo yhi\n0 " + num(b.lz()) + " zlo zhi\n";
  if (!b.is_orthorhombic()) out += num(b.xy()) + " " + num(b.xz()) + " " + num(b.yz()) + " xy xz yz\n";
  // sphere: id type diameter density x y z. density = 6 m / (pi d^3) with m = 1.
  out += "\nAtoms # sphere\n\n";
  for (size_t i = 0; i < n; ++i) {
    const double d = data.diameter[i];
    const Vec3 x = b.wrap_if_outside(f.position[i]);
    out += std::to_string(i + 1) + " 1 " + num(d) + " " + num(6 / (M_PI * d * d * d)) + " " + num(x[0]) + " " +
           num(x[1]) + " " + num(x[2]) + "\n";
  }
  if (!f.velocity.empty()) {
    const auto wx = f.scalars.find("angular_velocity_x"), wy = f.scalars.find("angular_velocity_y"),
               wz = f.scalars.find("angular_velocity_z");
    const bool rot = wx != f.scalars.end() && wy != f.scalars.end() && wz != f.scalars.end();
    out += "\nVelocities\n\n";
    for (size_t i = 0; i < n; ++i) {
      out += std::to_string(i + 1) + " " + num(f.velocity[i][0]) + " " + num(f.velocity[i][1]) + " " +
             num(f.velocity[i][2]);
      // atom_style sphere reads six columns: the angular velocity (zero when there is none).
      for (const auto* w : {&wx, &wy, &wz}) out += " " + num(rot ? (*w)->second[i] : 0.0);
      out += "\n";
    }
  }
  return out;
}

}  // namespace sj
