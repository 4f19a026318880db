// The free-volume survey of a set of particle files (freevol's analysis): every used frame
// (the last of each file, or all) through analyse_free_volumes, with the frame's exclusion
// diameter scale (frame_diameter_scale) and the translated copy that measures rounding, and
// what the frames add up to: the log-binned P(v_f) with one sample per frame, the per-frame
// rows, the means over frames of the scalars (phi, closed fraction, <v_f>, <s_f>,
// <s_f/v_f>, the geometric pressure), the two error measures and the work done.
//
// The survey only reads and sums; the tool decides what to write and whether an inaccurate
// result is refused.
#pragma once
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "free_volume.hpp"
#include "particles.hpp"
#include "table.hpp"

namespace sj {

struct FreeVolumeSurveySettings {
  FreeVolumeRequest request;             // max_extent; diameter_scale is chosen per frame
  double diameter_scale = 0;             // > 0: this scale in every frame; 0: frame_diameter_scale's
  bool refuse_overlaps = false;          // overlapping spheres: DataError instead of shrinking
  std::optional<std::string> selection;  // --select text; none: every particle
  bool all_frames = false;               // every frame of each file, else its last
  long checks = 8;                       // cavities per frame checked against -dv_f/dsigma
  double max_error = 1e-2;               // the largest error measure still called ok
  double vf_min = 1e-27, vf_max = 1;     // the log bins of v_f
  long per_decade = 4;
};

class FreeVolumeSurvey {
 public:
  // UsageError for bins VolumeHistogram refuses.
  explicit FreeVolumeSurvey(const FreeVolumeSurveySettings& settings);

  // Adds the used frames of `data` (read from `where`, the name messages and rows give).
  // With `store_per_particle`, every frame of `data` gets the scalars free_volume and
  // free_surface (NaN in unused frames, for unselected particles, inf for open cavities).
  void add(ParticleData& data, const std::string& where, bool store_per_particle);

  // Counts and the mean over frames (with its standard error) of every per-frame scalar.
  json scalars() const;
  // P(v_f) = count / (N dv) per bin, mean and standard error over frames; comments: the
  // command line and scalars().
  Table table(const std::string& command_line) const;
  // scalars() with the bins and the per-frame rows (freevol's JSON output).
  json document() const;
  // The error record: the derivative check and the translation measure, with max_error.
  json error() const;
  // The work record: counts, compute time, power cells per closed cavity.
  json work() const;
  // Either error measure above max_error (or NaN).
  bool inaccurate() const;
  double worst_error() const;
  // Where the worst error measure was found: "FILE frame K particle I (the s_f check)".
  std::string worst_where() const;
  double diameter_scale_min() const { return scale_min_; }

 private:
  void add_frame(const ParticleData& data, size_t k, const std::vector<int>& selection, const std::string& where,
                 std::vector<double>& vf, std::vector<double>& sf);

  FreeVolumeSurveySettings settings_;
  VolumeHistogram hist_;
  std::map<std::string, std::vector<double>> values_;  // per-frame scalars, by name
  json per_frame_ = json::array();
  size_t files_ = 0;
  // Where a maximum of an error measure sits: the file, the frame and the particle.
  struct Place {
    std::string file;
    long frame = -1;
    int particle = -1;
    json to_json() const;
  };
  long closed_ = 0, open_ = 0, particles_ = 0, cells_ = 0, checked_ = 0, at_transition_ = 0, unresolved_ = 0;
  double check_error_ = 0, translation_error_ = 0, scale_min_ = 1, compute_s_ = 0;
  Place check_worst_, translation_worst_;
};

}  // namespace sj
