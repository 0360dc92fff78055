// Still water, 0.5 m x 0.25 m, dp = 0.01 m, 1 s, no collision model: bottom pressure vs rho g h,
// no escape, spurious motion below the case gate, no interior surface flags.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "still_water_fixture.hpp"

using namespace mpsfem::mps;
using mpsfem::Vec2;

namespace {
// Still water with the default (paper) set-up and no collision model: 1 s, i.e. ~4 periods of the
// tank's lowest sloshing mode. Before the consistent gradient (Parameters::consistent_gradient)
// this blew up after 0.3-0.45 s: rows of the square lattice sliding past each other, driven by the
// pair repulsion of the (p_j - p_min) gradient (see parameters.hpp).
void run_still_water(double tolerance_fraction) {
  auto prm = test::still_water_parameters();
  Fluid<2> f(prm);
  test::fill_still_water(f);
  const double h = 0.25, rho = 1000, g = 9.81, dp = prm.dp;
  double p_sum = 0;
  int n_avg = 0;
  double umax = 0;
  int interior_flags = 0;
  while (f.time() < 1.0) {
    f.step();
    if (f.time() > 0.5) {  // after the start-up transient; time average: MPS pressure is noisy step to step
      p_sum += f.pressure_at(Vec2(0.25, -0.5 * dp));  // on the bottom wall layer, mid tank
      ++n_avg;
      for (std::size_t i = f.boundary_count(); i < f.particles().size(); ++i) {
        umax = std::max(umax, f.velocities()[i].norm());
        interior_flags += f.surface()[i] && f.positions()[i][1] < h - 5 * dp;
      }
    }
  }
  for (std::size_t i = f.boundary_count(); i < f.particles().size(); ++i) {
    const Vec2 x = f.positions()[i];
    // escape: outside the water-side tank volume
    ASSERT_TRUE(x[0] > 0 && x[0] < 0.5 && x[1] > 0 && x[1] < 0.35) << "particle " << i << " at " << x.transpose();
  }
  const double p_bottom = p_sum / n_avg, p_ref = rho * g * h;
  ::testing::Test::RecordProperty("bottom_pressure_Pa", std::to_string(p_bottom));
  std::printf("still water: bottom p = %.1f Pa (rho g h = %.1f), max |u| (0.5-1 s) = %.4f m/s, %ld steps\n", p_bottom,
              p_ref, umax, f.step_count());
  // The surface particles (p = 0) sit dp/2 below the water's top and the sensor dp/2 below the
  // bottom: offsets of dp/(2h) = 2 % each, of opposite sign; measured -0.9 %.
  EXPECT_NEAR(p_bottom, p_ref, tolerance_fraction * p_ref);
  // Spurious motion below 2 % of sqrt(g h) (the still_water case gate; 0.031 m/s here). Measured
  // 0.012 m/s; a blow-up reaches m/s.
  EXPECT_LT(umax, 0.02 * std::sqrt(g * h));
  EXPECT_EQ(interior_flags, 0) << "particles more than 5 dp below the surface flagged as free surface";
}
}  // namespace

TEST(mps_StillWater, BottomPressureHydrostatic) { run_still_water(0.02); }

TEST(mps_StillWater, ThreeDimensionalTankRuns) {
  // 3D smoke test of the full step: 0.1 m cube of water, dp = 0.01 m (1000 particles), 20 steps.
  Parameters<3> prm;
  prm.dp = 0.01;
  prm.dt_fixed = 1e-3;
  Fluid<3> f(prm);
  f.add_tank(mpsfem::Vec3(0, 0, 0), mpsfem::Vec3(0.1, 0.1, 0.15));
  f.add_fluid_box(mpsfem::Vec3(0, 0, 0), mpsfem::Vec3(0.1, 0.1, 0.1));
  StepReport r;
  for (int s = 0; s < 20; ++s) r = f.step();
  EXPECT_GT(r.ppe_iterations, 0);
  // 0.1 m of water: rho g h = 981 Pa; after 20 steps from p = 0 the bottom carries the weight
  // within 10 % (transient of the first steps; 3D has no time-averaging here)
  EXPECT_NEAR(f.pressure_at(mpsfem::Vec3(0.05, 0.05, -0.005)), 981.0, 98.0);
}

namespace {
// Largest fluid speed over 0.5-1 s of the fixture's still water (walls 0.1 m above the water).
double largest_speed(bool dry_walls_in_gradient) {
  auto prm = test::still_water_parameters();
  prm.dry_walls_in_gradient = dry_walls_in_gradient;
  Fluid<2> f(prm);
  test::fill_still_water(f);
  double umax = 0;
  while (f.time() < 1.0) {
    f.step();
    if (f.time() > 0.5)
      for (std::size_t i = f.boundary_count(); i < f.particles().size(); ++i)
        umax = std::max(umax, f.velocities()[i].norm());
  }
  return umax;
}
}  // namespace

TEST(mps_StillWater, DryWallsAboveTheWaterStayOutOfTheGradient) {
  // The consistent gradient samples the water and the wetted walls only
  // (Parameters::dry_walls_in_gradient): counted in C_i's moment matrix, the dry wall particles above
  // the water line (p = 0) fill the missing upper half of the surface particles next to a wall,
  // which then lose part of their rho g support and drift along the wall, more as time goes on
  // (here 2.0x at 0.4-0.8 s, 2.9x at 0.5-1 s).
  const double without = largest_speed(false), with = largest_speed(true);
  std::printf("still water, largest speed 0.5-1 s: %.4f m/s with the dry walls out of the gradient, %.4f m/s with "
              "them in\n", without, with);
  // Measured on the still_water case (ci, dp = 10 mm, h = 0.5 m): 1.49 -> 0.45 % of sqrt(g h), 3.3x;
  // here 0.0044 against 0.0127 m/s, 2.9x. Asked: at least 2x lower with the dry walls out.
  EXPECT_LT(2.0 * without, with);
}
