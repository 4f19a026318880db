// sj-convert: particle files between H5MD, extended XYZ (for OVITO and ASE), LAMMPS data
// files and HOOMD-blue's GSD, and a quick look at what a file holds. Every tool reads H5MD,
// extended XYZ, LAMMPS data and dump files and GSD; this one writes H5MD, extended XYZ, LAMMPS
// data (atom_style sphere) and GSD (float32 positions: the one lossy format, so only here).
#include <iostream>
#include <set>

#include "cli.hpp"
#include "particle_io.hpp"

using namespace sj;

namespace {

// Keep rows 0, every, 2 every, ..., each row recorded at a frame's step (so /observables still
// has a row per frame) and the last row; returns the rows kept.
size_t thin_series(Series& s, long long every, const std::set<int64_t>& frame_steps) {
  Series out;
  out.width = s.width;
  const size_t w = (size_t)s.width;
  for (size_t k = 0; k < s.size(); ++k) {
    if (k % (size_t)every != 0 && k + 1 != s.size() && !frame_steps.count(s.step[k])) continue;
    out.step.push_back(s.step[k]), out.time.push_back(s.time[k]);
    out.value.insert(out.value.end(), s.value.begin() + (long)(k * w), s.value.begin() + (long)((k + 1) * w));
  }
  s = std::move(out);
  return s.size();
}

}  // namespace

