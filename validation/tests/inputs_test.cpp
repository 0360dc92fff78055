// What the validation reads: reference curve files, the [validation] plan, a run folder's files.
#include <gtest/gtest.h>

#include <filesystem>
#include <cmath>
#include <fstream>
#include <sstream>

#include "core/case_file.hpp"
#include "core/error.hpp"
#include "validation/src/curve_file.hpp"
#include "validation/src/plan.hpp"
#include "validation/src/run_folder.hpp"

using namespace mpsfem;
using namespace mpsfem::validation;
namespace fs = std::filesystem;

namespace {

// In a folder of the running test's own: ctest runs the tests of this file in parallel.
fs::path write(const std::string& name, const std::string& text) {
  const fs::path dir = fs::path(testing::TempDir()) / ("mpsfem_inputs_" + std::string(testing::UnitTest::GetInstance()->current_test_info()->name()));
  fs::create_directories(dir);
  const fs::path p = dir / name;
  std::ofstream(p) << text;
  return p;
}

// The InputError message of f(), or "" when it does not throw one.
template <class F>
std::string input_error(F f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TimeSeries curve(const fs::path& p) { return read_curve(p.string(), 0, 1, 1.0, 1.0); }

Plan plan_of(const std::string& validation_toml) {
  const auto p = write("plan_case.toml", "[validation]\n" + validation_toml);
  auto cf = CaseFile::load(p, "", {});
  auto plan = Plan::read(cf->root().section("validation"));
  cf->check_all_read();
  return plan;
}

const std::string metric_p = R"(
[validation.references.exp]
kind = "curve"
file = "x.csv"
[validation.metrics.p]
kind = "max"
probe = "x"
why = "test"
)";

}  // namespace

TEST(ValidationCurveFile, ReadsWhitespaceColumnsWithTrailingTabsAndCsvWithHeader) {
  const auto ws = curve(write("ws.txt", "0.0 1.0\t\n0.5\t2.0 \n# a comment\n1.0  3.0\t\n"));
  EXPECT_EQ(ws.t, (std::vector<double>{0.0, 0.5, 1.0}));
  EXPECT_EQ(ws.y, (std::vector<double>{1.0, 2.0, 3.0}));
  const auto csv = curve(write("h.csv", "\"time\",\"value\"\n0.1, 5\r\n0.2, 6\r\n"));
  EXPECT_EQ(csv.t, (std::vector<double>{0.1, 0.2}));
  EXPECT_EQ(csv.y, (std::vector<double>{5.0, 6.0}));
  // Columns and scales: the third column, times in t* = t sqrt(g/H), values x 2.
  const auto c = read_curve(write("cols.csv", "t,a,b\n1,0,10\n2,0,20\n").string(), 0, 2, 0.5, 2.0);
  EXPECT_EQ(c.t, (std::vector<double>{0.5, 1.0}));
  EXPECT_EQ(c.y, (std::vector<double>{20.0, 40.0}));
}

TEST(ValidationCurveFile, ZeroAtStartSubtractsTheFirstRowAfterScaling) {
  ReferenceSpec spec;
  spec.value_scale = 10.0;
  const auto p = write("offset.txt", "0 0.2\n1 0.5\n2 0.1\n");  // a digitization starting at 0.2, not 0
  EXPECT_EQ(read_reference_curve(p.string(), spec).y, (std::vector<double>{2.0, 5.0, 1.0}));
  spec.zero_at_start = true;
  const auto z = read_reference_curve(p.string(), spec).y;
  ASSERT_EQ(z.size(), 3u);
  EXPECT_DOUBLE_EQ(z[0], 0.0);
  EXPECT_DOUBLE_EQ(z[1], 3.0);
  EXPECT_DOUBLE_EQ(z[2], -1.0);
}

TEST(ValidationCurveFile, RejectsBrokenFilesNamingFileAndLine) {
  EXPECT_NE(input_error([] { curve(write("text.csv", "time,value\nnone,here\n")); }).find("text.csv: reference file holds no data rows"),
            std::string::npos);
  EXPECT_NE(input_error([] { curve(write("one.csv", "0,1\n")); }).find("at least two"), std::string::npos);
  EXPECT_NE(input_error([] { curve(write("back.csv", "0,1\n0.2,1\n0.1,1\n")); }).find("back.csv:3: times must increase"),
            std::string::npos);
  EXPECT_NE(input_error([] { curve(write("same.csv", "0,1\n0,2\n")); }).find("same.csv:2: times must increase"),
            std::string::npos);
  EXPECT_NE(input_error([] { curve(write("nan.csv", "0,1\n1,nan\n")); }).find("nan.csv:2: value is not finite"),
            std::string::npos);
  EXPECT_NE(input_error([] { curve(write("short.csv", "0,1\n1\n")); }).find("short.csv:2: expected at least 2 columns"),
            std::string::npos);
  EXPECT_NE(input_error([] { curve(write("word.csv", "0,1\n1,abc\n")); }).find("word.csv:2: 'abc' is not a number"),
            std::string::npos);
  EXPECT_NE(input_error([] { curve(fs::path(testing::TempDir()) / "nope.csv"); }).find("missing or unreadable"),
            std::string::npos);
}

