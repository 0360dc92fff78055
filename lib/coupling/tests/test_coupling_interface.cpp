// FluidStructureInterface with a real mps::Fluid: the boundary group follows the structure, the
// loads of a few fluid steps are audited, and the paper's n^F agrees with -n^S under still water.
#include <gtest/gtest.h>

#include <cmath>

#include "coupling/fluid_normals.hpp"
#include "coupling/fluid_structure_interface.hpp"
#include "coupling_test_meshes.hpp"
#include "mps/fluid.hpp"

using namespace mpsfem;
using namespace mpsfem::coupling;

namespace {
constexpr double L = 0.2, H = 0.05, dp = 0.005;

mps::Parameters<2> fluid_parameters() {
  mps::Parameters<2> prm;
  prm.dp = dp;
  prm.dt_fixed = 1e-4;
  return prm;
}
}  // namespace

TEST(couplingInterface, BoundaryGroupFollowsTheStructure) {
  fem::Structure<2> s = test::plate(H / 4, L);
  CouplingOptions o;
  o.particles.dp = dp;
  FluidStructureInterface<2> iface(s, "top", o);
  mps::Fluid<2> fluid(fluid_parameters());
  const int g = iface.attach(fluid, "plate");
  ASSERT_EQ(fluid.group(g).count, iface.particles().size());
  Eigen::VectorXd u = Eigen::VectorXd::Zero(s.num_dofs());
  for (int n = 0; n < s.num_nodes(); ++n) u[2 * n + 1] = -1e-4;
  s.set_displacement(u);
  iface.move_particles(s, fluid);
  const auto& grp = fluid.group(g);
  for (std::size_t j = 0; j < grp.count; ++j)  // SFBI translation: round-off (1e-15 m)
    EXPECT_NEAR((fluid.positions()[grp.first + j] - iface.particles().particles()[j].reference - Vec2(0, -1e-4)).norm(),
                0.0, 1e-15);
}

// Water 5 cm deep on the plate (no side walls: the ends slump, a few steps only).
TEST(couplingInterface, LoadsOfAFewFluidStepsAreAudited) {
  fem::Structure<2> s = test::plate(H / 4, L);
  std::vector<double> first_steps[2];  // nodal y totals per interpolation
  for (Interpolation m : {Interpolation::sfbi, Interpolation::kfbi}) {
    CouplingOptions o;
    o.particles.dp = dp;
    o.interpolation = m;
    o.re = 2 * dp;
    o.load_window = 2;
    FluidStructureInterface<2> iface(s, "top", o);
    mps::Fluid<2> fluid(fluid_parameters());
    const int g = iface.attach(fluid, "plate");
    fluid.add_fluid_box(Vec2(0, H), Vec2(L, H + 0.05));
    // n^F before any step, on the initial lattice: wall particles farther than r_e from the
    // ends have x-symmetric fluid neighbourhoods, so n^F = (0, -1) = -n^S to round-off.
    const auto d = structure_traction_directions(iface.particles(), s);
    const auto nF = fluid_normals(fluid, g, iface.particles(), 2.1 * dp, std::span<const Vec2>(d));
    for (std::size_t j = 0; j < nF.size(); ++j) {
      const double x = iface.particles().patches()[j].point.x();
      if (x > 3 * dp && x < L - 3 * dp) {
        EXPECT_NEAR((nF[j] - Vec2(0, -1)).norm(), 0.0, 1e-12) << "x = " << x;
      }
    }
    for (int step = 0; step < 4; ++step) {
      iface.move_particles(s, fluid);
      fluid.step();
      const ForceAudit<2> a = iface.collect_loads(s, fluid);
      // loads push down; SFBI conserves the pressure integral to round-off
      EXPECT_LE(a.nodal_total.y(), 0.0);
      // The water block's weight, rho g h L = 98.1 N/m, is the upper bound of what the interface can
      // carry; it carries less (measured 0.74 W in the first four steps) because the block has no
      // side walls: its pressure falls to zero over r_e at both free ends and over dp/2 at the top.
      // 0.6 W fails a load that is lost or halved; every load zero fails by far.
      const double weight = 1000.0 * 9.81 * 0.05 * L;
      EXPECT_LT(a.nodal_total.y(), -0.6 * weight) << "step " << step;
      EXPECT_GT(a.nodal_total.y(), -weight) << "step " << step;
      first_steps[static_cast<int>(m)].push_back(a.nodal_total.y());
      EXPECT_NEAR(a.pressure_integral.y(), -a.pressure_magnitude, 1e-12 * a.pressure_magnitude);
      if (m == Interpolation::sfbi) {
        EXPECT_NEAR((a.nodal_total - a.pressure_integral).norm(), 0.0, 1e-12 * a.pressure_magnitude);
      }
      if (iface.loads_ready()) iface.apply_loads(s);
      EXPECT_EQ(iface.loads_ready(), false);
    }
    // the (unsteady, first-steps) wall pressure is positive somewhere under the water
    double pmax = 0;
    for (double p : fluid.pressures(g)) pmax = std::max(pmax, p);
    EXPECT_GT(pmax, 0.0);
  }
  // SFBI and KFBI distribute the same pressures: their totals agree (measured 0.1 %), why 1 %:
  // KFBI's kernel weights differ from SFBI's element shape functions at the block's free ends
  for (std::size_t k = 0; k < first_steps[0].size(); ++k)
    EXPECT_NEAR(first_steps[1][k], first_steps[0][k], 0.01 * std::abs(first_steps[0][k])) << "step " << k;
}

