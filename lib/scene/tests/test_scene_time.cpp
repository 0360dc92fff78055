// The scene's time steps: a run lands on its end time without a sliver of a last step or a jump
// in dt. On the still-water tank (cases/still_water, ci: dp = 10 mm), where every step's answer is
// known: the hydrostatic bottom pressure and a fluid at rest. Run from the repository root.
#include <gtest/gtest.h>

#include <cmath>

#include "scene/simulation.hpp"

using namespace mpsfem;
using namespace mpsfem::scene;

namespace {
RunResult run_to(const std::vector<std::string>& sets, const std::string& name) {
  auto cf = CaseFile::load("cases/still_water/case.toml", "ci", sets);
  auto sim = build(*cf);
  RunOptions o;
  o.out_dir = std::filesystem::temp_directory_path() / ("mpsfem_test_scene_" + name);
  o.progress = false;
  return sim->run(o);
}

void expect_settled_at_the_end(const RunResult& r) {
  ASSERT_FALSE(r.failed) << r.failure;
  const auto& t = r.probes.at("bottom_pressure").t;
  const auto& p = r.probes.at("bottom_pressure").y;
  const auto& u = r.probes.at("max_speed").y;
  ASSERT_GE(p.size(), 2u);
  EXPECT_NEAR(t.back(), 0.0500001, 1e-12);
  // why 2 %: the still-water case's own bound on the bottom pressure against rho g h (ci: 1.12 %
  // measured), here between two samples 5 ms apart of the same settled column
  EXPECT_NEAR(p.back(), p[p.size() - 2], 0.02 * p[p.size() - 2]);
  // why 2 % of sqrt(g h): still_water's spurious-speed bound (h = 0.5 m)
  EXPECT_LT(u.back(), 0.02 * std::sqrt(9.81 * 0.5));
}
}  // namespace

TEST(SceneSimulation, EndsWithoutASliver) {
  // An end 1e-7 s past the 50th 1 ms step. Landing on it through a 1e-7 s last step gave a zero
  // pressure field and 9 m/s at the end (the PPE's density source goes as 1/dt^2); splitting the
  // remaining 1.0001 ms into two halves put the bottom pressure 70 % low.
  // A fixed dt: 51 equal steps of 0.98 ms (never above the dt asked for).
  const RunResult fixed = run_to({"time.dt=\"1 ms\"", "time.end=\"0.0500001 s\""}, "sliver_fixed");
  expect_settled_at_the_end(fixed);
  EXPECT_EQ(fixed.steps, 51);
  // The Courant-limited dt (here its 1 ms ceiling, the water at rest): 50 steps of 1.000002 ms,
  // within the 2 % slack above the stable dt
  const RunResult limited = run_to({"time.end=\"0.0500001 s\""}, "sliver_limited");
  expect_settled_at_the_end(limited);
  EXPECT_EQ(limited.steps, 50);
}