TEST(ValidationPlan, OldSlackKeyFailsAndPointsToRelativeSlack) {
  const std::string c = "[validation.convergence]\nparameter = \"x.y\"\nvalues = [1.0, 0.5]\nmetrics = [\"p\"]\nwhy = \"t\"\n";
  const auto old = input_error([&] { plan_of(metric_p + c + "slack = 0.01\n"); });
  EXPECT_NE(old.find("key 'validation.convergence.slack'"), std::string::npos) << old;
  EXPECT_NE(old.find("relative_slack"), std::string::npos) << old;
  // Also when the study is disabled (the ci tiers do so): the file must be renamed either way.
  EXPECT_NE(input_error([&] { plan_of(metric_p + c + "enabled = false\nslack = 0.01\n"); }).find("relative_slack"),
            std::string::npos);
  EXPECT_NE(input_error([&] { plan_of(metric_p + c); }).find("relative_slack': missing value (required)"), std::string::npos);
  EXPECT_NE(input_error([&] { plan_of(metric_p + c + "relative_slack = -0.1\n"); }).find("unphysical value"),
            std::string::npos);
  EXPECT_DOUBLE_EQ(plan_of(metric_p + c + "relative_slack = 0.1\n").convergence->relative_slack, 0.1);
}

TEST(ValidationPlan, NewKindsAndReferenceOptions) {
  const std::string refs = R"(
[validation.references.lo]
kind = "curve"
file = "lo.csv"
zero_at_start = true
[validation.references.hi]
kind = "curve"
file = "hi.csv"
[validation.references.v]
kind = "value"
value = 1.0
)";
  const std::string band =
      "[validation.metrics.band]\nkind = \"band_fraction\"\nprobe = \"x\"\nreference = \"lo\"\nrange = [0.9, 1.0]\nwhy = \"t\"\n";
  const auto plan = plan_of(refs + band + "reference_upper = \"hi\"\n" +
                            "[validation.metrics.t]\nkind = \"peak_time\"\nprobe = \"x\"\nwhy = \"t\"\n");
  ASSERT_EQ(plan.metrics.size(), 2u);
  EXPECT_EQ(plan.metrics[0].reference_upper, "hi");
  EXPECT_EQ(plan.metrics[1].reference, "");  // peak_time needs none
  EXPECT_TRUE(plan.reference("lo")->zero_at_start);
  EXPECT_FALSE(plan.reference("hi")->zero_at_start);
  EXPECT_NE(plan.metrics[0].definition().find("'lo' (lower) and 'hi' (upper)"), std::string::npos);
  EXPECT_NE(input_error([&] { plan_of(refs + band); }).find("band.reference_upper': missing value"), std::string::npos);
  EXPECT_NE(input_error([&] { plan_of(refs + band + "reference_upper = \"v\"\n"); }).find("needs a curve; 'v' is a value"),
            std::string::npos);
  EXPECT_NE(input_error([&] { plan_of(refs + band + "reference_upper = \"none\"\n"); }).find("no reference named 'none'"),
            std::string::npos);
  // reference_upper is band_fraction's only: elsewhere the strict reader flags it.
  EXPECT_NE(input_error([&] { plan_of(refs + "[validation.metrics.t]\nkind = \"peak_time\"\nprobe = \"x\"\nwhy = \"t\"\n"
                                             "reference_upper = \"hi\"\n"); })
                .find("metrics.t.reference_upper': unknown key"),
            std::string::npos);
}

// A probe reference of another run (e.g. the 2D model a 3D one must reproduce) names a variant.
TEST(ValidationPlan, ProbeReferenceOfAnotherRunNamesAVariant) {
  const std::string refs = R"(
[validation.variants.two_d]
set = ["case.dimension=2"]
[validation.references.other]
kind = "probe"
probe = "x"
run = "two_d"
[validation.metrics.p]
kind = "period_rel_error"
probe = "x"
reference = "other"
why = "t"
)";
  const auto plan = plan_of(refs);
  EXPECT_EQ(plan.reference("other")->run, "two_d");
  EXPECT_EQ(plan_of(R"(
[validation.references.same]
kind = "probe"
probe = "y"
)").reference("same")->run, "");
  std::string bad = refs;
  bad.replace(bad.find("run = \"two_d\""), 13, "run = \"three\"");
  EXPECT_NE(input_error([&] { plan_of(bad); }).find("references.other.run': no variant named 'three'"), std::string::npos);
}

