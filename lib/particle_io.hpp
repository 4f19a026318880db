// Reading and writing particle files by path, where "-" is stdin / stdout.
//
// The input format is recognised by its first bytes (the HDF5 signature, GSD's magic number,
// a particle count line for extended XYZ, "ITEM:" for a LAMMPS dump, an "N atoms" header line
// for a LAMMPS data file), never by its name, so pipes work. Output goes through file_io's
// atomic writes (a temporary file beside the target, renamed on success): a failed run leaves
// no partial file.
#pragma once
#include <string>
#include <vector>

#include "file_format.hpp"
#include "file_io.hpp"
#include "particles.hpp"

namespace sj {

ParticleData read_particles(const std::string& path);

// Why the state in `data` is unfinished ("" when it is not): its last provenance record says
// its run is not complete (result.state.complete false: an aqs-shear checkpoint, interrupted
// or unconverged), with what stopped it and how far it got.
std::string incomplete_state(const ParticleData& data);

// Format from an explicit request ("h5md", "xyz", "lammps-data", or "auto": by extension
// (.xyz/.extxyz, .data/.lmp), else h5md). GSD ("gsd", .gsd) only when `allow_gsd`: it keeps
// positions in float32, so only sj-convert, asked for it, writes it; other tools refuse a .gsd
// name instead of writing HDF5 into it.
Format output_format(const std::string& path, const std::string& requested, bool allow_gsd = false);
// `format` must be a particle format (is_particle_format; InternalError otherwise).
void write_particles(const std::string& path, const ParticleData& data, Format format);

// The observables `columns` as CSV rows (step, time_name, columns...; the steps and times of the
// first column), under a "# comment" line: the --series output of the time-stepping tools.
std::string observables_csv(const ParticleData& data, const std::vector<std::string>& columns,
                            const std::string& time_name, const std::string& comment);

// The particle file as one part of a write_outputs commit.
OutputPart particles_part(const std::string& path, const ParticleData& data, Format format);

// A particle file and a side text file (a CSV series) as one unit (write_outputs): the text
// first when both go to stdout.
void write_particles_with_text(const std::string& path, const ParticleData& data, Format format,
                               const std::string& text_path, const std::string& text);

}  // namespace sj
