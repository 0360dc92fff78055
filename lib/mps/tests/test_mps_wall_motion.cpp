// Prescribed wall motions: the group's particles follow the law exactly and carry its
// analytical velocity, through Fluid::step (the motion is applied at the end-of-step time).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "mps/fluid.hpp"
#include "still_water_fixture.hpp"

using namespace mpsfem::mps;
using mpsfem::Vec2;

TEST(mps_WallMotion, LiftedGateFollowsClampedPolynomial) {
  auto prm = test::still_water_parameters();
  prm.dt_fixed = 1e-3;
  Fluid<2> f(prm);
  test::fill_still_water(f, 0.3, 0.1);
  // gate: 3 dp thick plate standing in the tank, lifted by H_g(t) (Sun et al. 2019) for t in [0, 0.2]
  const int gate = f.add_solid_box(Vec2(0.4, 0.0), Vec2(0.43, 0.2), "gate");
  const std::vector<double> c = {0.0, 0.1463, 72.305, -285.115};
  f.set_motion(gate, std::make_shared<PolynomialTranslation<2>>(c, Vec2(0, 1), 0.0, 0.2));
  const auto& g = f.group(gate);
  auto H = [&](double t) { return std::max(0.0, c[1] * t + c[2] * t * t + c[3] * t * t * t); };
  auto dH = [&](double t) { return H(t) > 0 ? c[1] + 2 * c[2] * t + 3 * c[3] * t * t : 0.0; };
  for (int s = 0; s < 30; ++s) {
    f.step();
    const double t = f.time();
    for (std::size_t k = 0; k < g.count; ++k) {
      const Vec2 x = f.positions()[g.first + k], v = f.velocities()[g.first + k];
      // exact to rounding of the displacement (|x| ~ 0.5 m): 1e-14 m
      ASSERT_NEAR(x[0], g.reference[k][0], 1e-14);
      ASSERT_NEAR(x[1], g.reference[k][1] + H(t), 1e-14);
      ASSERT_NEAR(v[0], 0.0, 1e-14);
      ASSERT_NEAR(v[1], dH(t), 1e-12);
    }
  }
  // the velocity is the derivative of the law: central difference, O(h^2) with h = 1e-6 s
  const PolynomialTranslation<2> law(c, Vec2(0, 1), 0.0, 0.2);
  for (double t : {0.01, 0.05, 0.1}) {
    const double h = 1e-6;
    EXPECT_NEAR(law.speed(t), (law.displacement(t + h) - law.displacement(t - h)) / (2 * h), 1e-6);
  }
  EXPECT_EQ(law.displacement(0.5), law.displacement(0.2));  // held after t1
  EXPECT_EQ(law.speed(0.5), 0.0);
}

TEST(mps_WallMotion, RollingTankRotatesAboutItsCentre) {
  auto prm = test::still_water_parameters();
  prm.dt_fixed = 1e-3;
  Fluid<2> f(prm);
  const int tank = f.add_tank(Vec2(0, 0), Vec2(0.3, 0.2));
  f.add_fluid_box(Vec2(0, 0), Vec2(0.3, 0.1));
  const double th0 = 4.0 * M_PI / 180, omega = 2 * M_PI / 1.5;
  const Vec2 centre(0.15, 0.1);
  f.set_motion(tank, std::make_shared<SinusoidalRotation<2>>(th0, omega, centre));
  const auto& g = f.group(tank);
  for (int s = 0; s < 30; ++s) {
    f.step();
    const double t = f.time(), th = th0 * std::sin(omega * t), w = th0 * omega * std::cos(omega * t);
    const Eigen::Rotation2Dd R(th);
    for (std::size_t k = 0; k < g.count; ++k) {
      const Vec2 x = f.positions()[g.first + k], v = f.velocities()[g.first + k];
      const Vec2 xe = centre + R * (g.reference[k] - centre);
      const Vec2 r = xe - centre;
      ASSERT_LT((x - xe).norm(), 1e-14);
      ASSERT_LT((v - w * Vec2(-r[1], r[0])).norm(), 1e-14);
    }
  }
  // velocity = d/dt of the position law (central difference on one particle, O(h^2))
  const SinusoidalRotation<2> law(th0, omega, centre);
  Vec2 xa, xb, x, v, tmp;
  const double t = 0.3, h = 1e-6;
  law.state(t + h, g.reference[0], xa, tmp);
  law.state(t - h, g.reference[0], xb, tmp);
  law.state(t, g.reference[0], x, v);
  EXPECT_LT((v - (xa - xb) / (2 * h)).norm(), 1e-7);
}

