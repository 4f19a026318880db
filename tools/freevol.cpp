// freevol: exact free volumes v_f and free surfaces s_f of spheres (Sastry, Corti,
// Debenedetti & Stillinger 1997), per particle into the particle file, and the log-binned
// distribution of v_f averaged over files with error bars (the paper's Figs. 1d and 2d).
#include "cli.hpp"
#include "free_volume.hpp"
#include "particle_io.hpp"
#include "stats.hpp"
#include "table.hpp"

#include <algorithm>
#include <chrono>
#include <map>
#include <numeric>

using namespace sj;

int main(int argc, char** argv) {
  Cli cli("freevol", "[options] [FILE...] [-o OUT]",
          "Exact free volume v_f (the cavity sphere i's centre can reach with the others fixed: exclusion\n"
          "radius (d_i + d_j)/2) and free surface s_f of every sphere, from the power (Voronoi) diagram with\n"
          "closed-form cone, cap and segment integrals: no grid, no sampling. Cavities reaching farther than\n"
          "--max-extent (default half the smallest box width: they percolate) are 'open' (inf in files).\n"
          "Output by format: csv/json, the log-binned distribution P(v_f) = count/(N dv) averaged over files\n"
          "(one sample per frame used) with standard errors and the scalars mean v_f, s_f, <s_f/v_f>, the\n"
          "geometric pressure 1 + (sigma/6)<s_f/v_f>; h5md/xyz, the input with per-particle 'free_volume',\n"
          "'free_surface' (one input only). Overlapping (soft) spheres: by default every exclusion diameter is\n"
          "scaled to just below the closest pair (relative gap 1e-9), recorded as diameter_scale.\n"
          "Error measures on --check cavities: max relative |s_f + dv_f/dsigma| / s_f (finite differences), and\n"
          "the max relative change of v_f when the configuration is translated (rounding of the cell geometry:\n"
          "~1e-3 near jamming at P ~ 1e12, where cavities are ~1e-12 sigma across). Either above --max-error:\n"
          "the result is 'inaccurate', refused (exit 1, nothing written) unless --accept-inaccurate.");
  cli.positional("FILE", "particle files (H5MD or extended XYZ); '-' for stdin", true)
      .input_options()
      .option("output", "PATH", "-", "output file; '-' or absent means stdout", 'o')
      .option("format", "FMT", "auto", "csv, json, h5md, xyz, or auto (.h5 -> h5md, .xyz -> xyz, .json -> json, else csv)")
      .option("frames", "WHICH", "last", "frames to use from each file: last or all")
      .option("select", "LIST", "", "particles to compute, e.g. 0-99,150 [default: all]")
      .option("diameter-scale", "S", "", "exclusion diameter = S (d_i + d_j)/2 [default: 1, or below the closest pair]")
      .option("overlaps", "RULE", "shrink", "overlapping spheres: shrink (see above) or refuse (exit 65)")
      .option("max-extent", "R", "", "cavities reaching farther than R from the centre are open [default: half box width]")
      .option("vf-min", "V", "1e-27", "lower edge of the log bins of v_f")
      .option("vf-max", "V", "1", "upper edge of the log bins of v_f")
      .option("per-decade", "K", "4", "log bins per decade")
      .option("check", "K", "8", "cavities per frame checked against -dv_f/dsigma (0: none)")
      .option("max-error", "E", "1e-2", "largest error measure still called ok")
      .flag("accept-inaccurate", "write the result (status 'inaccurate', exit 0) when the error measure exceeds --max-error")
      .option("table", "PATH", "", "with a particle-file output: also write the CSV table here")
      .example("freevol packing.h5 -o freevol.csv")
      .example("freevol --format json steady-*.h5 -o pvf.json")
      .example("gen-hs -n 500 --phi 0.5 | freevol - -o with-free-volumes.h5");
  return run_tool(cli, argc, argv, [&](Run& run) {
    const std::string out_path = cli.str("output"), overlaps = cli.str("overlaps");
    const OutputFormat format = choose_output_format(
        cli.str("format"), out_path, {OutputFormat::csv, OutputFormat::json_doc, OutputFormat::h5md, OutputFormat::xyz},
        OutputFormat::csv);
    const bool all_frames = use_all_frames(cli);
    if (overlaps != "shrink" && overlaps != "refuse") throw UsageError("--overlaps must be shrink or refuse");
    const bool particle_out = is_particle_format(format);
    const std::vector<std::string> inputs = input_files(cli);
    if (particle_out && inputs.size() != 1) throw UsageError("a particle-file output takes exactly one input");
    FreeVolumeRequest req;
    if (cli.has("max-extent")) req.max_extent = positive_real(cli, "max-extent");
    const long checks = cli.integer("check");
    if (checks < 0) throw UsageError("--check must be a non-negative integer");
    const double max_error = positive_real(cli, "max-error");
    const double scale_asked = cli.has("diameter-scale") ? positive_real(cli, "diameter-scale") : 0;
    VolumeHistogram hist(positive_real(cli, "vf-min"), positive_real(cli, "vf-max"),
                         positive_integer(cli, "per-decade"));

    std::vector<std::string> names = {"phi", "closed_fraction", "mean_v_f", "mean_s_f", "mean_s_over_v", "eos_geometric"};
    std::map<std::string, std::vector<double>> values;
    json per_frame = json::array();
    long closed = 0, open = 0, particles = 0, cells = 0;
    double check_error = 0, translation_error = 0, scale_min = 1, compute_s = 0;
    long checked = 0;
    ParticleData out_data;
    for (const std::string& path : inputs) {
      ParticleData data = read_input(cli, path);
      const std::string where = display_name(path);
      const int n = (int)data.size();
      std::vector<int> sel((size_t)n);
      std::iota(sel.begin(), sel.end(), 0);
      if (cli.has("select")) sel = parse_selection(cli.str("select"), n);
      const double d_lo = *std::min_element(data.diameter.begin(), data.diameter.end());
      const double d_hi = *std::max_element(data.diameter.begin(), data.diameter.end());
      const size_t first = all_frames ? 0 : data.frames.size() - 1;
      for (size_t k = 0; k < data.frames.size(); ++k) {
        Frame& f = data.frames[k];
        std::vector<double> vf((size_t)n, NAN), sf((size_t)n, NAN);
        if (k >= first) {
          const auto t0 = std::chrono::steady_clock::now();
          req.diameter_scale = frame_diameter_scale(closest_pair_ratio(f.box, f.position, data.diameter), scale_asked,
                                                    overlaps == "refuse", where);
          scale_min = std::min(scale_min, req.diameter_scale);
          FreeVolumeCalculator calc(f.box, f.position, data.diameter, req, where);
          Positions moved = f.position;  // the same packing, other roundings
          for (Vec3& x : moved) x = f.box.wrap(x + f.box.cartesian(Vec3(0.3183098861837907, 0.5772156649015329, 0.1415926535897932)));
          FreeVolumeCalculator calc_moved(f.box, moved, data.diameter, req, where);
          const FreeVolumeFrame fr = analyse_free_volumes(calc, sel, checks, req.diameter_scale * d_hi, &calc_moved);
          translation_error = std::max(translation_error, fr.translation_error);
          for (size_t q = 0; q < sel.size(); ++q)
            vf[(size_t)sel[q]] = fr.cavities[q].volume, sf[(size_t)sel[q]] = fr.cavities[q].surface;
          check_error = std::max(check_error, fr.check_error), checked += fr.checked, cells += fr.cells;
          compute_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
          hist.add_sample(fr.cavities);
          const long m = (long)sel.size();
          closed += fr.closed, open += m - fr.closed, particles += m;
          const double sigma = d_lo == d_hi ? d_hi * req.diameter_scale : NAN;
          const double v[] = {packing_fraction(data.diameter, f.box),
                              (double)fr.closed / (double)m,
                              fr.mean_volume,
                              fr.mean_surface,
                              fr.closed && sigma > 0 ? fr.mean_ratio / sigma : NAN,
                              sigma > 0 ? 1 + fr.mean_ratio / 6 : NAN};
          json d{{"file", where}, {"frame", k}, {"n", n}, {"selected", m}, {"closed", fr.closed},
                 {"open", m - fr.closed}, {"diameter_scale", req.diameter_scale}};
          for (size_t q = 0; q < names.size(); ++q) values[names[q]].push_back(v[q]), d[names[q]] = v[q];
          per_frame.push_back(d);
        }
        if (particle_out) f.scalars["free_volume"] = vf, f.scalars["free_surface"] = sf;
      }
      if (particle_out) out_data = std::move(data);
      run.progress(where);
    }

    json scalars{{"files", inputs.size()}, {"samples", hist.density.size()}, {"particles", particles},
                 {"closed", closed}, {"open", open}, {"diameter_scale_min", scale_min},
                 {"max_extent", req.max_extent > 0 ? json(req.max_extent) : json("half the smallest box width")}};
    for (const std::string& name : names) {
      const Estimate e = estimate(values[name]);
      scalars[name] = e.mean, scalars[name + "_err"] = e.error;
    }
    const std::vector<Estimate> bins = hist.mean_density();
    std::vector<double> mean, err;
    for (const Estimate& e : bins) mean.push_back(e.mean), err.push_back(e.error);
    scalars["closed_below_vf_min"] = hist.total_below(), scalars["closed_above_vf_max"] = hist.total_above();
    Table table({"v_lo", "v_hi", "v", "density", "density_err"});
    table.comment(cli.command_line()).comment(scalars.dump());
    table.comment("P(v_f) = count / (N dv) per selected particle, log bins; errors: standard errors over samples");
    for (size_t b = 0; b < hist.lo.size(); ++b)
      table.row({hist.lo[b], hist.hi[b], std::sqrt(hist.lo[b] * hist.hi[b]), mean[b], err[b]});
    json document = scalars;
    document["bins"] = {{"v_lo", hist.lo}, {"v_hi", hist.hi}, {"density", mean}, {"density_err", err}};
    document["per_frame"] = per_frame;
    json error{{"measure", "max relative |s_f + dv_f/dsigma| / s_f (one-sided second-order difference in every exclusion "
                           "radius, step 1e-4 of the cavity size)"},
               {"value", check_error}, {"checked", checked},
               {"translation", translation_error},
               {"translation_measure", "max relative change of v_f when the configuration is translated (rounding)"},
               {"max_error", max_error}, {"diameter_scale_min", scale_min}};
    json work{{"files", inputs.size()}, {"samples", hist.density.size()}, {"particles", particles},
              {"closed", closed}, {"open", open}, {"compute_s", compute_s},
              {"cells_per_cavity", closed ? (double)cells / (double)closed : 0.0}};
    // A result above the error bound is never called ok.
    const bool inaccurate = !(check_error <= max_error) || !(translation_error <= max_error);
    const std::string status = inaccurate ? "inaccurate" : "ok";
    if (inaccurate && !cli.on("accept-inaccurate")) {
      run.summary(work, error, status);
      throw NotDoneError("error measure " + num(std::max(check_error, translation_error)) + " is above --max-error " +
                         num(max_error) + " (nothing written; --accept-inaccurate keeps the result)");
    }
    if (particle_out) {
      run.stamp(out_data, &out_data, json{{"work", work}, {"error", error}, {"diameter_scale", scale_min}});
      const Format pf = format == OutputFormat::xyz ? Format::extxyz : Format::h5md;
      if (cli.has("table"))
        write_particles_with_text(out_path, out_data, pf, cli.str("table"), table.csv());
      else
        write_particles(out_path, out_data, pf);
    } else {
      write_table(out_path, format, table, document);
    }
    run.summary(work, error, status);
  });
}
