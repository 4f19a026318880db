#include "file_format.hpp"

#include <algorithm>

#include "errors.hpp"

namespace sj {

namespace {
bool ends_with(const std::string& s, const char* tail) {
  const std::string t(tail);
  return s.size() >= t.size() && s.compare(s.size() - t.size(), t.size(), t) == 0;
}
}  // namespace

const char* format_name(Format f) {
  switch (f) {
    case Format::h5md:
      return "h5md";
    case Format::extxyz:
      return "xyz";
    case Format::lammps_data:
      return "lammps-data";
    case Format::gsd:
      return "gsd";
    case Format::csv:
      return "csv";
    case Format::json_doc:
      return "json";
  }
  return "?";
}

Format choose_output_format(const std::string& requested, const std::string& path,
                            std::initializer_list<Format> allowed, Format fallback) {
  const auto ok = [&](Format f) { return std::find(allowed.begin(), allowed.end(), f) != allowed.end(); };
  if (requested == "auto") {
    Format by_name = fallback;
    if (ends_with(path, ".h5") || ends_with(path, ".h5md"))
      by_name = Format::h5md;
    else if (ends_with(path, ".xyz") || ends_with(path, ".extxyz"))
      by_name = Format::extxyz;
    else if (ends_with(path, ".data") || ends_with(path, ".lmp"))
      by_name = Format::lammps_data;
    else if (ends_with(path, ".gsd"))
      by_name = Format::gsd;
    else if (ends_with(path, ".json"))
      by_name = Format::json_doc;
    else if (ends_with(path, ".csv"))
      by_name = Format::csv;
    // A name that says one format while the tool writes another (gofr -o g.h5 wrote CSV into
    // it; a particle file named .csv got HDF5) is refused: --format says so when meant.
    const bool recognised = ends_with(path, ".h5") || ends_with(path, ".h5md") || ends_with(path, ".xyz") ||
                            ends_with(path, ".extxyz") || ends_with(path, ".data") || ends_with(path, ".lmp") ||
                            ends_with(path, ".gsd") || ends_with(path, ".json") || ends_with(path, ".csv");
    if (recognised && !ok(by_name)) {
      std::string names;
      for (Format f : allowed) names += std::string(names.empty() ? "" : ", ") + format_name(f);
      throw UsageError("-o " + path + " names a " + format_name(by_name) + " file, but this output is " + names +
                       ": give the file that extension, or --format to write it anyway");
    }
    return ok(by_name) ? by_name : fallback;
  }
  for (Format f : allowed) {
    const std::string name = format_name(f);
    if (requested == name || (f == Format::h5md && requested == "h5") ||
        (f == Format::extxyz && requested == "extxyz") || (f == Format::lammps_data && requested == "lammps"))
      return f;
  }
  std::string names;
  for (Format f : allowed) names += std::string(format_name(f)) + ", ";
  throw UsageError("--format must be " + names + "or auto, not '" + requested + "'");
}

}  // namespace sj
