#include "free_volume_survey.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>

#include "stats.hpp"

namespace sj {

namespace {

// The per-frame scalars, in the order of the table's comment and the document.
const std::vector<std::string> kFrameScalars = {"phi",      "closed_fraction", "mean_v_f",
                                                "mean_s_f", "mean_s_over_v",   "eos_geometric"};

// The translation of the configuration whose v_f measures rounding: a non-round fraction of
// every box vector, so no centre keeps its rounding.
const Vec3 kTranslation(0.3183098861837907, 0.5772156649015329, 0.1415926535897932);

}  // namespace

FreeVolumeSurvey::FreeVolumeSurvey(const FreeVolumeSurveySettings& settings)
    : settings_(settings), hist_(settings.vf_min, settings.vf_max, settings.per_decade) {}

void FreeVolumeSurvey::add(ParticleData& data, const std::string& where, bool store_per_particle) {
  const int n = (int)data.size();
  std::vector<int> selection((size_t)n);
  std::iota(selection.begin(), selection.end(), 0);
  if (settings_.selection) selection = parse_selection(*settings_.selection, n);
  const size_t first = settings_.all_frames ? 0 : data.frames.size() - 1;
  for (size_t k = 0; k < data.frames.size(); ++k) {
    std::vector<double> vf((size_t)n, NAN), sf((size_t)n, NAN);
    if (k >= first) add_frame(data, k, selection, where, vf, sf);
    if (store_per_particle) data.frames[k].scalars["free_volume"] = vf, data.frames[k].scalars["free_surface"] = sf;
  }
  ++files_;
}

// One frame: its cavities into vf, sf (by particle), its sample into the histogram, its row.
void FreeVolumeSurvey::add_frame(const ParticleData& data, size_t k, const std::vector<int>& selection,
                                 const std::string& where, std::vector<double>& vf, std::vector<double>& sf) {
  const Frame& f = data.frames[k];
  const int n = (int)data.size();
  const double d_lo = *std::min_element(data.diameter.begin(), data.diameter.end());
  const double d_hi = *std::max_element(data.diameter.begin(), data.diameter.end());
  const auto t0 = std::chrono::steady_clock::now();
  FreeVolumeRequest req = settings_.request;
  req.diameter_scale = frame_diameter_scale(closest_pair_ratio(f.box, f.position, data.diameter),
                                            settings_.diameter_scale, settings_.refuse_overlaps, where);
  scale_min_ = std::min(scale_min_, req.diameter_scale);
  FreeVolumeCalculator calc(f.box, f.position, data.diameter, req, where);
  Positions moved = f.position;  // the same packing, other roundings
  for (Vec3& x : moved) x = f.box.wrap(x + f.box.cartesian(kTranslation));
  FreeVolumeCalculator calc_moved(f.box, moved, data.diameter, req, where);
  const FreeVolumeFrame fr =
      analyse_free_volumes(calc, selection, settings_.checks, req.diameter_scale * d_hi, &calc_moved);
  if (fr.translation_worst >= 0 && !std::isnan(translation_error_) && !(fr.translation_error <= translation_error_))
    translation_error_ = fr.translation_error, translation_worst_ = {where, (long)k, fr.translation_worst};
  for (size_t q = 0; q < selection.size(); ++q)
    vf[(size_t)selection[q]] = fr.cavities[q].volume, sf[(size_t)selection[q]] = fr.cavities[q].surface;
  if (fr.check_worst >= 0 && !std::isnan(check_error_) && !(fr.check_error <= check_error_))
    check_error_ = fr.check_error, check_worst_ = {where, (long)k, fr.check_worst};
  checked_ += fr.checked, cells_ += fr.cells, at_transition_ += fr.at_transition, unresolved_ += fr.unresolved;
  compute_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  hist_.add_sample(fr.cavities);

  const long m = (long)selection.size();
  closed_ += fr.closed, open_ += m - fr.closed, particles_ += m;
  const double sigma = d_lo == d_hi ? d_hi * req.diameter_scale : NAN;  // equal spheres only
  const double v[] = {packing_fraction(data.diameter, f.box),
                      (double)fr.closed / (double)m,
                      fr.mean_volume,
                      fr.mean_surface,
                      fr.closed && sigma > 0 ? fr.mean_ratio / sigma : NAN,
                      sigma > 0 ? 1 + fr.mean_ratio / 6 : NAN};
  json row{{"file", where},
           {"frame", k},
           {"n", n},
           {"selected", m},
           {"closed", fr.closed},
           {"open", m - fr.closed},
           {"diameter_scale", req.diameter_scale}};
  for (size_t q = 0; q < kFrameScalars.size(); ++q)
    values_[kFrameScalars[q]].push_back(v[q]), row[kFrameScalars[q]] = v[q];
  per_frame_.push_back(row);
}

json FreeVolumeSurvey::scalars() const {
  const double max_extent = settings_.request.max_extent;
  json s{{"files", files_},
         {"samples", hist_.density.size()},
         {"particles", particles_},
         {"closed", closed_},
         {"open", open_},
         {"diameter_scale_min", scale_min_},
         {"max_extent", max_extent > 0 ? json(max_extent) : json("half the smallest box width")}};
  for (const std::string& name : kFrameScalars) {
    const auto it = values_.find(name);
    const Estimate e = estimate(it == values_.end() ? std::vector<double>() : it->second);
    s[name] = e.mean, s[name + "_err"] = e.error;
  }
  s["closed_below_vf_min"] = hist_.total_below(), s["closed_above_vf_max"] = hist_.total_above();
  return s;
}

Table FreeVolumeSurvey::table(const std::string& command_line) const {
  const std::vector<Estimate> bins = hist_.mean_density();
  Table table({"v_lo", "v_hi", "v", "density", "density_err"});
  table.comment(command_line).comment(scalars().dump());
  table.comment("P(v_f) = count / (N dv) per selected particle, log bins; errors: standard errors over samples");
  for (size_t b = 0; b < hist_.lo.size(); ++b)
    table.row({hist_.lo[b], hist_.hi[b], std::sqrt(hist_.lo[b] * hist_.hi[b]), bins[b].mean, bins[b].error});
  return table;
}

json FreeVolumeSurvey::document() const {
  std::vector<double> mean, err;
  for (const Estimate& e : hist_.mean_density()) mean.push_back(e.mean), err.push_back(e.error);
  json d = scalars();
  d["bins"] = {{"v_lo", hist_.lo}, {"v_hi", hist_.hi}, {"density", mean}, {"density_err", err}};
  d["per_frame"] = per_frame_;
  return d;
}

json FreeVolumeSurvey::Place::to_json() const {
  if (particle < 0) return nullptr;
  return {{"file", file}, {"frame", frame}, {"particle", particle}};
}

json FreeVolumeSurvey::error() const {
  return {{"measure",
           "max relative |s_f + dv_f/dsigma| / s_f (one-sided second-order difference in every exclusion "
           "radius, step 1e-4 of the cavity size, or 1e-5 .. 1e-8 where a larger one crosses a change of "
           "the cavity's topology)"},
          {"value", check_error_},
          {"checked", checked_},
          {"worst", check_worst_.to_json()},
          {"at_transition", at_transition_},
          {"at_transition_meaning",
           "cavities with a window that opens within every step tried (v_f jumps there): "
           "exact at the requested radius, not checked"},
          {"unresolved", unresolved_},
          {"translation", translation_error_},
          {"translation_worst", translation_worst_.to_json()},
          {"translation_measure", "max relative change of v_f when the configuration is translated (rounding)"},
          {"max_error", settings_.max_error},
          {"diameter_scale_min", scale_min_}};
}

std::string FreeVolumeSurvey::worst_where() const {
  const bool check = !(check_error_ <= translation_error_);
  const Place& p = check ? check_worst_ : translation_worst_;
  if (p.particle < 0) return "";
  return p.file + " frame " + std::to_string(p.frame) + " particle " + std::to_string(p.particle) +
         (check ? " (the s_f = -dv_f/dsigma check)" : " (the translation check)");
}

json FreeVolumeSurvey::work() const {
  return {{"files", files_},
          {"samples", hist_.density.size()},
          {"particles", particles_},
          {"closed", closed_},
          {"open", open_},
          {"compute_s", compute_s_},
          {"cells_per_cavity", closed_ ? (double)cells_ / (double)closed_ : 0.0}};
}

// A result above the error bound is never called ok (a NaN measure is not below it either).
bool FreeVolumeSurvey::inaccurate() const {
  return !(check_error_ <= settings_.max_error) || !(translation_error_ <= settings_.max_error);
}

double FreeVolumeSurvey::worst_error() const { return std::max(check_error_, translation_error_); }

}  // namespace sj
