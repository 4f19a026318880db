// freevol: exact free volumes v_f and free surfaces s_f of spheres (Sastry, Corti,
// Debenedetti & Stillinger 1997), per particle into the particle file, and the log-binned
// distribution of v_f averaged over files with error bars (the paper's Figs. 1d and 2d).
#include "cli.hpp"
#include "free_volume.hpp"
#include "particle_io.hpp"
#include "stats.hpp"

#include <algorithm>
#include <chrono>
#include <map>
#include <sstream>

using namespace sj;

namespace {

bool ends_with(const std::string& s, const char* tail) {
  const std::string t(tail);
  return s.size() >= t.size() && s.compare(s.size() - t.size(), t.size(), t) == 0;
}

// "0-9,15" -> sorted unique indices below n.
std::vector<int> parse_selection(const std::string& text, int n) {
  std::vector<int> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    const size_t dash = item.find('-', 1);
    long lo, hi;
    try {
      size_t used = 0;
      lo = std::stol(item.substr(0, dash), &used);
      hi = dash == std::string::npos ? lo : std::stol(item.substr(dash + 1));
    } catch (const std::exception&) {
      throw UsageError("--select takes indices and ranges like 0-9,15, not '" + text + "'");
    }
    if (lo < 0 || hi < lo || hi >= n)
      throw UsageError("--select range '" + item + "' is outside the particles 0.." + std::to_string(n - 1));
    for (long k = lo; k <= hi; ++k) out.push_back((int)k);
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  if (out.empty()) throw UsageError("--select is empty");
  return out;
}

}  // namespace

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
          "Error measure: max relative |s_f + dv_f/dsigma| / s_f over --check cavities (finite differences).");
  cli.positional("FILE", "particle files (H5MD or extended XYZ); '-' for stdin", true)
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
      .option("table", "PATH", "", "with a particle-file output: also write the CSV table here")
      .example("freevol packing.h5 -o freevol.csv")
      .example("freevol --format json steady-*.h5 -o pvf.json")
      .example("gen-hs -n 500 --phi 0.5 | freevol - -o with-free-volumes.h5");
  return run_tool(cli, argc, argv, [&](Run& run) {
    const std::string out_path = cli.str("output"), overlaps = cli.str("overlaps");
    std::string format = cli.str("format");
    if (format == "auto")
      format = ends_with(out_path, ".h5") || ends_with(out_path, ".h5md") ? "h5md"
               : ends_with(out_path, ".xyz") || ends_with(out_path, ".extxyz") ? "xyz"
               : ends_with(out_path, ".json") ? "json" : "csv";
    if (format != "csv" && format != "json" && format != "h5md" && format != "xyz")
      throw UsageError("--format must be csv, json, h5md, xyz or auto");
    const bool all_frames = use_all_frames(cli);
    if (overlaps != "shrink" && overlaps != "refuse") throw UsageError("--overlaps must be shrink or refuse");
    const bool particle_out = format == "h5md" || format == "xyz";
    const std::vector<std::string> inputs = input_files(cli);
    if (particle_out && inputs.size() != 1) throw UsageError("a particle-file output takes exactly one input");
    FreeVolumeRequest req;
    if (cli.has("max-extent")) req.max_extent = positive_real(cli, "max-extent");
    const long checks = cli.integer("check");
    if (checks < 0) throw UsageError("--check must be a non-negative integer");
    VolumeHistogram hist(positive_real(cli, "vf-min"), positive_real(cli, "vf-max"),
                         (int)positive_integer(cli, "per-decade"));

    std::vector<std::string> names = {"phi", "closed_fraction", "mean_v_f", "mean_s_f", "mean_s_over_v", "eos_geometric"};
    std::map<std::string, std::vector<double>> values;
    json per_frame = json::array();
    long closed = 0, open = 0, particles = 0, cells = 0;
    double check_error = 0, scale_min = 1, compute_s = 0;
    long checked = 0;
    ParticleData out_data;
    for (const std::string& path : inputs) {
      ParticleData data = read_particles(path);
      const std::string where = display_name(path);
      const int n = (int)data.size();
      const std::vector<int> sel = cli.has("select") ? parse_selection(cli.str("select"), n) : [n] {
        std::vector<int> all((size_t)n);
        for (int k = 0; k < n; ++k) all[(size_t)k] = k;
        return all;
      }();
      const double d_lo = *std::min_element(data.diameter.begin(), data.diameter.end());
      const double d_hi = *std::max_element(data.diameter.begin(), data.diameter.end());
      const size_t first = all_frames ? 0 : data.frames.size() - 1;
      for (size_t k = 0; k < data.frames.size(); ++k) {
        Frame& f = data.frames[k];
        std::vector<double> vf((size_t)n, NAN), sf((size_t)n, NAN);
        if (k >= first) {
          const auto t0 = std::chrono::steady_clock::now();
          const double closest = closest_pair_ratio(f.box, f.position, data.diameter);
          const double safe = closest >= 1 ? 1.0 : closest * (1 - kOverlapMargin);
          if (safe < 1 && overlaps == "refuse")
            throw DataError(where, "spheres overlap (closest pair at " + num(closest) +
                                       " of contact); --overlaps shrink would scale the exclusion diameters");
          req.diameter_scale = cli.has("diameter-scale") ? positive_real(cli, "diameter-scale") : safe;
          if (req.diameter_scale >= closest)
            throw DataError(where, "--diameter-scale " + num(req.diameter_scale) +
                                       " puts a sphere centre inside its neighbour's exclusion sphere (closest pair at " +
                                       num(closest) + " of contact)");
          scale_min = std::min(scale_min, req.diameter_scale);
          FreeVolumeCalculator calc(f.box, f.position, data.diameter, req, where);
          std::vector<Cavity> cav;
          double sum_v = 0, sum_s = 0, sum_ratio = 0;
          long n_closed = 0;
          for (int i : sel) {
            cav.push_back(calc.cavity(i));
            const Cavity& c = cav.back();
            vf[(size_t)i] = c.volume, sf[(size_t)i] = c.surface;
            if (c.status != CavityStatus::closed) continue;
            ++n_closed, cells += c.cells;
            sum_v += c.volume, sum_s += c.surface;
            if (c.volume > 0) sum_ratio += c.surface_moment / c.volume;
          }
          // s_f against -dv_f/dsigma on a spread of closed cavities (step ~1e-4 of their size).
          for (long q = 0, done = 0; q < (long)sel.size() && done < checks; ++q) {
            const int i = sel[(size_t)((q * 7919) % (long)sel.size())];
            const Cavity& c = cav[(size_t)((q * 7919) % (long)sel.size())];
            if (c.status != CavityStatus::closed || !(c.volume > 0)) continue;
            // One-sided (second order) in the shrinking direction: enlarged spheres could reach
            // the centres of the closest pairs, whose gaps in jammed packings are ~1e-12.
            const double rel = 1e-4 * std::cbrt(c.volume) / (req.diameter_scale * d_hi);
            const Cavity m1 = calc.cavity_scaled(i, -rel), m2 = calc.cavity_scaled(i, -2 * rel);
            if (m1.status != CavityStatus::closed || m2.status != CavityStatus::closed) continue;
            // d v / d ln(scale) = -sum_j s_j area_j
            const double dv = (3 * c.volume - 4 * m1.volume + m2.volume) / (2 * rel);
            check_error = std::max(check_error, std::abs(dv + c.surface_moment) / c.surface_moment);
            ++done, ++checked;
          }
          compute_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
          hist.add_sample(cav);
          const long m = (long)sel.size();
          closed += n_closed, open += m - n_closed, particles += m;
          const double sigma = d_lo == d_hi ? d_hi * req.diameter_scale : NAN;
          const double mean_ratio = n_closed ? sum_ratio / (double)n_closed : NAN;
          const double v[] = {packing_fraction(data.diameter, f.box),
                              (double)n_closed / (double)m,
                              n_closed ? sum_v / (double)n_closed : NAN,
                              n_closed ? sum_s / (double)n_closed : NAN,
                              n_closed && sigma > 0 ? mean_ratio / sigma : NAN,
                              sigma > 0 ? 1 + mean_ratio / 6 : NAN};
          json d{{"file", where}, {"frame", k}, {"n", n}, {"selected", m}, {"closed", n_closed},
                 {"open", m - n_closed}, {"diameter_scale", req.diameter_scale}};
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
    std::vector<double> mean, err;
    for (size_t b = 0; b < hist.lo.size(); ++b) {
      std::vector<double> col;
      for (const auto& s : hist.density) col.push_back(s[b]);
      const Estimate e = estimate(col);
      mean.push_back(e.mean), err.push_back(e.error);
    }
    long below = 0, above = 0;
    for (size_t s = 0; s < hist.below.size(); ++s) below += hist.below[s], above += hist.above[s];
    scalars["closed_below_vf_min"] = below, scalars["closed_above_vf_max"] = above;
    std::ostringstream csv;
    csv << "# " << cli.command_line() << "\n# " << scalars.dump() << "\n"
        << "# P(v_f) = count / (N dv) per selected particle, log bins; errors: standard errors over samples\n"
        << "v_lo,v_hi,v,density,density_err\n";
    for (size_t b = 0; b < hist.lo.size(); ++b)
      csv << num(hist.lo[b]) << "," << num(hist.hi[b]) << "," << num(std::sqrt(hist.lo[b] * hist.hi[b])) << ","
          << num(mean[b]) << "," << num(err[b]) << "\n";
    std::string text = csv.str();
    if (format == "json") {
      json j = scalars;
      j["bins"] = {{"v_lo", hist.lo}, {"v_hi", hist.hi}, {"density", mean}, {"density_err", err}};
      j["per_frame"] = per_frame;
      text = j.dump(1) + "\n";
    }
    json error{{"measure", "max relative |s_f + dv_f/dsigma| / s_f (one-sided second-order difference, step 1e-4 of the cavity size)"},
               {"value", check_error}, {"checked", checked}, {"diameter_scale_min", scale_min}};
    json work{{"files", inputs.size()}, {"samples", hist.density.size()}, {"particles", particles},
              {"closed", closed}, {"open", open}, {"compute_s", compute_s},
              {"cells_per_cavity", closed ? (double)cells / (double)closed : 0.0}};
    if (particle_out) {
      if (cli.has("table")) write_output(cli.str("table"), text.data(), text.size(), false);
      run.stamp(out_data, &out_data, json{{"work", work}, {"error", error}, {"diameter_scale", scale_min}});
      write_particles(out_path, out_data, format == "xyz" ? Format::extxyz : Format::h5md);
    } else {
      write_output(out_path, text.data(), text.size(), false);
    }
    run.summary(work, error);
  });
}
