// The free-volume survey (lib/free_volume_survey, freevol's analysis) on FCC crystals, where
// every sphere has the same cavity: per-frame rows and means against the calculator's own
// cavity, a translated frame giving the same row, the histogram of two identical frames
// against one, the frame choice, the selection, per-particle output and the error verdict.
#include <gtest/gtest.h>

#include <cmath>

#include "free_volume_survey.hpp"
#include "lattices.hpp"

using namespace sj;

namespace {

// FCC with nearest-neighbour distance r_nn (unit diameters), 2^3 cubic cells: 32 spheres.
ParticleData fcc_file(double r_nn, int frames) {
  const double a = r_nn * std::sqrt(2.0);
  const fixtures::Lattice l =
      fixtures::crystal({a, a, a}, {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}}, 2, 2, 2);
  ParticleData data;
  data.diameter = l.diameter;
  for (int k = 0; k < frames; ++k) {
    Frame f;
    f.box = l.box, f.position = l.pos;
    data.frames.push_back(f);
  }
  return data;
}

FreeVolumeSurveySettings settings(bool all_frames) {
  FreeVolumeSurveySettings s;
  s.all_frames = all_frames;
  s.checks = 4;
  s.vf_min = 1e-12, s.vf_max = 1, s.per_decade = 4;
  return s;
}

// The single FCC cavity, from the calculator directly.
Cavity fcc_cavity(const ParticleData& d) {
  FreeVolumeCalculator calc(d.frames[0].box, d.frames[0].position, d.diameter, {});
  return calc.cavity(0);
}

}  // namespace

TEST(FreeVolumeSurvey, FccRowsAndMeansAreTheCrystalsOneCavity) {
  ParticleData d = fcc_file(1.05, 2);
  // Frame 1: the same crystal translated by a non-round vector (other roundings, same cavities).
  for (Vec3& x : d.frames[1].position) x = d.frames[1].box.wrap(x + Vec3(0.123, 0.456, 0.789));
  const Cavity cav = fcc_cavity(d);
  ASSERT_EQ(cav.status, CavityStatus::closed);
  FreeVolumeSurvey survey(settings(true));
  survey.add(d, "fcc", true);

  const json doc = survey.document();
  ASSERT_EQ(doc["per_frame"].size(), 2u);
  const double phi = 32 * M_PI / 6 / d.frames[0].box.volume();
  for (const json& row : doc["per_frame"]) {
    EXPECT_EQ(row["file"], "fcc");
    EXPECT_EQ(row["n"], 32);
    EXPECT_EQ(row["selected"], 32);
    EXPECT_EQ(row["closed"], 32);
    EXPECT_EQ(row["open"], 0);
    EXPECT_EQ(row["diameter_scale"], 1.0);  // no overlaps: the exclusion diameter is sigma
    EXPECT_EQ(row["closed_fraction"], 1.0);
    EXPECT_NEAR(row["phi"].get<double>(), phi, 1e-15);
    EXPECT_NEAR(row["mean_v_f"].get<double>() / cav.volume, 1, 1e-9);
    EXPECT_NEAR(row["mean_s_f"].get<double>() / cav.surface, 1, 1e-9);
    // Equal spheres, sigma = 1: <s_f/v_f> and the geometric pressure 1 + (sigma/6) <s_f/v_f>.
    EXPECT_NEAR(row["mean_s_over_v"].get<double>() / (cav.surface / cav.volume), 1, 1e-9);
    EXPECT_NEAR(row["eos_geometric"].get<double>() / (1 + cav.surface / cav.volume / 6), 1, 1e-9);
  }
  EXPECT_EQ(doc["per_frame"][0]["frame"], 0);
  EXPECT_EQ(doc["per_frame"][1]["frame"], 1);

  EXPECT_EQ(doc["files"], 1);
  EXPECT_EQ(doc["samples"], 2);
  EXPECT_EQ(doc["particles"], 64);
  EXPECT_EQ(doc["closed"], 64);
  EXPECT_EQ(doc["open"], 0);
  EXPECT_NEAR(doc["mean_v_f"].get<double>() / cav.volume, 1, 1e-9);
  EXPECT_LT(doc["mean_v_f_err"].get<double>(), 1e-9 * cav.volume);  // the two frames agree

  // Every sphere in the bin holding v_f, in both frames: P = 1/dv there, no error bar.
  const std::vector<double> lo = doc["bins"]["v_lo"], hi = doc["bins"]["v_hi"];
  const std::vector<double> density = doc["bins"]["density"], err = doc["bins"]["density_err"];
  ASSERT_EQ(lo.size(), 48u);
  int filled = 0;
  for (size_t b = 0; b < lo.size(); ++b) {
    if (density[b] == 0) continue;
    ++filled;
    EXPECT_LE(lo[b], cav.volume);
    EXPECT_GT(hi[b], cav.volume);
    EXPECT_NEAR(density[b] * (hi[b] - lo[b]), 1, 1e-12);
    EXPECT_EQ(err[b], 0);
  }
  EXPECT_EQ(filled, 1);
  EXPECT_EQ(survey.table("cmd").rows(), lo.size());

  // Per particle, in both frames.
  for (const Frame& f : d.frames)
    for (int i = 0; i < 32; ++i) {
      EXPECT_NEAR(f.scalars.at("free_volume")[(size_t)i] / cav.volume, 1, 1e-9) << i;
      EXPECT_NEAR(f.scalars.at("free_surface")[(size_t)i] / cav.surface, 1, 1e-9) << i;
    }

  // The error record: 4 checked cavities per frame, s_f = -dv_f/dsigma, translation rounding.
  const json e = survey.error();
  EXPECT_EQ(e["checked"], 8);
  EXPECT_GT(e["value"].get<double>(), 0);
  EXPECT_LT(e["value"].get<double>(), 1e-5);
  EXPECT_LT(e["translation"].get<double>(), 1e-9);
  EXPECT_FALSE(survey.inaccurate());
  EXPECT_EQ(survey.worst_error(), std::max(e["value"].get<double>(), e["translation"].get<double>()));
  EXPECT_EQ(survey.work()["closed"], 64);
}

