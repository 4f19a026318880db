// LAMMPS files in and out, so that states move between shearjam and LAMMPS both ways.
//
// Read: data files (read_data / write_data format) with atom_style sphere
//   (id type diameter density x y z [ix iy iz]) or atomic (id type x y z [ix iy iz]), with
//   an orthogonal or triclinic box ("xy xz yz" line), and Velocities; dump files
//   (`dump custom`) with columns id, one of x y z / xu yu zu / xs ys zs / xsu ysu zsu, and
//   radius or diameter (optional vx vy vz, ix iy iz), any number of frames.
// Write: a data file with atom_style sphere (diameters and densities such that every mass
//   is 1, shearjam's mass) and velocities, from one frame; `read_data` in lmp takes it.
//
// The box convention is LAMMPS's own (and ours): rows a = (lx,0,0), b = (xy,ly,0),
// c = (xz,yz,lz), tilts as lengths. LAMMPS boxes start at (xlo,ylo,zlo), ours at the origin:
// positions are shifted by the origin and wrapped into the box on reading (image flags and
// unwrapped coordinates give the same wrapped position). A dump's BOX BOUNDS are the
// bounding box of the triclinic cell; the cell is recovered from them and the tilts.
// LAMMPS keeps only the reduced tilt: the shear strain is xz/lz unless the file's title
// line says `shear_strain = G` (our data files do), which is then attached.
//
// Notes for the caller (e.g. no diameters in the file: d = 1 taken) are returned in
// `notes`; sj-convert prints them as warnings.
#pragma once
#include <string>
#include <vector>

#include "particles.hpp"

namespace sj {

// First bytes: a dump starts with "ITEM:"; a data file has an "N atoms" line in its header.
bool looks_like_lammps_dump(const std::string& head);
bool looks_like_lammps_data(const std::string& head);

ParticleData lammps_data_parse(const std::string& text, const std::string& where, std::vector<std::string>& notes);
ParticleData lammps_dump_parse(const std::string& text, const std::string& where, std::vector<std::string>& notes);

// The frame `frame` of `data` (the last by default) as a data file, atom_style sphere.
std::string lammps_data_text(const ParticleData& data);

}  // namespace sj
