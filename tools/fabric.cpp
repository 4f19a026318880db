// fabric: contact statistics of sphere packings, the columns of the paper's Table I and
// Fig. 4d: mean contact number Z, its distribution, rattlers, Z without rattlers, global
// Q6, and the fabric tensor with its anisotropy, averaged over files with standard errors.
#include <algorithm>
#include <map>

#include "cli.hpp"
#include "contacts_fabric.hpp"
#include "particle_io.hpp"
#include "stats.hpp"
#include "table.hpp"

using namespace sj;

int main(int argc, char** argv) {
  Cli cli("fabric", "--tol TOL [options] [FILE...] [-o OUT]",
          "Contacts are pairs closer than (d_i + d_j)/2 + TOL (TOL explicit: read it off\n"
          "'gofr --log-bins --find-tol'). Reports the mean contact number Z and P(Z), rattlers and\n"
          "rattler fraction, Z without rattlers, the global Steinhardt Q6 (bond average), and the\n"
          "fabric tensor R = (1/N) sum u u^T with its eigenvalues C1 >= C2 >= C3, the anisotropy\n"
          "(C1 - C3)/(C1 + C2 + C3) and the principal directions. One sample per file (its last frame,\n"
          "or every frame with --frames all); means with standard errors over samples.\n"
          "Rattler rules: table1 (the default: Z <= 3, one pass; Z_NR is the mean full Z of the others,\n"
          "as in the paper's Table I) or iterative (fewer than 4 contacts, or all in one half space,\n"
          "removed until none is left; Z_NR counts contacts among the rest: the rigid backbone, which\n"
          "a sub-isostatic state (Z < 4) does not have: it removes every sphere, and says so).");
  cli.positional("FILE", "particle files (H5MD or extended XYZ); '-' for stdin", true)
      .input_options()
      .option("output", "PATH", "-", "output file; '-' or absent means stdout", 'o')
      .option(
          "format", "FMT", "auto",
          "output format: auto (.json -> json, else csv), csv (quantity,mean,stderr,samples) or json (also per file)")
      .option("tol", "TOL", "", "contact tolerance beyond contact, in length units (required)")
      .option("rattlers", "RULE", "table1", "rattler rule: table1 (Table I's) or iterative (the rigid backbone)")
      .option("q6-cutoff", "R", "", "bond length for Q6 [default: the contact distance, mean diameter + TOL]")
      .flag("q6-local", "also report Q6_local, the mean per-sphere q6 (larger than the global Q6)")
      .option("frames", "WHICH", "last", "frames to use from each file: last or all")
      .example("fabric --tol 1e-5 steady-*.h5md")
      .example("fabric --tol 1e-5 --rattlers table1 --format json steady-*.h5md -o table1.json");
  return run_tool(cli, argc, argv, [&](Run& run) {
    const double tol = contact_tolerance(cli);
    const RattlerRule rule = parse_rattler_rule(cli.str("rattlers"));
    const double q6_cutoff = cli.has("q6-cutoff") ? positive_real(cli, "q6-cutoff") : 0;
    const Format format =
        choose_output_format(cli.str("format"), cli.str("output"), {Format::csv, Format::json_doc}, Format::csv);
    const bool all_frames = use_all_frames(cli);
    const std::vector<std::string> inputs = input_files(cli);

    // Per-sample values of every reported quantity, in report order.
    std::vector<std::string> names = {"phi", "Z", "Z_non_rattler", "rattler_fraction", "Q6", "anisotropy", "C1",
                                      "C2",  "C3"};
    const bool local_q6 = cli.on("q6-local");
    std::map<std::string, std::vector<double>> values;
    std::vector<std::vector<double>> distributions;
    Mat3 tensor_sum = Mat3::Zero();
    json per_file = json::array();
    long particles = 0;
    for (const std::string& path : inputs) {
      const ParticleData data = read_input(cli, path);
      const size_t first = all_frames ? 0 : data.frames.size() - 1;
      for (size_t k = first; k < data.frames.size(); ++k) {
        const Frame& f = data.frames[k];
        const ContactAnalysis a = analyse_contacts(f.box, f.position, data.diameter, tol, rule, q6_cutoff, local_q6);
        const double phi = packing_fraction(data.diameter, f.box);
        const double v[] = {phi,
                            a.z,
                            a.z_non_rattler,
                            a.rattler_fraction,
                            a.q6,
                            a.fabric.anisotropy,
                            a.fabric.eigenvalues[0],
                            a.fabric.eigenvalues[1],
                            a.fabric.eigenvalues[2]};
        for (size_t q = 0; q < 9; ++q) values[names[q]].push_back(v[q]);
        if (local_q6) values["Q6_local"].push_back(a.q6_local);
        distributions.push_back(a.distribution);
        tensor_sum += a.fabric.tensor;
        particles += a.n;
        json d = json::object();
        for (size_t q = 0; q < 9; ++q) d[names[q]] = v[q];
        if (local_q6) d["Q6_local"] = a.q6_local;
        d["file"] = display_name(path), d["frame"] = k, d["n"] = a.n, d["contacts"] = a.contacts;
        d["rattlers"] = a.rattlers.count, d["rattler_passes"] = a.rattlers.passes, d["q6_bonds"] = a.q6_bonds;
        d["P(Z)"] = a.distribution;
        per_file.push_back(d);
        if (rule == RattlerRule::iterative && a.rattler_fraction == 1)
          run.log("warning: " + display_name(path) + " frame " + std::to_string(k) +
                  ": the iterative rattler rule removed every sphere (no rigid backbone: Z = " + num(a.z) +
                  "); Table I's rule is --rattlers table1");
      }
      run.progress(display_name(path));
    }
    if (local_q6) names.insert(names.begin() + 5, "Q6_local");
    const size_t samples = distributions.size();
    size_t z_max = 0;
    for (const auto& d : distributions) z_max = std::max(z_max, d.size());
    for (size_t z = 0; z < z_max; ++z) {
      const std::string name = "P(Z=" + std::to_string(z) + ")";
      names.push_back(name);
      for (const auto& d : distributions) values[name].push_back(z < d.size() ? d[z] : 0.0);
    }
    // Principal directions from the mean tensor (eigenvectors have no sign to average).
    const Fabric mean_fabric = fabric_of(tensor_sum / (double)samples);

    json summary = json::object();
    Table table({"quantity", "mean", "stderr", "samples"});
    std::string directions = "principal directions of the mean fabric tensor (columns C1 C2 C3):";
    for (int row = 0; row < 3; ++row)
      for (int col = 0; col < 3; ++col) directions += " " + num(mean_fabric.directions(row, col));
    table.comment(cli.command_line())
        .comment("contacts: r < (d_i + d_j)/2 + " + num(tol) + "; rattlers: " + cli.str("rattlers") +
                 "; Q6 bonds: " + (q6_cutoff > 0 ? "r < " + num(q6_cutoff) : "the contacts"))
        .comment(directions);
    for (const std::string& name : names) {
      const Estimate e = estimate(values[name]);
      table.row({name, e.mean, e.error, e.samples});
      summary[name] = {{"mean", e.mean}, {"stderr", e.error}};
    }
    const json document{
        {"samples", samples},
        {"tol", tol},
        {"rattler_rule", cli.str("rattlers")},
        {"mean", summary},
        {"mean_fabric_tensor",
         {{"eigenvalues", {mean_fabric.eigenvalues[0], mean_fabric.eigenvalues[1], mean_fabric.eigenvalues[2]}},
          {"anisotropy", mean_fabric.anisotropy},
          {"directions_columns",
           {{mean_fabric.directions(0, 0), mean_fabric.directions(0, 1), mean_fabric.directions(0, 2)},
            {mean_fabric.directions(1, 0), mean_fabric.directions(1, 1), mean_fabric.directions(1, 2)},
            {mean_fabric.directions(2, 0), mean_fabric.directions(2, 1), mean_fabric.directions(2, 2)}}}}},
        {"per_file", per_file}};
    write_table(cli.str("output"), format, table, document);
    json error{{"measure", "standard error of the mean over " + std::to_string(samples) + " samples" +
                               (samples < 2 ? " (one sample: no error bar)" : "")}};
    for (const char* k : {"Z", "Z_non_rattler", "rattler_fraction", "Q6", "anisotropy"}) error[k] = summary[k];
    run.summary(json{{"files", inputs.size()}, {"samples", samples}, {"particles", particles}}, error);
  });
}
