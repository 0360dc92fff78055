#include <gtest/gtest.h>

#include <fstream>

#include "core/case_file.hpp"
#include "core/error.hpp"

namespace fs = std::filesystem;
using namespace mpsfem;

namespace {
fs::path write_case(const std::string& text) {
  const auto dir = fs::temp_directory_path() / ("mpsfem_case_test_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
                                                 ::testing::UnitTest::GetInstance()->current_test_info()->name());
  fs::create_directories(dir);
  const auto file = dir / "case.toml";
  std::ofstream(file) << text;
  return file;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(CoreCaseFile, ReadsQuantitiesWithUnitsAndDefaults) {
  auto cf = CaseFile::load(write_case("[s]\nE = \"10 MPa\"\nrho = 1000\nL = \"5 mm\"\n"), "", {});
  auto s = cf->root().section("s");
  EXPECT_DOUBLE_EQ(s.quantity("E", "Pa", {}, Range::positive()), 1e7);
  EXPECT_DOUBLE_EQ(s.quantity("rho", "kg/m^3"), 1000.0);
  EXPECT_DOUBLE_EQ(s.quantity("L", "m"), 0.005);
  EXPECT_DOUBLE_EQ(s.quantity("g", "m/s^2", 9.81), 9.81);  // default, recorded
  EXPECT_NO_THROW(cf->check_all_read());
  EXPECT_NE(cf->resolved_toml().find("s.g = 9.81"), std::string::npos);
}

TEST(CoreCaseFile, ErrorsNameFileLineKeyAndProblem) {
  const auto file = write_case("[s]\nE = \"10 m\"\nnu = 0.6\nn = 1.5\n");
  auto cf = CaseFile::load(file, "", {});
  auto s = cf->root().section("s");
  const auto wrong_unit = error_of([&] { s.quantity("E", "Pa"); });
  EXPECT_NE(wrong_unit.find(file.string() + ":2"), std::string::npos) << wrong_unit;
  EXPECT_NE(wrong_unit.find("s.E"), std::string::npos) << wrong_unit;
  EXPECT_NE(wrong_unit.find("wrong unit"), std::string::npos) << wrong_unit;
  const auto unphysical = error_of([&] { s.quantity("nu", "1", {}, Range::open(-1.0, 0.5)); });
  EXPECT_NE(unphysical.find("unphysical"), std::string::npos) << unphysical;
  EXPECT_NE(error_of([&] { s.integer("n"); }).find("wrong type"), std::string::npos);
  EXPECT_NE(error_of([&] { s.quantity("missing", "m"); }).find("missing value"), std::string::npos);
}

TEST(CoreCaseFile, LengthsMayBeGivenInParticleSpacings) {
  const auto file = write_case("[s]\nfloor = \"1e-4 dp\"\nmetres = \"2 um\"\nbare = 3e-7\nnegative = \"-1 dp\"\nmass = \"1 kg\"\n");
  auto cf = CaseFile::load(file, "", {});
  auto s = cf->root().section("s");
  const double dp = 1.5e-3;
  EXPECT_DOUBLE_EQ(s.length_or_dp("floor", dp), 1.5e-7);
  EXPECT_DOUBLE_EQ(s.length_or_dp("metres", dp), 2e-6);
  EXPECT_DOUBLE_EQ(s.length_or_dp("bare", dp), 3e-7);
  EXPECT_DOUBLE_EQ(s.length_or_dp("absent", dp, 0.0), 0.0);
  const auto negative = error_of([&] { s.length_or_dp("negative", dp, {}, Range::non_negative()); });
  EXPECT_NE(negative.find("s.negative"), std::string::npos) << negative;
  EXPECT_NE(negative.find("unphysical"), std::string::npos) << negative;
  const auto mass = error_of([&] { s.length_or_dp("mass", dp); });
  EXPECT_NE(mass.find("wrong unit"), std::string::npos) << mass;
  // stored resolved, in metres
  EXPECT_NE(cf->resolved_toml().find("s.floor = 1.5"), std::string::npos) << cf->resolved_toml();
}

TEST(CoreCaseFile, UnknownKeysAndTablesAreRejected) {
  auto cf = CaseFile::load(write_case("[s]\nE = 1.0\nEE = 2.0\n[t]\nx = 1\n"), "", {});
  auto s = cf->root().section("s");
  s.quantity("E", "Pa");
  const auto stray = error_of([&] { cf->check_all_read(); });
  EXPECT_NE(stray.find("s.EE"), std::string::npos) << stray;
  EXPECT_NE(stray.find("unknown"), std::string::npos) << stray;
}

TEST(CoreCaseFile, TierThenSetOverridesApplyInOrder) {
  const auto file = write_case("[mesh]\nsize = \"6 mm\"\n[tiers.ci]\n\"mesh.size\" = \"5 mm\"\n[tiers.full]\n");
  auto ci = CaseFile::load(file, "ci", {});
  EXPECT_DOUBLE_EQ(ci->root().section("mesh").quantity("size", "m"), 0.005);
  auto set = CaseFile::load(file, "ci", {"mesh.size=4mm"});
  EXPECT_DOUBLE_EQ(set->root().section("mesh").quantity("size", "m"), 0.004);
  const auto bad = error_of([&] { CaseFile::load(file, "nightly", {}); });
  EXPECT_NE(bad.find("no such tier"), std::string::npos) << bad;
  auto wrong = CaseFile::load(file, "", {"mesh.size=4 s"});
  const auto msg = error_of([&] { wrong->root().section("mesh").quantity("size", "m"); });
  EXPECT_NE(msg.find("--set"), std::string::npos) << msg;
}
