// gofr: the radial distribution function g(r) of monodisperse spheres, averaged over the
// frames of one or many files, with error bars; optionally log bins in r/sigma - 1 for the
// near-contact power law, the cumulative neighbour number Z(r), the contact value
// g(sigma+), and the contact tolerance read off the departure from the power law.
#include <algorithm>

#include "cli.hpp"
#include "particle_io.hpp"
#include "rdf.hpp"
#include "stats.hpp"
#include "table.hpp"

using namespace sj;

namespace {

double monodisperse_sigma(const ParticleData& d) {
  const auto [lo, hi] = std::minmax_element(d.diameter.begin(), d.diameter.end());
  if (*hi - *lo > 1e-12 * *hi)
    throw DataError(display_name(d.source),
                    "g(r) here is for monodisperse spheres; diameters range from " + num(*lo) + " to " + num(*hi));
  return *hi;
}

Table to_table(const RdfResult& r, const Cli& cli, const json& scalars) {
  Table t({"kind", "r_lo", "r_hi", "r", "x", "g", "g_err", "z", "z_err"});
  t.comment(cli.command_line()).comment(scalars.dump());
  t.comment("r and x = r/sigma - 1 are in units of sigma; z is Z(r) at r_hi; errors are standard errors");
  for (size_t k = 0; k < r.lin_lo.size(); ++k) {
    const double c = 0.5 * (r.lin_lo[k] + r.lin_hi[k]);
    t.row({"linear", r.lin_lo[k], r.lin_hi[k], c, c - 1, r.g_lin.mean[k], r.g_lin.error[k], r.z_lin.mean[k],
           r.z_lin.error[k]});
  }
  for (size_t k = 0; k < r.log_lo.size(); ++k) {
    const double x = std::sqrt(r.log_lo[k] * r.log_hi[k]);  // geometric centre
    t.row({"log", 1 + r.log_lo[k], 1 + r.log_hi[k], 1 + x, x, r.g_log.mean[k], r.g_log.error[k], r.z_log.mean[k],
           r.z_log.error[k]});
  }
  return t;
}

json to_json(const RdfResult& r, const json& scalars) {
  json j = scalars;
  j["linear"] = {{"r_lo", r.lin_lo},       {"r_hi", r.lin_hi},  {"g", r.g_lin.mean},
                 {"g_err", r.g_lin.error}, {"z", r.z_lin.mean}, {"z_err", r.z_lin.error}};
  if (!r.log_lo.empty())
    j["log"] = {{"x_lo", r.log_lo},  {"x_hi", r.log_hi},       {"g", r.g_log.mean},   {"g_err", r.g_log.error},
                {"z", r.z_log.mean}, {"z_err", r.z_log.error}, {"pairs", r.log_pairs}};
  return j;
}

}  // namespace

