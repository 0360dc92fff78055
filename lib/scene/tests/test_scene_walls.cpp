// Walls of a case file: `enabled = false` keeps a wall table in the case without building it, and
// a uniform_acceleration motion is the translation a t^2 / 2 held once it has travelled its
// distance. On the dam break's gate (cases/dam_break). Run from the repository root.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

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
