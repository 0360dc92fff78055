// Lee et al.'s (2011) collision model, one step on isolated particles (free surface: p = 0, so the
// pressure stage adds nothing): a pair closer than collision_distance and approaching has its
// normal relative velocity reversed with restitution e, a wall particle taking the whole change;
// collision_pairs = "walls" (collision_fluid_pairs = false) leaves fluid-fluid pairs alone.
#include <gtest/gtest.h>

#include <cmath>

#include "still_water_fixture.hpp"

using namespace mpsfem::mps;
using mpsfem::Vec2;

namespace {
constexpr double v0 = 0.5;  // approach speed of each particle [m/s]

Parameters<2> collision_parameters(bool fluid_pairs) {
  auto prm = test::still_water_parameters();
  prm.dt_fixed = 1e-4;
  prm.gravity = Vec2::Zero();
  prm.viscosity = 0;    // the viscous term would couple the pair too
  prm.ds_distance = 0;  // so would the dynamic stabilisation (pairs closer than 1 dp)
  prm.collision = true;
  prm.collision_fluid_pairs = fluid_pairs;
  return prm;
}

// Two fluid particles 0.8 dp apart (inside the model's 0.85 dp), approaching head-on at 2 v0.
std::pair<double, double> pair_velocities(bool fluid_pairs) {
  Fluid<2> f(collision_parameters(fluid_pairs));
  const double dp = 0.01;
  f.add_fluid({Vec2(0.5, 0.5)}, Vec2(v0, 0));
  f.add_fluid({Vec2(0.5 + 0.8 * dp, 0.5)}, Vec2(-v0, 0));
  f.step();
  const std::size_t a = f.boundary_count();
  return {f.velocities()[a][0], f.velocities()[a + 1][0]};
}
}  // namespace

// Exact to rounding: the step's only velocity change is the model's (no gravity, viscosity,
// stabilisation or pressure), so 1e-12 m/s on 0.5 m/s.
TEST(mps_Collision, FluidPairReversesItsApproachWithRestitution) {
  const double e = Parameters<2>{}.collision_restitution;
  const auto [ua, ub] = pair_velocities(true);
  EXPECT_NEAR(ua, -e * v0, 1e-12);  // u_a - (1 + e) (2 v0) / 2
  EXPECT_NEAR(ub, e * v0, 1e-12);
}

TEST(mps_Collision, WallPairsOnlyLeavesAFluidPairAlone) {
  const auto [ua, ub] = pair_velocities(false);
  EXPECT_NEAR(ua, v0, 1e-12);
  EXPECT_NEAR(ub, -v0, 1e-12);
}

TEST(mps_Collision, WallPairsOnlyStillStopsAParticleAtAWall) {
  for (bool fluid_pairs : {true, false}) {
    Fluid<2> f(collision_parameters(fluid_pairs));
    const double dp = 0.01;
    f.add_solid_box(Vec2(0.0, 0.0), Vec2(0.2, 0.05), "block");  // its top layer at y = 0.05 - dp/2
    const auto& g = f.group(0);
    Vec2 top(0, -1);  // a wall particle of the top layer, near the middle
    for (std::size_t k = 0; k < g.count; ++k) {
      const Vec2 x = f.positions()[g.first + k];
      if (x[1] > top[1] + 1e-9 || (std::abs(x[1] - top[1]) < 1e-9 && std::abs(x[0] - 0.1) < std::abs(top[0] - 0.1))) top = x;
    }
    f.add_fluid({top + Vec2(0, 0.8 * dp)}, Vec2(0, -v0));
    f.step();
    const std::size_t a = f.boundary_count();
    // the wall has infinite mass: u - (1 + e) u (the particle sits over one wall particle; its
    // neighbours at +-dp are 1.28 dp away, outside 0.85 dp)
    EXPECT_NEAR(f.velocities()[a][1], Parameters<2>{}.collision_restitution * v0, 1e-12) << fluid_pairs;
    EXPECT_NEAR(f.velocities()[a][0], 0.0, 1e-12) << fluid_pairs;
  }
}
