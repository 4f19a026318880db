// What ls-compress and gen-hs write of their results (lib/ls_report, lib/fluid_report): the
// output files' contents and the summaries' error records, reached without running a tool.
#include <gtest/gtest.h>

#include "fluid_report.hpp"
#include "ls_report.hpp"

using namespace sj;

TEST(LsReport, UnitDiameterScalesLengthsKeepsTheStrainAndTheGaps) {
  LsResult r;
  r.box = Box(4, 4, 4, 0, 1.0, 0);
  ASSERT_TRUE(r.box.attach_shear_strain(1.25));  // tilt 1 = 0.25 lz, one flip behind
  r.position = {Vec3(1, 1, 1), Vec3(2.9, 1, 1)};
  r.velocity = {Vec3(1, 0, 0), Vec3(-1, 0, 0)};
  r.diameter = {1.8, 2.2};  // mean 2
  r.collisions = 40;
  r.sim_time = 0.5;
  r.contact_list = {Contact{0, 1, Int3::Zero(), Vec3(1, 0, 0), -0.1}};
  const LsOutput plain = ls_output(r, false, false);
  EXPECT_EQ(plain.length_unit, 1);
  EXPECT_EQ(plain.data.diameter, r.diameter);
  EXPECT_TRUE(plain.data.last().velocity.empty());  // only when asked
  EXPECT_EQ(plain.data.last().step, 40);
  const LsOutput o = ls_output(r, true, true);
  EXPECT_DOUBLE_EQ(o.length_unit, 2);
  const Frame& f = o.data.last();
  EXPECT_DOUBLE_EQ(f.box.lx(), 2);
  EXPECT_DOUBLE_EQ(f.box.xz(), 0.5);
  EXPECT_DOUBLE_EQ(f.box.shear_strain(), 1.25);
  EXPECT_DOUBLE_EQ(f.position[1][0], 1.45);
  EXPECT_DOUBLE_EQ(o.data.diameter[0], 0.9);
  EXPECT_DOUBLE_EQ(o.data.contacts.data.at("gap")[0], -0.05);
  EXPECT_EQ(o.data.contacts.pairs.size(), 1u);
  EXPECT_EQ(f.velocity.size(), 2u);
  EXPECT_EQ(ls_trace_csv(r), "cycle,collisions,time,wall_s,phi,reduced_pressure,relative_growth\n");
}

TEST(LsReport, TheErrorRecordIsTheEquationOfStateAtRateZero) {
  LsResult r;
  r.pressure.mean = 13.0;
  r.pressure.error = 0.1;
  r.pressure.samples = 20;
  LsRequest req;
  req.rate = 0;
  const json e = ls_error_json(r, req);
  EXPECT_EQ(e["reduced_pressure_mean"], 13.0);
  EXPECT_EQ(e["pressure_blocks"], 20);
  req.rate = 0.01;
  EXPECT_FALSE(ls_error_json(r, req).contains("reduced_pressure_mean"));
}

TEST(FluidReport, ThePressureIsWrittenWithItsErrorAndBesideCarnahanStarling) {
  FluidResult r;
  r.box = Box::cubic(5);
  r.position = {Vec3(1, 1, 1)};
  r.diameter = {1};
  r.sweeps_total = 300;
  EXPECT_TRUE(fluid_output(r).observables.empty());
  EXPECT_EQ(fluid_error_json(r, 0.45)["measure"], "none (no production sweeps)");
  r.pressure = PressureReport{};
  r.pressure->reduced_pressure = 13.0;
  r.pressure->error = 0.1;
  const ParticleData out = fluid_output(r);
  const Series& p = out.observables.at("reduced_pressure");
  EXPECT_EQ(p.width, 2);
  EXPECT_EQ(p.value, (std::vector<double>{13.0, 0.1}));
  EXPECT_EQ(p.step, (std::vector<int64_t>{300}));
  EXPECT_EQ(out.last().step, 300);
  EXPECT_DOUBLE_EQ(fluid_error_json(r, 0.45)["carnahan_starling"].get<double>(), carnahan_starling(0.45));
  EXPECT_EQ(fluid_work_json(r, 0.45, 7)["seed"], 7);
}
