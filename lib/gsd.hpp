// HOOMD-blue's GSD trajectories, written and read in memory by our own code (Debian has no C
// library for GSD; python3-gsd's file layer is a compiled Python module), so that HOOMD-blue,
// OVITO and freud see our states and HOOMD runs come back in.
//
// File layer 2.0 (what GSD 2.x writes and reads; the layout is GSD's file-layer specification):
// a 256-byte header (magic 0x65DF65DF65DF65DF, the index and name list locations and sizes, the
// schema "hoomd" 1.4, the application), the data chunks, then the index (32-byte entries: frame,
// N, location, M, name id, type; sorted by frame, then name id) and the name list (names ended
// by a 0 byte, in 64-byte blocks). Numbers are little-endian, as every GSD file in practice.
//
// Written per frame (the `hoomd` schema 1.4; chunks in frame 0 only hold for every frame, as
// the schema says for a chunk a frame does not have):
//   configuration/step        uint64   the frame's step
//   configuration/box         float32  [Lx, Ly, Lz, xy, xz, yz], HOOMD's tilt factors
//                                      (xy = b_x/Ly, xz = c_x/Lz, yz = c_y/Lz; ours are lengths)
//   particles/position        float32  Nx3 in HOOMD's box, centred at the origin (every
//                                      fractional coordinate in [-1/2, 1/2), as HOOMD requires)
//   particles/velocity        float32  Nx3 (when the state has velocities)
//   particles/image           int32    Nx3 the box vectors taken off unwrapped positions (only
//                                      when some position is outside the box)
//   log/shearjam/shear_strain float64  the exact shear strain (the tilt keeps it mod box flips)
//   log/shearjam/time         float64  the frame's time
//   log/shearjam/box          float64  [lx, ly, lz, xy, xz, yz], ours: tilts as lengths
// and in frame 0: configuration/dimensions (3), particles/N, particles/types ["A"],
// particles/typeid (0), particles/diameter (float32), log/shearjam/diameter (float64) and
// log/shearjam/provenance (uint8: the provenance chain as JSON text). "log/..." chunks are
// where HOOMD keeps user data: gsd.hoomd reads them into Frame.log and writes them back.
// Not written: contacts, per-particle values, series (H5MD keeps them), angular velocities
// (HOOMD's particles/angmom is an angular momentum quaternion in the body frame, not them).
//
// GSD positions are float32 (HOOMD's schema): ~6e-8 of the box, not our 17 digits. The exact
// box, strain, time and diameters come back from the log chunks; positions do not.
//
// Read: GSD file layers 1.x and 2.x, schema hoomd 1.x, every frame; a chunk a frame lacks is
// frame 0's, else the schema's default (diameter 1, with a note). Positions are moved into our
// box (origin at a corner) and wrapped into it (image flags are not applied, as for LAMMPS
// files). The log/shearjam chunks are used only when they agree with the HOOMD chunks to
// float32 rounding (a script that changed the box but carried the log chunks over gets the
// box it wrote, and a note); else the strain is xz/lz. One set of particles per file: every
// frame has the same N and diameters. Refused (DataError naming the file): a truncated or
// corrupt file (header, index or name list beyond the end of the file, a chunk beyond the end,
// an invalid index entry), another schema, a 2D state, N differing between chunks or frames,
// NaN or infinite positions. GSD has no checksums: a flipped bit inside a number is not seen.
#pragma once
#include <string>
#include <vector>

#include "particles.hpp"

namespace sj {

// The first 8 bytes are GSD's magic number.
bool looks_like_gsd(const std::vector<unsigned char>& bytes);
// A file shorter than a GSD header whose bytes begin the magic number (a truncated GSD file).
bool begins_like_gsd(const std::vector<unsigned char>& bytes);

std::vector<unsigned char> gsd_image(const ParticleData& data);
// `where` names the source in messages; what the caller should hear (float32 positions, no
// diameters) goes to `notes`.
ParticleData gsd_parse(const std::vector<unsigned char>& bytes, const std::string& where,
                       std::vector<std::string>& notes);

}  // namespace sj
