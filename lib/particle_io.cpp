#include "particle_io.hpp"

#include "errors.hpp"
#include "extxyz.hpp"
#include "h5md.hpp"
#include "lammps_io.hpp"
#include "stats.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <sys/stat.h>
#include <sstream>
#include <unistd.h>

namespace sj {

std::string display_name(const std::string& path, bool output) {
  if (path == "-" || path.empty()) return output ? "<stdout>" : "<stdin>";
  return path;
}

std::vector<unsigned char> read_all(const std::string& path) {
  const std::string name = display_name(path);
  int fd = 0;
  if (path == "-" || path.empty()) {
    if (isatty(0)) throw UsageError("no input given and stdin is a terminal (give a file, or pipe one in)");
  } else {
    fd = ::open(path.c_str(), O_RDONLY);
    if (fd < 0) throw NoInputError(name, std::strerror(errno));
  }
  std::vector<unsigned char> buf;
  unsigned char chunk[1 << 16];
  for (;;) {
    const ssize_t got = ::read(fd, chunk, sizeof chunk);
    if (got < 0) {
      if (errno == EINTR) continue;
      const int e = errno;
      if (fd) ::close(fd);
      throw NoInputError(name, std::strerror(e));
    }
    if (got == 0) break;
    buf.insert(buf.end(), chunk, chunk + got);
  }
  if (fd) ::close(fd);
  if (buf.empty()) throw DataError(name, "empty input");
  return buf;
}

ParticleData read_particles(const std::string& path) {
  std::vector<std::string> notes_;
  const std::string name = display_name(path);
  const std::vector<unsigned char> bytes = read_all(path);
  static const unsigned char hdf5_signature[8] = {0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n'};
  if (bytes.size() >= 8 && std::memcmp(bytes.data(), hdf5_signature, 8) == 0) return h5md_parse(bytes, name);
  const std::string head(bytes.begin(), bytes.begin() + (long)std::min<size_t>(bytes.size(), 4096));
  auto text = [&] { return std::string(bytes.begin(), bytes.end()); };
  if (looks_like_lammps_dump(head)) {
    ParticleData d = lammps_dump_parse(text(), name, notes_);
    d.notes.swap(notes_);
    return d;
  }
  size_t k = 0;
  while (k < bytes.size() && (bytes[k] == ' ' || bytes[k] == '\t' || bytes[k] == '\n' || bytes[k] == '\r')) ++k;
  // Extended XYZ: the first line is the particle count alone.
  size_t e = k;
  while (e < bytes.size() && std::isdigit(bytes[e])) ++e;
  while (e < bytes.size() && (bytes[e] == ' ' || bytes[e] == '\t' || bytes[e] == '\r')) ++e;
  const bool count_line = e > k && (e == bytes.size() || bytes[e] == '\n');
  if (!count_line && looks_like_lammps_data(head)) {
    ParticleData d = lammps_data_parse(text(), name, notes_);
    d.notes.swap(notes_);
    return d;
  }
  if (k < bytes.size() && (std::isdigit(bytes[k]) || bytes[k] == '-' || bytes[k] == '+'))
    return extxyz_parse(text(), name);
  if (bytes.size() < 8 && bytes[0] == 0x89) throw DataError(name, "truncated HDF5 file");
  throw DataError(name, "not an HDF5 (H5MD), extended XYZ or LAMMPS data/dump file");
}

Format output_format(const std::string& path, const std::string& requested) {
  if (requested == "h5md" || requested == "h5") return Format::h5md;
  if (requested == "xyz" || requested == "extxyz") return Format::extxyz;
  if (requested == "lammps-data" || requested == "lammps") return Format::lammps_data;
  if (requested != "auto")
    throw UsageError("--format must be h5md, xyz, lammps-data or auto, not '" + requested + "'");
  auto ends = [&](const char* s) {
    const size_t n = std::strlen(s);
    return path.size() >= n && path.compare(path.size() - n, n, s) == 0;
  };
  if (ends(".data") || ends(".lmp")) return Format::lammps_data;
  return ends(".xyz") || ends(".extxyz") ? Format::extxyz : Format::h5md;
}

void write_particles(const std::string& path, const ParticleData& data, Format format) {
  if (format == Format::h5md) {
    const auto image = h5md_image(data);
    write_output(path, image.data(), image.size(), true);
  } else {
    const std::string text = format == Format::extxyz ? extxyz_text(data) : lammps_data_text(data);
    write_output(path, text.data(), text.size(), false);
  }
}

namespace {
void write_fully(int fd, const void* bytes, size_t size, const std::string& name) {
  const char* p = static_cast<const char*>(bytes);
  while (size > 0) {
    const ssize_t put = ::write(fd, p, size);
    if (put < 0) {
      if (errno == EINTR) continue;
      throw OutputError(name, std::string("write failed: ") + std::strerror(errno));
    }
    p += put;
    size -= (size_t)put;
  }
}
}  // namespace

std::string observables_csv(const ParticleData& data, const std::vector<std::string>& columns,
                            const std::string& time_name, const std::string& comment) {
  std::ostringstream csv;
  csv << "# " << comment << "\nstep," << time_name;
  for (const auto& c : columns) csv << "," << c;
  csv << "\n";
  const Series& first = data.observables.at(columns.at(0));
  for (size_t k = 0; k < first.size(); ++k) {
    csv << first.step[k] << "," << num(first.time[k]);
    for (const auto& c : columns) csv << "," << num(data.observables.at(c).value[k]);
    csv << "\n";
  }
  return csv.str();
}

void write_particles_with_text(const std::string& path, const ParticleData& data, Format format,
                               const std::string& text_path, const std::string& text) {
  write_output(text_path, text.data(), text.size(), false);
  try {
    write_particles(path, data, format);
  } catch (...) {
    if (text_path != "-" && !text_path.empty()) ::unlink(text_path.c_str());
    throw;
  }
}

void write_output(const std::string& path, const void* bytes, size_t size, bool binary) {
  if (path == "-" || path.empty()) {
    if (binary && isatty(1))
      throw UsageError("refusing to write binary HDF5 to a terminal (use -o FILE, a pipe, or --format xyz)");
    std::fflush(stdout);
    write_fully(1, bytes, size, "<stdout>");
    return;
  }
  std::string tmpl = path + ".tmp.XXXXXX";
  const int fd = mkstemp(tmpl.data());
  if (fd < 0) throw CantCreateError(path, std::strerror(errno));
  try {
    write_fully(fd, bytes, size, path);
    if (::close(fd) != 0) throw OutputError(path, std::string("close failed: ") + std::strerror(errno));
  } catch (...) {
    ::close(fd);
    ::unlink(tmpl.c_str());
    throw;
  }
  ::chmod(tmpl.c_str(), 0644);
  if (std::rename(tmpl.c_str(), path.c_str()) != 0) {
    const int e = errno;
    ::unlink(tmpl.c_str());
    throw CantCreateError(path, std::strerror(e));
  }
}

}  // namespace sj