TEST(ValidationRunFolder, ProbesCsvRoundTrip) {
  const auto p = write("probes.csv", "time,a,b\n0,1,2\n0.5,3,nan\n");
  const auto probes = read_probes_csv(p);
  ASSERT_EQ(probes.size(), 2u);
  EXPECT_EQ(probes.at("a").t, (std::vector<double>{0.0, 0.5}));
  EXPECT_EQ(probes.at("a").y, (std::vector<double>{1.0, 3.0}));
  EXPECT_TRUE(std::isnan(probes.at("b").y[1]));  // a NaN the run wrote is read as NaN (its metric is then not finite)
  EXPECT_NE(input_error([] { read_probes_csv(write("bad.csv", "time,a\n0,1\n1\n")); }).find("bad.csv:3: 1 fields"),
            std::string::npos);
  EXPECT_NE(input_error([] { read_probes_csv(write("nohead.csv", "0,1\n")); }).find("expected the header"), std::string::npos);
}

TEST(ValidationRunFolder, SummaryRoundTripAndErrors) {
  scene::RunResult r;
  r.steps = 1000, r.wall_time_s = 1.25, r.simulated_time_s = 1.0, r.size.structure_nodes = 729;
  r.size.fluid_particles = 0, r.peak_memory_mib = 51.5, r.failed = true, r.failure = "NaN \"here\"\tat step 3";
  const auto dir = std::filesystem::temp_directory_path() / "mpsfem_run_summary_test";
  std::filesystem::create_directories(dir);
  write_run_summary(dir, r);
  const auto s = read_run_summary(dir / "run.toml");
  EXPECT_EQ(s.steps, 1000);
  EXPECT_DOUBLE_EQ(s.wall_time_s, 1.25);
  EXPECT_EQ(s.size.structure_nodes, 729);
  EXPECT_DOUBLE_EQ(s.peak_memory_mib, 51.5);
  EXPECT_TRUE(s.failed);
  EXPECT_EQ(s.failure, r.failure);
  { std::ofstream(dir / "broken.toml") << "steps = \n"; }
  EXPECT_NE(input_error([&] { read_run_summary(dir / "broken.toml"); }).find("broken.toml:1"), std::string::npos);
}

TEST(ValidationRunFolder, DifferingKeysLeaveOutTheSkippedTable) {
  const auto a = toml::parse("x.e = 2.0\nx.nu = 0.4\nvalidation.m.limit = 1.0\nonly_a = 1\n");
  const auto b = toml::parse("x.e = 2.0\nx.nu = 0.3\nvalidation.m.limit = 9.0\nonly_b = \"s\"\n");
  EXPECT_EQ(differing_keys(a, b, "validation"), (std::vector<std::string>{"only_a", "x.nu", "only_b"}));  // a's keys sorted, then b's
  EXPECT_EQ(differing_keys(a, a, "validation"), std::vector<std::string>{});
  EXPECT_EQ(differing_keys(toml::parse("v = 1"), toml::parse("v = 1.0"), "").size(), 1u);  // an integer is not a float
}

TEST(ValidationCurveFile, SelectsTheRowsOfOneCurveInAFileHoldingSeveral) {
  // The layout of liao_2d/markers_h030_fig3.csv: marker id, time, value; times restart per marker.
  const auto p = write("markers.csv", "marker,t_s,dx_m\n1,0.1,0.01\n1,0.2,0.03\n2,0.1,0.005\n2,0.2,0.02\n2,0.3,0.01\n");
  const auto m2 = read_curve(p.string(), 1, 2, 1.0, 1.0, "reference file", 0, 2.0);
  ASSERT_EQ(m2.size(), 3u);
  EXPECT_DOUBLE_EQ(m2.t.front(), 0.1);
  EXPECT_DOUBLE_EQ(m2.y[1], 0.02);
  EXPECT_EQ(read_curve(p.string(), 1, 2, 1.0, 1.0, "reference file", 0, 1.0).size(), 2u);
  // without the selection the second marker's times go back: rejected, naming the line
  EXPECT_NE(input_error([&] { read_curve(p.string(), 1, 2, 1.0, 1.0); }).find("markers.csv:4: times must increase"),
            std::string::npos);
  EXPECT_NE(input_error([&] { read_curve(p.string(), 1, 2, 1.0, 1.0, "reference file", 0, 7.0); })
                .find("holds no row whose column 0 equals 7"),
            std::string::npos);
  // the role of the file is named (a motion table read by the scene)
  EXPECT_NE(input_error([&] { read_curve((p.parent_path() / "none.dat").string(), 0, 1, 1.0, 1.0, "motion table"); })
                .find("motion table missing or unreadable"),
            std::string::npos);
}

