// H5MD 1.1 particle files, built and parsed entirely in memory (HDF5 file images), so
// that the same code serves files, stdin and stdout.
//
// Layout written (H5MD 1.1; h5py, MDAnalysis 2.4 with convert_units=False, h5dump open it):
//   /h5md                      version = [1, 1]; creator (name, version); author (name [, email]):
//                              $SHEARJAM_AUTHOR, else git's user.name, else $USER
//   /particles/trajectory      the one particle group (MDAnalysis's name; 0.2.0 wrote /particles/all
//                              and linked it as trajectory: read as before)
//   .../position               step, time, value[T,N,3]  float64; step/time are the frames' clock
//   .../velocity               (optional) value[T,N,3]
//   .../angular_velocity       (optional) value[T,N,3]  (dem-friction)
//   .../<scalar>               (optional) value[T,N], e.g. contacts, free_volume
//   .../box                    dimension = 3, boundary = periodic x3
//   .../box/edges              value[T,3,3], rows are box vectors; step, time: hard links to position's
//   .../box/shear_strain       value[T]  exact xz strain (the tilt is reduced)
//   .../diameter               [N], time independent
//   /connectivity/contacts     [M,2] int32 pairs of the last frame; particles_group = object reference
//   /connectivity/contact_data/<name>  [M] per-contact values (optional)
//   /observables/<name>        value[T(,width)]: one row per frame (step, time linked to position's):
//                              shear_strain, and every series recorded at all the frames' steps
//   /series/<name>             step, time, value[S(,width)]: the series at full resolution
//   /parameters/provenance     JSON text: one record per tool, oldest first
// The step, time and value datasets of every time-dependent element have no maximum frame count
// (maxshape None in h5py), so other writers may append frames. The H5MD attributes (creator,
// author, boundary) are fixed-length ASCII strings. Every array is chunked with the Fletcher32
// checksum (a corrupt dataset is refused: DataError, exit 65); the file format is HDF5 1.10's,
// whose metadata carries checksums too.
// Units: the data are in reduced units (sigma, epsilon, tau), which H5MD's unit system has no
// symbols for, so no dataset carries H5MD's `unit` attribute (0.2.0 wrote sigma as "Angstrom" and
// tau as "ps", which was false); every dataset with a unit carries `reduced_unit` (a str), and
// `time` says in `quantity` what it holds (aqs-shear: the shear strain, a pure number). Files
// written before 0.2 (series in /observables, three angular_velocity_[xyz] scalars, no
// checksums) are still read.
//
// No timestamps are stored (object time tracking is off), so equal data gives equal bytes.
#pragma once
#include <string>
#include <vector>

#include "particles.hpp"

namespace sj {

std::vector<unsigned char> h5md_image(const ParticleData& data);
// `where` names the source in error messages.
ParticleData h5md_parse(const std::vector<unsigned char>& bytes, const std::string& where);

}  // namespace sj
