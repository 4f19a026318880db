// H5MD 1.1 particle files, built and parsed entirely in memory (HDF5 file images), so
// that the same code serves files, stdin and stdout.
//
// Layout written (h5py, MDAnalysis and h5dump open it):
//   /h5md                      version = [1, 1]; creator (name, version); author (name)
//   /particles/all/box         dimension = 3, boundary = periodic x3
//   /particles/all/box/edges   step, time, value[T,3,3]  rows are box vectors
//   /particles/all/box/shear_strain  step, time, value[T]  exact xz strain (tilt is reduced)
//   /particles/all/position    step, time, value[T,N,3]  float64
//   /particles/all/velocity    (optional) same shape
//   /particles/all/<scalar>    (optional) value[T,N], e.g. contacts, free_volume
//   /particles/all/diameter    [N], time independent
//   /connectivity/contacts     [M,2] int32 pairs of the last frame (optional)
//   /connectivity/contact_data/<name>  [M] per-contact values (optional)
//   /observables/<name>        step, time, value[S] or value[S,width]
//   /parameters/provenance     JSON text: one record per tool, oldest first
//
// No timestamps are stored (object time tracking is off), so equal data gives equal bytes.
#pragma once
#include "particles.hpp"

#include <string>
#include <vector>

namespace sj {

std::vector<unsigned char> h5md_image(const ParticleData& data);
// `where` names the source in error messages.
ParticleData h5md_parse(const std::vector<unsigned char>& bytes, const std::string& where);

}  // namespace sj
