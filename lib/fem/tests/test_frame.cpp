// The structure in a rolling frame (core/rotating_frame.hpp): the apparent body force as a
// consistent load, and the large-rotation TL formulation carrying a rigid roll without strain.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "core/rotating_frame.hpp"
#include "fem/structure.hpp"
#include "fem_test_paths.hpp"

using namespace mpsfem;
using namespace mpsfem::fem;

namespace {
Structure<2> plate(std::vector<std::string> clamps, StructureOptions<2> so = {}) {
  MeshOptions mo;
  mo.element_size = 0.01;
  mo.order = 2;
  so.clamps = std::move(clamps);
  return Structure<2>(mesh_from_geo<2>(test::plate_geo, mo), StVenantKirchhoff{2.0e6, 0.4, 1000.0}, so);
}
}  // namespace

// A frame held at a constant tilt: its body force is R^T g, and its consistent load must be the
// structure's own gravity load for that vector (the same quadrature): equal to round-off.
TEST(FemFrame, ATiltedFramesLoadIsTheConsistentGravityLoad) {
  const double th = 4.0 * M_PI / 180.0;
  TimeSeries s;
  s.t = {0.0, 1.0, 2.0};
  s.y = {th, th, th};
  const RotatingFrame<2> frame(std::make_shared<TabulatedRoll>(s), Vec2(0.3, 0.0), Vec2(0.0, -9.81));
  StructureOptions<2> so;
  so.gravity = frame.body_acceleration(Vec2::Zero(), Vec2::Zero(), 1.0);
  Structure<2> by_gravity = plate({"clamp"}, so), by_frame = plate({"clamp"});
  by_frame.set_body_acceleration([&](const Vec2& x, const Vec2& v) { return frame.body_acceleration(x, v, 1.0); });
  const Eigen::VectorXd a = by_gravity.external_force(), b = by_frame.external_force();
  EXPECT_GT(a.norm(), 0.0);
  EXPECT_LT((a - b).norm(), 1e-12 * a.norm());
}

// The test in the frame the scene is solved in: a plate at rest in the world, unclamped and
// weightless, seen from a tank rolling by theta = 0.1 sin(5 t) about a point 5 cm below it, must
// turn rigidly by -theta and stay strain-free. The body force is evaluated at the start of each
// step (one step's lag, omega dt = 0.5 % per step at dt = 1 ms), so the bounds: the nodes within
// 1 % of the largest exact displacement (a missing or wrong-signed Coriolis or Euler term moves
// them by O(100 %)), and the strain energy below 1e-3 of the kinetic energy of the roll.
TEST(FemFrame, APlateAtRestInTheWorldTurnsRigidlyInTheRollingFrame) {
  const double th0 = 0.1, w = 5.0, dt = 1e-3, t_end = 2.0 * M_PI / w;
  const RotatingFrame<2> frame(std::make_shared<SineRoll>(th0, w), Vec2(0.1, -0.05), Vec2(0.0, -9.81));
  Structure<2> s = plate({});
  const auto body = [&](double t) {
    s.set_body_acceleration([&, t](const Vec2& x, const Vec2& v) { return frame.body_acceleration(x, v, t, false); });
  };
  body(0.0);
  // the world-fixed point's frame velocity at t = 0: -omega x r
  const double w0 = frame.roll(0.0).rate;
  s.set_initial_velocity([&](const Vec2& X) {
    const Vec2 r = X - frame.centre();
    return Vec2(w0 * r.y(), -w0 * r.x());
  });
  // (the kinetic energy passes through zero at the roll's turning points: the bound is on the
  // largest strain energy against the largest kinetic energy of the run)
  double worst = 0, largest = 0, strain = 0, kinetic = 0;
  for (int n = 1; n * dt <= t_end + 1e-12; ++n) {
    body(n * dt);
    s.step(dt);
    for (int k = 0; k < s.num_nodes(); ++k) {
      const Vec2 X = s.reference_position(k);
      const Vec2 exact = frame.to_frame(X, n * dt) - X;
      worst = std::max(worst, (s.displacement(k) - exact).norm());
      largest = std::max(largest, exact.norm());
    }
    strain = std::max(strain, s.strain_energy());
    kinetic = std::max(kinetic, s.kinetic_energy());
  }
  const double strain_over_kinetic = strain / kinetic;
  std::printf("[fem frame] rigid roll: max node error %.3e m of %.3e m (%.3f %%), max strain / max kinetic energy %.2e\n",
              worst, largest, 100 * worst / largest, strain_over_kinetic);
  EXPECT_LT(worst, 0.01 * largest);
  EXPECT_LT(strain_over_kinetic, 1e-3);
}