// The plate pulled away from the water at 1 m/s (move_particles_to with that velocity): the PPE
// answers with suction on the wall particles, which the fluid clamps to 0. pressures() is the
// clamped solved_pressures(); unclamped_load loads the plate with the suction (it pulls the plate
// back up, against its motion), the default load with the clamped pressure (no pull at all).
TEST(couplingInterface, UnclampedLoadCarriesTheSuction) {
  fem::Structure<2> s = test::plate(H / 4, L);
  for (bool unclamped : {false, true}) {
    CouplingOptions o;
    o.particles.dp = dp;
    o.unclamped_load = unclamped;
    FluidStructureInterface<2> iface(s, "top", o);
    mps::Fluid<2> fluid(fluid_parameters());
    const int g = iface.attach(fluid, "plate");
    fluid.add_fluid_box(Vec2(0, H), Vec2(L, H + 0.05));
    Eigen::VectorXd v = Eigen::VectorXd::Zero(s.num_dofs());
    for (int n = 0; n < s.num_nodes(); ++n) v[2 * n + 1] = -1.0;
    iface.move_particles_to(s, s.displacements(), v, fluid);
    fluid.step();
    const auto clamped = fluid.pressures(g), solved = fluid.solved_pressures(g);
    int suction = 0;
    for (std::size_t j = 0; j < iface.particles().wall_count(); ++j) {
      EXPECT_EQ(clamped[j], std::max(0.0, solved[j])) << j;
      suction += solved[j] < 0;
    }
    // nearly the whole face is in suction (added mass: ~rho h (1 m/s) / dt = 5e5 Pa for h = 5 cm)
    EXPECT_GT(suction, static_cast<int>(iface.particles().wall_count()) / 2);
    const ForceAudit<2> a = iface.collect_loads(s, fluid);
    std::printf("[unclamped load] %s: %d of %zu wall particles in suction, nodal force y %+.4g N/m\n",
                unclamped ? "solved " : "clamped", suction, iface.particles().wall_count(), a.nodal_total.y());
    if (unclamped) {
      EXPECT_GT(a.nodal_total.y(), 0.0);  // pulled up
    } else {
      EXPECT_LE(a.nodal_total.y(), 0.0);  // pushed down or nothing
    }
  }
}