TEST(ValidationPlan, ShiftsBetweenRunsSnapshotsLinkedValuesAndDisabledMetrics) {
  const std::string refs = "[validation.references.exp]\nkind = \"curve\"\nfile = \"m.csv\"\nselect_column = 0\nselect_value = 2\n"
                           "time_column = 1\nvalue_column = 2\n";
  const std::string shift = "[validation.metrics.s]\nkind = \"first_crossing_time\"\nprobe = \"f\"\nthreshold = 2.0\n"
                            "run = \"v\"\nminus_run = \"base\"\nwhy = \"t\"\n";
  const std::string variant = "[validation.variants.v]\nset = [\"a.b=1\"]\n";
  const auto plan = plan_of(refs + shift + "[validation.metrics.off]\nenabled = false\nkind = \"nonsense\"\n" + variant +
                            "[validation.snapshots.fig]\ntimes = [\"0.25 s\", 0.35]\nxlim = [\"0.3 m\", 0.8]\n");
  ASSERT_EQ(plan.metrics.size(), 1u);  // the disabled one is not read at all
  EXPECT_EQ(plan.metrics[0].minus_run, "base");
  EXPECT_DOUBLE_EQ(plan.metrics[0].threshold, 2.0);
  EXPECT_EQ(plan.reference("exp")->select_column, 0);
  EXPECT_DOUBLE_EQ(plan.reference("exp")->select_value, 2.0);
  ASSERT_EQ(plan.snapshots.size(), 1u);
  EXPECT_EQ(plan.snapshots[0].times, (std::vector<double>{0.25, 0.35}));
  EXPECT_EQ(plan.snapshots[0].xlim, (std::vector<double>{0.3, 0.8}));
  EXPECT_TRUE(plan.snapshots[0].ylim.empty());
  EXPECT_NE(input_error([&] { plan_of(refs + shift); }).find("no variant named 'v'"), std::string::npos);
  EXPECT_NE(input_error([&] {
              plan_of(refs + "[validation.metrics.s]\nkind = \"peak_time\"\nprobe = \"f\"\nminus_run = \"w\"\nwhy = \"t\"\n" + variant);
            }).find("minus_run': no variant named 'w'"),
            std::string::npos);
  EXPECT_NE(input_error([&] { plan_of("[validation.references.exp]\nkind = \"curve\"\nfile = \"m.csv\"\nselect_column = 0\n"); })
                .find("select_value"),
            std::string::npos);
  EXPECT_NE(input_error([&] { plan_of(refs + variant + "[validation.snapshots.fig]\ntimes = [0.1]\nrun = \"w\"\n"); })
                .find("no variant named 'w'"),
            std::string::npos);
  // linked_values: one per value, only for linked keys
  const std::string conv = "[validation.metrics.p]\nkind = \"max\"\nprobe = \"x\"\nwhy = \"t\"\n"
                           "[validation.convergence]\nparameter = \"f.dp\"\nlinked = [\"s.L\"]\nvalues = [\"2 mm\", \"1 mm\"]\n"
                           "metrics = [\"p\"]\nrelative_slack = 0.1\nwhy = \"t\"\n";
  const auto c = plan_of(conv + "linked_values = { \"s.L\" = [\"4 mm\", \"2 mm\"] }\n");
  EXPECT_EQ(c.convergence->linked_values.at("s.L").size(), 2u);
  EXPECT_NE(input_error([&] { plan_of(conv + "linked_values = { \"s.L\" = [\"4 mm\"] }\n"); }).find("one value per"),
            std::string::npos);
  EXPECT_NE(input_error([&] { plan_of(conv + "linked_values = { \"s.M\" = [\"4 mm\", \"2 mm\"] }\n"); }).find("not one of the linked"),
            std::string::npos);
  // with a finest run, one linked value more: its own (the last)
  const auto f = plan_of(conv + "finest = [\"0.5 mm\"]\nlinked_values = { \"s.L\" = [\"4 mm\", \"2 mm\", \"1 mm\"] }\n");
  EXPECT_EQ(f.convergence->linked_values.at("s.L").back(), "'1 mm'");
  EXPECT_NE(input_error([&] { plan_of(conv + "finest = [\"0.5 mm\"]\nlinked_values = { \"s.L\" = [\"4 mm\", \"2 mm\"] }\n"); })
                .find("one more, the last, for the finest run"),
            std::string::npos);
}
