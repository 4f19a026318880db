// The bookkeeping of aqs-shear runs (lib/aqs_run): step counts computed once and refused
// when they cannot be run, --resume taking exactly the physics options from the file, the
// state record, and the option table of the command line (physics marking, aliases).
#include <gtest/gtest.h>

#include "aqs_run.hpp"
#include "cli.hpp"
#include "errors.hpp"

using namespace sj;

TEST(AqsRun, StrainStepsAreWholeStepsAndImpossibleCountsAreRefused) {
  EXPECT_EQ(strain_steps(1, 5e-5), 20000);
  EXPECT_EQ(strain_steps(0, 5e-5), 0);
  EXPECT_EQ(strain_steps(1e-8, 5e-12), 2000);
  // 1e15 / 5e-5 overflows a long: refused with the numbers, never 0 steps reported ok.
  try {
    strain_steps(1e15, 5e-5);
    FAIL() << "1e15 strain accepted";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("--strain 1e+15"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("2e+19 steps"), std::string::npos) << e.what();
  }
  EXPECT_THROW(strain_steps(1e12, 5e-5), UsageError);
  EXPECT_NO_THROW(strain_steps(5e4, 5e-5));  // 1e9 steps: the limit itself
  // A positive strain below half a step would take no step at all.
  EXPECT_THROW(strain_steps(1e-6, 5e-5), UsageError);
  EXPECT_EQ(snapshot_stride(0, 5e-5), 0);
  EXPECT_EQ(snapshot_stride(0.01, 5e-5), 200);
  EXPECT_EQ(snapshot_stride(1e-9, 5e-5), 1);
  EXPECT_GT(snapshot_stride(1e300, 5e-5), 1000000000L);  // no overflow: beyond any run
}

namespace {

// An interrupted aqs-shear output: one frame, a provenance record with options and state.
ParticleData interrupted(bool complete) {
  ParticleData d;
  d.diameter = {1, 1};
  Frame f;
  f.box = Box::cubic(3);
  f.position = {Vec3(0, 0, 0), Vec3(1.5, 0, 0)};
  d.frames = {f, f};
  d.source = "part.h5";
  d.provenance = json::array(
      {json{{"tool", "gen-hs"}},
       json{{"tool", "aqs-shear"},
            {"options", {{"dgamma", "1e-4"}, {"threads", "2"}, {"max-iterations", "5"}, {"checkpoint-every", "7"}}},
            {"result", {{"state", aqs_state(complete, "signal", 10, 40, 0.5, 0.501)}}}}});
  return d;
}

const json kGiven = {{"dgamma", "5e-5"}, {"threads", "1"}, {"max-iterations", "200000"}, {"checkpoint-every", "300"}};
const std::vector<std::string> kPhysics = {"dgamma", "threads", "snapshot-from"};

}  // namespace

TEST(AqsRun, ResumeTakesExactlyThePhysicsOptionsFromTheFile) {
  const auto none = [](const std::string&) { return false; };
  const AqsRunStart st = aqs_run_start(interrupted(false), true, kGiven, kPhysics, none);
  EXPECT_TRUE(st.resumed);
  EXPECT_EQ(st.options["dgamma"], "1e-4");             // physics: from the file
  EXPECT_EQ(st.options["threads"], "2");               // physics: from the file
  EXPECT_EQ(st.options["checkpoint-every"], "300");    // not physics: this run's
  EXPECT_EQ(st.options["max-iterations"], "5");        // kept unless given again
  EXPECT_FALSE(st.options.contains("snapshot-from"));  // not in either: not invented
  EXPECT_EQ(st.step0, 10);
  EXPECT_DOUBLE_EQ(st.strain0, 0.5);
  EXPECT_EQ(st.base.frames.size(), 1u);      // the checkpoint frame is dropped
  EXPECT_EQ(st.base.provenance.size(), 1u);  // so is the interrupted run's record
  AqsRunSettings s;
  s.strain = 1, s.dgamma = 1e-4;
  EXPECT_EQ(st.chain_steps(s), 40);  // the stored count, not strain / dgamma
  // The record of the resumed run carries the chain's physics options.
  json rec = kGiven;
  restore_physics_options(rec, st, kPhysics);
  EXPECT_EQ(rec["dgamma"], "1e-4");
  EXPECT_EQ(rec["checkpoint-every"], "300");

  const auto max_it = [](const std::string& k) { return k == "max-iterations"; };
  EXPECT_EQ(aqs_run_start(interrupted(false), true, kGiven, kPhysics, max_it).options["max-iterations"], "200000");
  const auto dgamma = [](const std::string& k) { return k == "dgamma"; };
  EXPECT_THROW(aqs_run_start(interrupted(false), true, kGiven, kPhysics, dgamma), UsageError);
  EXPECT_THROW(aqs_run_start(interrupted(true), true, kGiven, kPhysics, none), NotDoneError);
  ParticleData foreign = interrupted(false);
  foreign.provenance.erase(1);
  EXPECT_THROW(aqs_run_start(foreign, true, kGiven, kPhysics, none), DataError);
  // A fresh start keeps the given options and drops frames, observables and contacts.
  const AqsRunStart fresh = aqs_run_start(interrupted(false), false, kGiven, kPhysics, none);
  EXPECT_FALSE(fresh.resumed);
  EXPECT_EQ(fresh.options, kGiven);
  EXPECT_TRUE(fresh.base.frames.empty());
}

