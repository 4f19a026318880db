#include "particle_io.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <sstream>

#include "errors.hpp"
#include "extxyz.hpp"
#include "gsd.hpp"
#include "h5md.hpp"
#include "lammps_io.hpp"
#include "stats.hpp"

namespace sj {

ParticleData read_particles(const std::string& path) {
  std::vector<std::string> notes_;
  const std::string name = display_name(path);
  const std::vector<unsigned char> bytes = read_all(path);
  static const unsigned char hdf5_signature[8] = {0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n'};
  if (bytes.size() >= 8 && std::memcmp(bytes.data(), hdf5_signature, 8) == 0) return h5md_parse(bytes, name);
  if (looks_like_gsd(bytes) || begins_like_gsd(bytes)) {
    ParticleData d = gsd_parse(bytes, name, notes_);
    d.notes.swap(notes_);
    return d;
  }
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
  // Told by content alone; a .gsd name only explains the refusal (a damaged magic number).
  const bool gsd_name = name.size() > 4 && name.compare(name.size() - 4, 4, ".gsd") == 0;
  throw DataError(name, std::string("not an HDF5 (H5MD), GSD, extended XYZ or LAMMPS data/dump file") +
                            (gsd_name ? " (named .gsd, but without GSD's magic number 0x65DF65DF65DF65DF)" : ""));
}

std::string incomplete_state(const ParticleData& data) {
  if (!data.provenance.is_array() || data.provenance.empty()) return "";
  const json& last = data.provenance.back();
  if (!last.is_object() || !last.contains("result") || !last["result"].is_object()) return "";
  const json& result = last["result"];
  if (!result.contains("state") || !result["state"].is_object()) return "";
  const json& state = result["state"];
  if (!state.contains("complete") || (state["complete"].is_boolean() && state["complete"].get<bool>())) return "";
  const std::string tool = last.contains("tool") && last["tool"].is_string() ? last["tool"].get<std::string>() : "run";
  std::vector<std::string> details;
  if (state.contains("stopped") && state["stopped"].is_string())
    details.push_back("stopped: " + state["stopped"].get<std::string>());
  if (state.contains("steps_done") && state.contains("steps_total") && state["steps_done"].is_number_integer() &&
      state["steps_total"].is_number_integer())
    details.push_back("step " + std::to_string(state["steps_done"].get<long long>()) + " of " +
                      std::to_string(state["steps_total"].get<long long>()));
  std::string why = "an unfinished " + tool + " state (marked incomplete";
  for (const std::string& d : details) why += "; " + d;
  return why + ")";
}

Format output_format(const std::string& path, const std::string& requested, bool allow_gsd) {
  return allow_gsd
             ? choose_output_format(requested, path, {Format::h5md, Format::extxyz, Format::lammps_data, Format::gsd},
                                    Format::h5md)
             : choose_output_format(requested, path, {Format::h5md, Format::extxyz, Format::lammps_data}, Format::h5md);
}

void write_particles(const std::string& path, const ParticleData& data, Format format) {
  if (!is_particle_format(format))
    throw InternalError(std::string("particles cannot be written as ") + format_name(format));
  if (format == Format::h5md || format == Format::gsd) {
    const auto image = format == Format::h5md ? h5md_image(data) : gsd_image(data);
    write_output(path, image.data(), image.size(), format == Format::h5md ? "HDF5" : "GSD");
  } else {
    const std::string text = format == Format::extxyz ? extxyz_text(data) : lammps_data_text(data);
    write_output(path, text.data(), text.size(), "");
  }
}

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

OutputPart particles_part(const std::string& path, const ParticleData& data, Format format) {
  if (!is_particle_format(format))
    throw InternalError(std::string("particles cannot be written as ") + format_name(format));
  if (format == Format::h5md || format == Format::gsd) {
    const auto image = format == Format::h5md ? h5md_image(data) : gsd_image(data);
    return OutputPart{path, std::string(image.begin(), image.end()), format == Format::h5md ? "HDF5" : "GSD"};
  }
  return OutputPart{path, format == Format::extxyz ? extxyz_text(data) : lammps_data_text(data), ""};
}

void write_particles_with_text(const std::string& path, const ParticleData& data, Format format,
                               const std::string& text_path, const std::string& text) {
  write_outputs({OutputPart{text_path, text, ""}, particles_part(path, data, format)});
}

}  // namespace sj
