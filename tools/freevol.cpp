// freevol: exact free volumes v_f and free surfaces s_f of spheres (Sastry, Corti,
// Debenedetti & Stillinger 1997), per particle into the particle file, and the log-binned
// distribution of v_f averaged over files with error bars (the paper's Figs. 1d and 2d).
#include "cli.hpp"
#include "free_volume_survey.hpp"
#include "particle_io.hpp"
#include "table.hpp"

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
          "Error measures on --check cavities: max relative |s_f + dv_f/dsigma| / s_f (finite differences, step\n"
          "1e-4 of the cavity size, down to 1e-8 where a window of the cavity opens within the step: v_f jumps\n"
          "there; cavities no step resolves are counted as at_transition, not checked), and the max relative\n"
          "change of v_f when the configuration is translated (rounding of the cell geometry: ~1e-3 near\n"
          "jamming at P ~ 1e12, where cavities are ~1e-12 sigma across). Either above --max-error: the result\n"
          "is 'inaccurate', refused (exit 1, nothing written; the message names file, frame and particle)\n"
          "unless --accept-inaccurate.");
  cli.positional("FILE", "particle files (H5MD or extended XYZ); '-' for stdin", true)
      .input_options()
      .option("output", "PATH", "-", "output file; '-' or absent means stdout", 'o')
      .option("format", "FMT", "auto",
              "csv, json, h5md, xyz, or auto (.h5 -> h5md, .xyz -> xyz, .json -> json, else csv)")
      .option("frames", "WHICH", "last", "frames to use from each file: last or all")
      .option("select", "LIST", "", "particles to compute, e.g. 0-99,150 [default: all]")
      .option("diameter-scale", "S", "", "exclusion diameter = S (d_i + d_j)/2 [default: 1, or below the closest pair]")
      .option("overlaps", "RULE", "shrink", "overlapping spheres: shrink (see above) or refuse (exit 65)")
      .option("max-extent", "R", "",
              "cavities reaching farther than R from the centre are open [default: half box width]")
      .option("vf-min", "V", "1e-27", "lower edge of the log bins of v_f")
      .option("vf-max", "V", "1", "upper edge of the log bins of v_f")
      .option("per-decade", "K", "4", "log bins per decade")
      .option("check", "K", "8", "cavities per frame checked against -dv_f/dsigma (0: none)")
      .option("max-error", "E", "1e-2", "largest error measure still called ok")
      .flag("accept-inaccurate",
            "write the result (status 'inaccurate', exit 0) when the error measure exceeds --max-error")
      .option("table", "PATH", "", "with a particle-file output: also write the CSV table here")
      .example("freevol packing.h5md -o freevol.csv")
      .example("freevol --format json steady-*.h5md -o pvf.json")
      .example("gen-hs -n 500 --phi 0.5 | freevol - -o with-free-volumes.h5md");
  return run_tool(cli, argc, argv, [&](Run& run) {
    const std::string out_path = cli.str("output"), overlaps = cli.str("overlaps");
    const Format format = choose_output_format(
        cli.str("format"), out_path, {Format::csv, Format::json_doc, Format::h5md, Format::extxyz}, Format::csv);
    FreeVolumeSurveySettings s;
    s.all_frames = use_all_frames(cli);
    if (overlaps != "shrink" && overlaps != "refuse") throw UsageError("--overlaps must be shrink or refuse");
    const bool particle_out = is_particle_format(format);
    const std::vector<std::string> inputs = input_files(cli);
    if (particle_out && inputs.size() != 1) throw UsageError("a particle-file output takes exactly one input");
    if (cli.has("max-extent")) s.request.max_extent = positive_real(cli, "max-extent");
    s.checks = cli.integer("check");
    if (s.checks < 0) throw UsageError("--check must be a non-negative integer");
    s.max_error = positive_real(cli, "max-error");
    if (cli.has("diameter-scale")) s.diameter_scale = positive_real(cli, "diameter-scale");
    s.refuse_overlaps = overlaps == "refuse";
    if (cli.has("select")) s.selection = cli.str("select");
    s.vf_min = positive_real(cli, "vf-min"), s.vf_max = positive_real(cli, "vf-max");
    s.per_decade = positive_integer(cli, "per-decade");
    FreeVolumeSurvey survey(s);

    ParticleData out_data;
    for (const std::string& path : inputs) {
      ParticleData data = read_input(cli, path);
      survey.add(data, display_name(path), particle_out);
      if (particle_out) out_data = std::move(data);
      run.progress(display_name(path));
    }

    const json work = survey.work(), error = survey.error();
    const std::string status = survey.inaccurate() ? "inaccurate" : "ok";
    if (survey.inaccurate() && !cli.on("accept-inaccurate")) {
      run.summary(work, error, status);
      const std::string at = survey.worst_where();
      throw NotDoneError("error measure " + num(survey.worst_error()) + (at.empty() ? "" : " at " + at) +
                         " is above --max-error " + num(s.max_error) +
                         " (nothing written; --accept-inaccurate keeps the result)");
    }
    const Table table = survey.table(cli.command_line());
    if (particle_out) {
      run.stamp(out_data, &out_data,
                json{{"work", work}, {"error", error}, {"diameter_scale", survey.diameter_scale_min()}});
      if (cli.has("table"))
        write_particles_with_text(out_path, out_data, format, cli.str("table"), table.csv());
      else
        write_particles(out_path, out_data, format);
    } else {
      write_table(out_path, format, table, survey.document());
    }
    run.summary(work, error, status);
  });
}
