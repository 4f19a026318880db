// percolate: do the spheres selected by a contact rule form a cluster that wraps the
// periodic box? Per configuration: wrapping directions and the largest cluster; over many
// configurations, grouped by N: the percolation probability with its binomial error, so
// thresholds can be read from the crossing of curves for several N (the paper's Fig. 3d,
// SI Fig. 6).
#include <algorithm>
#include <map>

#include "cli.hpp"
#include "particle_io.hpp"
#include "percolation.hpp"
#include "stats.hpp"
#include "table.hpp"

using namespace sj;

int main(int argc, char** argv) {
  Cli cli("percolate", "--tol TOL [options] [FILE...] [-o OUT]",
          "Clusters of spheres selected by --rule, joined by their contacts (r < (d_i + d_j)/2 + TOL).\n"
          "A cluster percolates when it wraps the periodic box (a loop of bonds around it; touching\n"
          "both faces is not enough). Rules: z6, Z >= 6; stable4, Z >= 4 with contacts not all in one\n"
          "half space; stable4-nr, stable4 counting only contacts between spheres of Z >= 4 (the contacts\n"
          "of rattlers, Z <= 3, dropped once before the test). --wrap chooses what counts: any wrapping, unbounded "
          "along Cartesian x, y or z, or\n"
          "all (wrapping in three dimensions). Output per N: probability with binomial standard error,\n"
          "mean largest-cluster fraction and selected fraction with standard errors.");
  cli.positional("FILE", "particle files (H5MD or extended XYZ); '-' for stdin", true)
      .input_options()
      .option("output", "PATH", "-", "output file; '-' or absent means stdout", 'o')
      .option("format", "FMT", "auto",
              "output format: auto (.json -> json, else csv), csv (one row per N) or json (also per configuration)")
      .option("tol", "TOL", "", "contact tolerance beyond contact, in length units (required)")
      .option("rule", "RULE", "z6", "selection rule: z6, stable4 or stable4-nr")
      .option("wrap", "WHAT", "any", "what percolating means: any, x, y, z or all")
      .option("frames", "WHICH", "last", "frames to use from each file: last or all")
      .example("percolate --tol 1e-5 jammed-*.h5md")
      .example("percolate --tol 1e-5 --rule stable4 --wrap z --format json n2000-*.h5md -o perc.json");
  return run_tool(cli, argc, argv, [&](Run& run) {
    const double tol = contact_tolerance(cli);
    const SelectionRule rule = parse_selection_rule(cli.str("rule"));
    const WrapRequirement wrap = parse_wrap_requirement(cli.str("wrap"));
    const Format format =
        choose_output_format(cli.str("format"), cli.str("output"), {Format::csv, Format::json_doc}, Format::csv);
    const bool all_frames = use_all_frames(cli);
    const std::vector<std::string> inputs = input_files(cli);

    PercolationByN groups;
    json per_config = json::array();
    for (const std::string& path : inputs) {
      const ParticleData data = read_input(cli, path);
      const int n = (int)data.size();
      const size_t first = all_frames ? 0 : data.frames.size() - 1;
      for (size_t k = first; k < data.frames.size(); ++k) {
        const Frame& f = data.frames[k];
        const std::vector<Contact> contacts = find_contacts(f.box, f.position, data.diameter, tol);
        const std::vector<char> sel = select_spheres(n, contacts, rule);
        const PercolationResult r = analyse_clusters(f.box, n, contacts, sel, wrap);
        PercolationGroup& g = groups[n];
        g.add(r, packing_fraction(data.diameter, f.box));
        per_config.push_back({{"file", display_name(path)},
                              {"frame", k},
                              {"n", n},
                              {"phi", g.phi.back()},
                              {"selected", r.selected},
                              {"clusters", r.clusters},
                              {"largest", r.largest.size},
                              {"largest_wrap_rank", r.largest.wrap_rank},
                              {"percolates", r.percolates},
                              {"percolating_size", r.best.size},
                              {"wrap_rank", r.wrap_rank},
                              {"unbounded_xyz", {r.unbounded[0], r.unbounded[1], r.unbounded[2]}}});
      }
      run.progress(display_name(path));
    }

    Table table({"n", "configurations", "percolating", "probability", "probability_err", "largest_fraction",
                 "largest_fraction_err", "selected_fraction", "selected_fraction_err", "phi", "unbounded_x",
                 "unbounded_y", "unbounded_z"});
    table.comment(cli.command_line());
    table.comment("contacts: r < (d_i + d_j)/2 + " + num(tol) + "; rule " + cli.str("rule") + "; percolating: wraps (" +
                  cli.str("wrap") + "); unbounded_* = fraction of configurations with a percolating cluster " +
                  "unbounded along that Cartesian axis");
    json by_n = json::array(),
         error{{"measure", "binomial standard error of the probability; standard errors of means"}};
    for (const auto& [n, g] : groups) {
      const Estimate p = g.probability(), l = g.largest_fraction(), s = g.selected_fraction(), phi = g.mean_phi();
      table.row({n, g.configurations, g.percolating, p.mean, p.error, l.mean, l.error, s.mean, s.error, phi.mean,
                 g.unbounded_fraction(0), g.unbounded_fraction(1), g.unbounded_fraction(2)});
      by_n.push_back({{"n", n},
                      {"configurations", g.configurations},
                      {"probability", p.mean},
                      {"probability_err", p.error},
                      {"largest_fraction", l.mean},
                      {"largest_fraction_err", l.error},
                      {"selected_fraction", s.mean},
                      {"selected_fraction_err", s.error},
                      {"phi", phi.mean}});
    }
    error["by_n"] = by_n;
    write_table(cli.str("output"), format, table,
                json{{"tol", tol},
                     {"rule", cli.str("rule")},
                     {"wrap", cli.str("wrap")},
                     {"by_n", by_n},
                     {"per_configuration", per_config}});
    run.summary(json{{"files", inputs.size()}, {"configurations", per_config.size()}}, error);
  });
}