int main(int argc, char** argv) {
  Cli cli("sj-convert", "[options] [IN] [-o OUT]",
          "Read a particle file (H5MD, extended XYZ, LAMMPS data file with atom_style sphere or atomic,\n"
          "LAMMPS `dump custom` with id, x y z / xu yu zu / xs ys zs and radius or diameter, or a\n"
          "HOOMD-blue GSD trajectory; recognised by its first bytes; '-' or nothing for stdin) and write it\n"
          "as extended XYZ (default), H5MD, a LAMMPS data file (--format lammps-data, or OUT ending in\n"
          ".data: atom_style sphere, masses 1, one frame, the last unless --frame) or GSD (--format gsd, or\n"
          "OUT ending in .gsd: every frame, HOOMD's schema). GSD stores positions and velocities in float32\n"
          "(~1e-7 of the box, a warning says so): the box, strain, time, diameters and provenance are kept\n"
          "exactly in log/shearjam/ chunks, contacts and per-particle values are left out; use H5MD for\n"
          "exact states. A file without diameters gets d = 1, with a warning. Provenance is kept (H5MD,\n"
          "GSD) and this conversion appended. --info prints N, packing fraction, box, strain, whether the\n"
          "state is complete, and provenance instead (an unfinished state is described, with a warning;\n"
          "converting one needs --allow-incomplete). Formats: h5md, xyz, lammps-data, gsd.");
  cli.positional("IN", "input particle file, '-' for stdin")
      .input_options()
      .option("output", "PATH", "-", "output file; '-' or absent means stdout", 'o')
      .option("format", "FMT", "auto",
              "output format: h5md, xyz (extended XYZ), lammps-data (atom_style sphere), gsd (HOOMD-blue; "
              "float32 positions), or auto (by extension: .xyz, .data/.lmp, .gsd, else h5md; xyz on stdout)")
      .option("frame", "K", "all", "write only frame K (0-based; negative counts from the end)")
      .flag("no-series",
            "leave out the observables' time series (the frames, contacts and provenance alone: a state to "
            "archive or to start from; an AQS run's per-step series is most of its file)")
      .option("series-every", "K", "1",
              "keep every K-th row of each time series (and every row at a frame's step, and the last): a "
              "thinned record for plots beside exact frames; 1 keeps them all")
      .flag("info", "print a JSON description of the file on stdout instead of converting")
      .example("gen-hs -n 500 --phi 0.45 | sj-convert > fluid.xyz")
      .example("sj-convert fluid.xyz -o fluid.h5md")
      .example("sj-convert --info sheared.h5md")
      .example("sj-convert steady.h5md --format lammps-data -o steady.data   # then read_data in LAMMPS")
      .example("sj-convert dump.lammpstrj -o from-lammps.h5md")
      .example("sj-convert --frame -1 --no-series sheared.h5md -o final.h5md   # the last state alone")
      .example("sj-convert sheared.h5md -o sheared.gsd   # HOOMD-blue, OVITO, freud (float32 positions)");
  return run_tool(cli, argc, argv, [&](Run& run) {
    ParticleData data = read_particles(cli.input());
    for (const std::string& note : data.notes) run.log("warning: " + note);
    // --info describes an unfinished state (and says so); a conversion would pass it on.
    const std::string unfinished = incomplete_state(data);
    if (!cli.has("info")) refuse_incomplete(cli, data, cli.input());
    if (cli.str("frame") != "all") {
      long long k = cli.integer("frame");
      const long long t = (long long)data.frames.size();
      if (k < 0) k += t;
      if (k < 0 || k >= t)
        throw UsageError("--frame " + cli.str("frame") + " is out of range (file has " + std::to_string(t) +
                         " frames)");
      Frame f = data.frames[(size_t)k];
      data.frames = {f};
    }
    const Box& box = data.last().box;
    json work{{"n", data.size()}, {"frames", data.frames.size()}, {"phi", packing_fraction(data.diameter, box)}};
    if (cli.has("no-series")) {
      if (cli.has("info")) throw UsageError("--no-series converts a file; --info describes it: give one of them");
      if (cli.str("series-every") != "1")
        throw UsageError("--no-series leaves the series out; --series-every thins them: give one of them");
      work["series_left_out"] = data.observables.size();
      data.observables.clear();
    }
    const long long every = cli.integer("series-every");
    if (every < 1) throw UsageError("--series-every " + cli.str("series-every") + ": must be a count >= 1");
    if (every > 1) {
      if (cli.has("info")) throw UsageError("--series-every converts a file; --info describes it: give one of them");
      std::set<int64_t> frame_steps;
      for (const Frame& f : data.frames) frame_steps.insert(f.step);
      size_t kept = 0;
      for (auto& entry : data.observables) kept += thin_series(entry.second, every, frame_steps);
      work["series_every"] = every;
      work["series_rows_kept"] = kept;
    }
    if (cli.has("info")) {
      json info = work;
      info["source"] = data.source;
      info["box"] = {{"lx", box.lx()}, {"ly", box.ly()}, {"lz", box.lz()},
                     {"xy", box.xy()}, {"xz", box.xz()}, {"yz", box.yz()}};
      info["shear_strain"] = box.shear_strain();
      info["has_velocity"] = !data.last().velocity.empty();
      json scalars = json::array();
      for (const auto& s : data.last().scalars) scalars.push_back(s.first);
      info["per_particle"] = scalars;
      info["contacts"] = data.contacts.pairs.size();
      json obs = json::array();
      for (const auto& o : data.observables) obs.push_back(o.first);
      info["observables"] = obs;
      const StateStatus st = state_status(data);
      info["state"] = {
          {"complete", st.completeness == Completeness::not_recorded ? json(nullptr) : json(st.complete())},
          {"recorded_by", st.tool},
          {"stopped", st.stopped}};
      if (!unfinished.empty()) {
        info["state"]["unfinished"] = unfinished;
        run.log("warning: " + display_name(cli.input()) + ": " + unfinished);
      }
      info["provenance"] = data.provenance;
      std::cout << info.dump(1) << "\n";
      run.summary(work, json{{"measure", "none (format conversion is exact)"}});
      return;
    }
    const std::string out_path = cli.str("output");
    const std::string requested = cli.str("format");
    const Format format = requested == "auto" && (out_path == "-" || out_path.empty())
                              ? Format::extxyz
                              : output_format(out_path, requested, true);
    ParticleData out = data;
    out.source = out_path;
    json result{{"work", work}};
    // What the reader said of the input (float32 GSD positions, coarse LAMMPS digits, d = 1 taken)
    // stays with the output: the warnings on stderr are gone after the run.
    if (!data.notes.empty()) result["input_notes"] = data.notes;
    run.stamp(out, &data, result);
    if (format == Format::gsd)
      run.log("warning: GSD stores float32: positions to ~1e-7 of the box; use H5MD for exact states");
    write_particles(out_path, out, format);
    run.summary(work, json{{"measure", format == Format::gsd
                                           ? "float32 positions and velocities (GSD): ~1e-7 of the box; the rest exact"
                                           : "none (format conversion is exact: 17 significant digits)"}});
  });
}