int main(int argc, char** argv) {
  Cli cli("gofr", "[options] [FILE...] [-o OUT]",
          "g(r) of monodisperse spheres (distances in units of the diameter sigma) averaged over the frames\n"
          "of every FILE ('-' or nothing: stdin), in cubic or sheared boxes. Pairs at contact\n"
          "(-window < r/sigma - 1 <= 0) are counted apart from the bins and enter Z(r) at r = sigma.\n"
          "Errors are standard errors of the mean over files (several inputs) or frames (one input).");
  cli.positional("FILE", "particle files (H5MD or extended XYZ); '-' for stdin", true)
      .input_options()
      .option("output", "PATH", "-", "output file; '-' or absent means stdout", 'o')
      .option("format", "FMT", "auto", "output format: auto (.json -> json, else csv), csv or json")
      .option("r-max", "R", "3", "largest distance, in units of sigma")
      .option("dr", "DR", "0.01", "linear bin width, in units of sigma")
      .flag("log-bins", "also bin x = r/sigma - 1 logarithmically (near-contact power law)")
      .option("log-min", "X", "1e-8", "smallest x of the log bins")
      .option("log-max", "X", "0.1", "largest x of the log bins")
      .option("per-decade", "K", "10", "log bins per decade")
      .option("contact-window", "W", "1e-6", "pairs with -W < x <= 0 count as at contact")
      .option("frames", "WHICH", "all", "frames to use from each file: all or last")
      .option("errors-over", "WHAT", "auto", "samples for error bars: files, frames, or auto (files if several)")
      .flag("contact-value", "report g(sigma+) from a quadratic fit to the bins in [sigma, 1.1 sigma]")
      .flag("find-tol", "report the contact tolerance where g departs from its power law (needs --log-bins)")
      .example("gofr fluid.h5md --contact-value")
      .example("gofr --log-bins --find-tol sheared-*.h5md -o gofr.csv")
      .example("gen-hs -n 500 --phi 0.45 | gofr --r-max 2.5");
  return run_tool(cli, argc, argv, [&](Run& run) {
    const Format format =
        choose_output_format(cli.str("format"), cli.str("output"), {Format::csv, Format::json_doc}, Format::csv);
    const bool all_frames = use_all_frames(cli);
    if (cli.has("find-tol") && !cli.has("log-bins")) throw UsageError("--find-tol needs --log-bins");
    RdfRequest req;
    req.r_max = positive_real(cli, "r-max"), req.dr = positive_real(cli, "dr");
    req.log_bins = cli.has("log-bins");
    req.log_min = positive_real(cli, "log-min"), req.log_max = positive_real(cli, "log-max");
    req.per_decade = (long)positive_integer(cli, "per-decade");
    req.contact_window = cli.real("contact-window");
    const std::vector<std::string> inputs = input_files(cli);
    std::string over = cli.str("errors-over");
    if (over == "auto") over = inputs.size() > 1 ? "files" : "frames";
    if (over != "files" && over != "frames") throw UsageError("--errors-over must be files, frames or auto");

    RdfAccumulator acc(req);
    long particles = 0;
    for (size_t f = 0; f < inputs.size(); ++f) {
      const ParticleData data = read_input(cli, inputs[f]);
      const double sigma = monodisperse_sigma(data);
      const size_t first = all_frames ? 0 : data.frames.size() - 1;
      for (size_t k = first; k < data.frames.size(); ++k) {
        try {
          acc.add_frame(data.frames[k].box, data.frames[k].position, sigma);
        } catch (const DataError& e) {
          throw DataError(display_name(inputs[f]), e.what());
        }
        particles += (long)data.size();
        if (over == "frames") acc.end_sample();
      }
      acc.end_sample();
      run.progress("file " + std::to_string(f + 1) + " of " + std::to_string(inputs.size()));
    }
    const RdfResult r = acc.result();
    json scalars{{"files", inputs.size()},      {"frames", r.frames},
                 {"samples", r.samples},        {"errors_over", over},
                 {"z_at_contact", r.z_contact}, {"z_at_contact_err", r.z_contact_error},
                 {"z_overlap", r.z_overlap},    {"min_r_over_sigma", r.min_ratio}};
    if (req.log_bins) scalars["z_below_log_min"] = r.z_below_log;
    if (cli.has("contact-value")) {
      const auto [g, e] = acc.contact_value();
      scalars["g_contact"] = g, scalars["g_contact_err"] = e;
      scalars["g_contact_method"] =
          "quadratic least squares in r over the linear bins in [sigma, 1.1 sigma], per sample";
    }
    if (cli.has("find-tol")) {
      const ToleranceEstimate t = find_contact_tolerance(r);
      scalars["tol_found"] = t.found;
      scalars["tol"] = t.found ? json(t.tol) : json(nullptr);
      scalars["tol_power_law_exponent"] = t.fit.exponent;
      scalars["tol_power_law_exponent_err"] = t.fit.exponent_error;
      scalars["tol_method"] = t.method;
    }
    write_table(cli.str("output"), format, to_table(r, cli, scalars), to_json(r, scalars));
    json work{{"files", inputs.size()}, {"frames", r.frames}, {"samples", r.samples}, {"particles", particles}};
    json error = scalars;
    error["measure"] = "standard error of the mean over " + std::to_string(r.samples) + " " + over +
                       (r.samples < 2 ? " (one sample: no error bar)" : "");
    for (const char* k : {"files", "frames", "samples", "tol_method"}) error.erase(k);
    run.summary(work, error);
  });
}
