// Extended XYZ, read and written, so that OVITO and ASE (which cannot read H5MD) see our
// configurations, and configurations from ASE, OVITO or a converted LAMMPS dump enter
// the pipeline. Written per frame:
//   N
//   Lattice="ax ay az bx by bz cx cy cz" Properties=species:S:1:pos:R:3:radius:R:1[...]
//     pbc="T T T" shear_strain=... step=... time=...
//   X x y z r ...
// Species is "X" (ASE accepts only chemical symbols; X is its dummy atom). Numbers use
// 17 significant digits, so a round trip through text is exact.
#pragma once
#include <string>

#include "particles.hpp"

namespace sj {

std::string extxyz_text(const ParticleData& data);
ParticleData extxyz_parse(const std::string& text, const std::string& where);

}  // namespace sj
