// Walls of a case file: `enabled = false` keeps a wall table in the case without building it, and
// a uniform_acceleration motion is the translation a t^2 / 2 held once it has travelled its
// distance. On the dam break's gate (cases/dam_break). Run from the repository root.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "core/error.hpp"
#include "scene/simulation.hpp"

using namespace mpsfem;
using namespace mpsfem::scene;

namespace {
const std::string case_file = "cases/dam_break/case.toml";

bool mentions(const std::vector<std::string>& lines, const std::string& what) {
  return std::any_of(lines.begin(), lines.end(), [&](const std::string& l) { return l.find(what) != std::string::npos; });
}
}  // namespace

TEST(sceneWalls, ADisabledWallIsReadButNotBuilt) {
  // dam_break's second gate (constant speed) is off unless its variant turns it on
  auto off = CaseFile::load(case_file, "ci", {"walls.gate.enabled=false"});
  auto on = CaseFile::load(case_file, "ci", {"walls.gate.enabled=false", "walls.gate_constant_speed.enabled=true"});
  const auto s_off = build(*off), s_on = build(*on);
  for (auto* cf : {off.get(), on.get()}) {
    cf->root().skip("validation");  // read by validate, not by the scene
    EXPECT_NO_THROW(cf->check_all_read());  // the disabled table's keys are not strays
  }
  EXPECT_EQ(s_off->size().fluid_particles, s_on->size().fluid_particles);
  // the gate [0.6, 0.63] x [0, 0.45] m at dp = 10 mm: a lattice of 3 x 45 particles
  EXPECT_EQ(s_on->size().boundary_particles - s_off->size().boundary_particles, 3 * 45);
  EXPECT_FALSE(mentions(s_off->active_stages(), "wall motion 'gate"));
  EXPECT_TRUE(mentions(s_on->active_stages(), "wall motion 'gate_constant_speed'"));
}

TEST(sceneWalls, UniformAccelerationEndsWhenTheGateHasTravelled) {
  auto cf = CaseFile::load(case_file, "ci",
                           {"walls.gate.enabled=true", "walls.gate.motion.acceleration=\"39.24 m/s^2\""});
  build(*cf);
  const auto* t_end = cf->resolved().at_path("walls.gate.motion.t_end").as_floating_point();
  ASSERT_NE(t_end, nullptr);
  // 0.6 m = a t^2 / 2 with a = 4 g: t = sqrt(1.2 / 39.24) s, to rounding
  EXPECT_NEAR(t_end->get(), std::sqrt(1.2 / 39.24), 1e-15);
}

TEST(sceneWalls, UniformAccelerationNeedsAPositiveTravel) {
  auto cf = CaseFile::load(case_file, "ci", {"walls.gate.enabled=true", "walls.gate.motion.travel=\"-1 m\""});
  try {
    build(*cf);
    FAIL() << "a negative travel was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("walls.gate.motion.travel"), std::string::npos) << e.what();
  }
}

// A measured motion (kind = "table") is read from the reference data, never from the repository:
// liao_2d's gate_measured, with a small lift table in a reference directory of the test's own.
TEST(sceneWalls, ATabulatedMotionIsReadFromTheReferenceDirectory) {
  const std::string liao = "cases/liao_2d/case.toml";
  const std::vector<std::string> measured = {"walls.gate.enabled=false", "walls.gate_measured.enabled=true",
                                             "probes.gate_height.wall=\"gate_measured\"", "fluid.particle_spacing=\"4 mm\"",
                                             "structure.plate.element_size=\"4 mm\""};
  auto error_of = [&](const std::filesystem::path& dir) {
    auto cf = CaseFile::load(liao, "ci", measured);
    cf->set_reference_dir(dir);
    try {
      build(*cf);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  // no reference directory: the key and the way to give one are named
  const auto none = error_of({});
  EXPECT_NE(none.find("walls.gate_measured.motion.file"), std::string::npos) << none;
  EXPECT_NE(none.find("--reference-dir"), std::string::npos) << none;
  const auto dir = std::filesystem::path(testing::TempDir()) / "mpsfem_table_motion";
  std::filesystem::remove_all(dir);  // an earlier run's table must not be found
  std::filesystem::create_directories(dir / "liao_2d");
  EXPECT_NE(error_of(dir).find("reference file not found"), std::string::npos);
  // a malformed table names the file and the line
  std::ofstream(dir / "liao_2d/gate_fig2.dat") << "# t_s lift_m\n0 0\n0.1 0.3\n0.05 0.4\n";
  EXPECT_NE(error_of(dir).find("gate_fig2.dat:4: times must increase"), std::string::npos) << error_of(dir);
  std::ofstream(dir / "liao_2d/gate_fig2.dat") << "# t_s lift_m\n0 0\n0.1 0.3\n0.125 0.6\n";
  auto cf = CaseFile::load(liao, "ci", measured);
  cf->set_reference_dir(dir);
  const auto sim = build(*cf);
  EXPECT_TRUE(mentions(sim->active_stages(), "wall motion 'gate_measured'"));
  const auto* t_end = cf->resolved().at_path("walls.gate_measured.motion.t_end").as_floating_point();
  ASSERT_NE(t_end, nullptr);
  EXPECT_DOUBLE_EQ(t_end->get(), 0.125);  // the table's last row
}