TEST(AqsRun, SettingsRefuseValuesOutOfRangeNamingTheOption) {
  json v = {{"dgamma", "5e-5"},
            {"strain", "1"},
            {"eps", "1"},
            {"skin", "0.05"},
            {"threads", "1"},
            {"record-every-steps", "1"},
            {"snapshot-every", "0"},
            {"snapshot-from", "0"},
            {"until-steady", false},
            {"contacts", ""},
            {"contact-forces", "relaxed"},
            {"tol", "1e-5"},
            {"min", "cg"},
            {"ftol", "1e-10"},
            {"max-iterations", "200000"},
            {"fire-dt", "0.1"},
            {"line-tol", "0.1"},
            {"fire-dt-max", "1"},
            {"steady-window", "0.25"},
            {"steady-passes", "2"}};
  const AqsRunSettings s = aqs_run_settings(v);
  EXPECT_DOUBLE_EQ(s.aqs.dgamma, 5e-5);
  EXPECT_EQ(s.contacts_tol, -1);
  EXPECT_TRUE(s.contacts_relaxed);
  EXPECT_EQ(s.aqs.min.max_iterations, 200000);
  v["dgamma"] = 1e-4;  // numbers (older records) are read too
  EXPECT_DOUBLE_EQ(aqs_run_settings(v).dgamma, 1e-4);
  for (const auto& [k, bad] : std::vector<std::pair<std::string, std::string>>{{"strain", "-1"},
                                                                               {"tol", "0.5"},
                                                                               {"threads", "0"},
                                                                               {"skin", "2"},
                                                                               {"ftol", "nan"},
                                                                               {"eps", "x"},
                                                                               {"contact-forces", "both"}}) {
    json w = v;
    w[k] = bad;
    try {
      aqs_run_settings(w);
      FAIL() << k << " " << bad << " accepted";
    } catch (const UsageError& e) {
      EXPECT_NE(std::string(e.what()).find("--" + k), std::string::npos) << e.what();
    }
  }
}

TEST(AqsRun, RecordedColumnsAndRowAgree) {
  AqsStep st;
  st.after.geometric = 3;
  const std::vector<double> r = aqs_row(st, 2);
  ASSERT_EQ(r.size(), aqs_columns().size());
  EXPECT_DOUBLE_EQ(r[aqs_column("contact_number_geometric")], 3.0);
  EXPECT_THROW(aqs_column("no_such_column"), InternalError);
}

namespace {
std::vector<char*> argv_of(std::vector<std::string>& args) {
  std::vector<char*> v;
  for (auto& a : args) v.push_back(a.data());
  return v;
}
}  // namespace

TEST(CliTable, PhysicsMarkingAliasesAndDoubleDeclarations) {
  Cli cli("t", "", "");
  cli.physics_option("dgamma", "DG", "5e-5", "step")
      .option("checkpoint-every", "S", "300", "")
      .physics_flag("until-steady", "")
      .alias("strain-step", "dgamma");
  EXPECT_EQ(cli.physics_options(), (std::vector<std::string>{"dgamma", "until-steady"}));
  std::vector<std::string> args = {"t", "--strain-step", "1e-3"};
  std::vector<char*> argv = argv_of(args);
  ASSERT_TRUE(cli.parse((int)argv.size(), argv.data()));
  EXPECT_TRUE(cli.has("dgamma"));
  EXPECT_DOUBLE_EQ(cli.real("dgamma"), 1e-3);
  EXPECT_EQ(cli.effective()["dgamma"], "1e-3");  // recorded under its one name
  // Declaring a name twice, or an alias of nothing, fails when the table is built.
  EXPECT_THROW(Cli("t", "", "").option("a", "", "", "").option("a", "", "", ""), InternalError);
  EXPECT_THROW(Cli("t", "", "").option("a", "", "", "").alias("a", "a"), InternalError);
  EXPECT_THROW(Cli("t", "", "").alias("b", "nothing"), InternalError);
  EXPECT_THROW(Cli("t", "", "").option("x", "", "", "", 'h'), InternalError);  // -h is --help's
  // Looking up a name that was never declared is an internal error, not a silent default.
  EXPECT_THROW(cli.has("dgama"), InternalError);
}

// The recorder keeps every record_every-th step as a row but sums the minimiser's work and
// keeps the worst residual over every step; the snapshot schedule stores every stride-th
// step from snapshot_from on, never the final step (the output's last frame).
TEST(AqsRun, RecorderRowsWorkAndSnapshotSchedule) {
  AqsRunSettings s;
  s.record_every = 2, s.dgamma = 0.01, s.snapshot_every = 0.03, s.snapshot_from = 0.05;
  ParticleData base;
  AqsRecorder rec(base, s, 0, false, 10);
  for (long k = 0; k <= 5; ++k) {
    AqsStep st;
    st.step = k, st.strain = 0.01 * (double)k;
    st.min.evaluations = 10 + k, st.min.iterations = 1, st.min.residual = k == 3 ? 5e-11 : 1e-12;
    rec.add(st);
  }
  EXPECT_EQ(base.observables.at(aqs_columns()[0]).size(), 3u);  // steps 0, 2, 4
  EXPECT_EQ(rec.evaluations, 10 + 11 + 12 + 13 + 14 + 15);
  EXPECT_EQ(rec.worst_step, 3);
  EXPECT_DOUBLE_EQ(rec.error_json(s)["max_residual"].get<double>(), 5e-11);
  SnapshotSchedule snaps(s, 0);
  std::vector<long> stored;
  for (long k = 1; k <= 12; ++k)
    if (snaps.due(k, 12)) stored.push_back(k);
  EXPECT_EQ(stored, (std::vector<long>{6, 9}));  // 3 is before strain 0.05, 12 is the final step
}