TEST(mps_WallMotion, ExternalDriverSetsStateAndReadsPressure) {
  // The same tank at rest and started impulsively to 0.01 m/s in +x by an external driver (the
  // coupling's way of moving wall particles): the driver's state is kept, the still tank's bottom
  // carries the water's weight, and the driven wall's velocity reaches the PPE: in the step that
  // starts the tank the water must gain v, so the left wall pushes and the right one pulls.
  struct Walls { double bottom, left, right; };
  const double v0 = 0.01, dt = 1e-3, width = 0.3, depth = 0.1;
  auto run = [&](double speed, int steps) {
    auto prm = test::still_water_parameters();
    prm.dt_fixed = dt;
    Fluid<2> f(prm);
    const int tank = f.add_tank(Vec2(0, 0), Vec2(width, 0.2));
    f.add_fluid_box(Vec2(0, 0), Vec2(width, depth));
    const auto& g = f.group(tank);
    std::vector<Vec2> x(g.reference), v(g.count, Vec2(speed, 0));
    for (auto& p : x) p += Vec2(speed * dt, 0);
    f.set_boundary_state(tank, x, v);
    for (int k = 0; k < steps; ++k) f.step();
    EXPECT_EQ(f.positions()[g.first], x[0]);  // no motion law: the driver's state is kept
    EXPECT_EQ(f.velocities()[g.first], v[0]);
    const auto p = f.pressures(tank);
    EXPECT_EQ(p.size(), g.count);
    Walls w{0, 0, 0};
    int nb = 0, nl = 0, nr = 0;
    for (std::size_t i = 0; i < g.count; ++i) {
      const Vec2& r = g.reference[i];
      if (r.y() < 0 && r.y() > -prm.dp && r.x() > 0.05 && r.x() < width - 0.05) w.bottom += p[i], ++nb;  // wall row
      if (r.y() > 0 && r.y() < depth && r.x() < 0) w.left += p[i], ++nl;
      if (r.y() > 0 && r.y() < depth && r.x() > width) w.right += p[i], ++nr;
    }
    w.bottom /= std::max(nb, 1), w.left /= std::max(nl, 1), w.right /= std::max(nr, 1);
    return w;
  };
  // five steps: the first step from the lattice overshoots (2x rho g h), the second has settled
  const Walls still = run(0.0, 5);
  const double rho_g_h = 1000.0 * 9.81 * depth;
  // why 5 %: the wall row lies dp/2 under the water (rho g dp/2 = 5 % of rho g h), so its pressure
  // may stand for depth h or h + dp/2; still_water's settled bottom pressure is within 1.1 %
  EXPECT_NEAR(still.bottom, rho_g_h, 0.05 * rho_g_h) << "wall row under the still water";
  // why 1e-6: the PPE is solved to a relative residual of 1e-8; the tank is mirror-symmetric
  EXPECT_NEAR(still.left, still.right, 1e-6 * still.left) << "a still tank is mirror-symmetric";
  // The starting step: a closed tank would need Delta p = rho (v0 / dt) width = 3 kPa between its
  // walls; the free surface (p = 0) lowers the wall mean. A wall velocity the PPE did not see
  // leaves the two walls equal, as in the still tank.
  const Walls start = run(0.0, 1), driven = run(v0, 1);
  const double closed_tank = 1000.0 * v0 / dt * width;
  EXPECT_NEAR(start.left, start.right, 1e-6 * start.left);
  EXPECT_GT(driven.left - driven.right, 0.1 * closed_tank) << "the left wall pushes into the water";
  EXPECT_LT(driven.left - driven.right, closed_tank) << "no more than the closed tank's jump";
}

TEST(mps_WallMotion, TabulatedLiftIsPiecewiseLinearAndHeldAtItsEnds) {
  // a measured lift: (0, 0), (0.1, 0.2), (0.2, 0.6); the particles follow it through Fluid::step
  const mpsfem::TimeSeries d{{0.0, 0.1, 0.2}, {0.0, 0.2, 0.6}};
  const TabulatedTranslation<2> law(d, Vec2(0, 2));  // the direction is normalised
  EXPECT_DOUBLE_EQ(law.displacement(0.05), 0.1);
  EXPECT_DOUBLE_EQ(law.speed(0.05), 2.0);
  EXPECT_DOUBLE_EQ(law.speed(0.15), 4.0);
  EXPECT_DOUBLE_EQ(law.displacement(0.3), 0.6);  // held after the last row
  EXPECT_EQ(law.speed(0.3), 0.0);
  EXPECT_EQ(law.speed(-0.1), 0.0);
  auto prm = test::still_water_parameters();
  prm.dt_fixed = 1e-3;
  Fluid<2> f(prm);
  test::fill_still_water(f, 0.3, 0.1);
  const int gate = f.add_solid_box(Vec2(0.4, 0.0), Vec2(0.43, 0.2), "gate");
  f.set_motion(gate, std::make_shared<TabulatedTranslation<2>>(d, Vec2(0, 1)));
  const auto& g = f.group(gate);
  for (int s = 0; s < 20; ++s) {
    f.step();
    const double t = f.time();
    for (std::size_t k = 0; k < g.count; ++k) {
      ASSERT_NEAR(f.positions()[g.first + k][1], g.reference[k][1] + d.at(t), 1e-14);
      ASSERT_NEAR(f.velocities()[g.first + k][1], 2.0, 1e-12);  // t <= 0.02 s: first segment
    }
  }
}