TEST(FreeVolumeSurvey, TwoIdenticalFramesGiveTheOneFramesRowsAndHistogram) {
  ParticleData one = fcc_file(1.1, 1), two = fcc_file(1.1, 2);
  FreeVolumeSurvey a(settings(true)), b(settings(true));
  a.add(one, "f", false), b.add(two, "f", false);
  const json da = a.document(), db = b.document();
  ASSERT_EQ(da["per_frame"].size(), 1u);
  ASSERT_EQ(db["per_frame"].size(), 2u);
  for (const char* key : {"phi", "closed", "mean_v_f", "mean_s_f", "mean_s_over_v", "eos_geometric"}) {
    EXPECT_EQ(db["per_frame"][0][key], da["per_frame"][0][key]) << key;  // bit for bit
    EXPECT_EQ(db["per_frame"][1][key], da["per_frame"][0][key]) << key;
    if (std::string(key) != "closed") {
      EXPECT_EQ(db[key], da[key]) << key;  // the mean over frames
    }
  }
  EXPECT_EQ(db["closed"], 64);  // counts add up
  EXPECT_EQ(db["mean_v_f_err"], 0.0);
  EXPECT_EQ(db["bins"]["density"], da["bins"]["density"]);
  EXPECT_EQ(da["samples"], 1);
  EXPECT_EQ(db["samples"], 2);
  EXPECT_TRUE(one.frames[0].scalars.empty());  // no per-particle output asked for
}

TEST(FreeVolumeSurvey, LastFrameOnlySelectionAndTheErrorBound) {
  ParticleData d = fcc_file(1.05, 3);
  FreeVolumeSurveySettings s = settings(false);
  s.selection = "0-3,10";
  FreeVolumeSurvey survey(s);
  survey.add(d, "f", true);
  const json doc = survey.document();
  ASSERT_EQ(doc["per_frame"].size(), 1u);
  EXPECT_EQ(doc["per_frame"][0]["frame"], 2);
  EXPECT_EQ(doc["per_frame"][0]["selected"], 5);
  EXPECT_EQ(doc["particles"], 5);
  // Unused frames and unselected spheres: NaN.
  EXPECT_TRUE(std::isnan(d.frames[0].scalars.at("free_volume")[0]));
  EXPECT_TRUE(std::isnan(d.frames[2].scalars.at("free_volume")[4]));
  EXPECT_FALSE(std::isnan(d.frames[2].scalars.at("free_volume")[10]));

  // The same result judged against a bound below its error measure.
  s.max_error = 1e-300;
  FreeVolumeSurvey strict(s);
  strict.add(d, "f", false);
  EXPECT_TRUE(strict.inaccurate());
  EXPECT_EQ(strict.error()["max_error"], 1e-300);
}
