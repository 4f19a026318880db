// Every kind of file a tool writes, and the one rule that picks it from --format and the
// output path. Particle files: H5MD, extended XYZ, LAMMPS data, GSD (particle_io); tables:
// CSV and a tool's JSON document (table).
#pragma once
#include <initializer_list>
#include <string>

namespace sj {

enum class Format { h5md, extxyz, lammps_data, gsd, csv, json_doc };  // json_doc: a tool's JSON document

// `requested` is a format name (h5md or h5, xyz or extxyz, lammps-data or lammps, gsd, csv,
// json) or "auto"; auto goes by the extension of `path` (.h5 .h5md, .xyz .extxyz, .data .lmp,
// .gsd, .csv, .json) when that format is one of `allowed`, else `fallback`. A name not in
// `allowed`, or an extension that names a format not in `allowed`, is a UsageError naming
// --format and the allowed names.
Format choose_output_format(const std::string& requested, const std::string& path,
                            std::initializer_list<Format> allowed, Format fallback);
// The name --format takes ("h5md", "xyz", "lammps-data", "gsd", "csv", "json").
const char* format_name(Format f);
inline bool is_particle_format(Format f) {
  return f == Format::h5md || f == Format::extxyz || f == Format::lammps_data || f == Format::gsd;
}

}  // namespace sj
