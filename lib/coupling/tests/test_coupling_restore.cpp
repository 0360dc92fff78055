// Sub-iterated coupling needs the fluid and the structure put back exactly to step n before every
// sub-iteration: the same trial state must give the same step, however many trials came between.
#include <gtest/gtest.h>

#include "coupling/fluid_structure_interface.hpp"
#include "coupling_test_meshes.hpp"
#include "mps/fluid.hpp"

using namespace mpsfem;
using namespace mpsfem::coupling;

namespace {
constexpr double L = 0.2, H = 0.02, dp = 0.005, dt = 1e-4;

struct Scene {
  fem::Structure<2> s;
  FluidStructureInterface<2> iface;
  mps::Fluid<2> fluid;

  // shortcuts: the retried-step ones (PPE from the last try's solution, neighbour lists from a
  // superset), which make a retry equal to a fresh step only to the solver's tolerance: off for the
  // bit-for-bit tests of restore_state.
  static mps::Parameters<2> parameters(bool shortcuts) {
    mps::Parameters<2> prm;
    prm.dp = dp;
    prm.dt_fixed = dt;
    prm.ppe_retry_guess = shortcuts;
    prm.search_skin = shortcuts ? 0.1 : 0.0;
    prm.viscosity = 1e-6;  // the viscous term reads the previous step's neighbour lists
    // Jacobi-CG: deterministic in the matrix alone (BoomerAMG reuses a hierarchy set up for an
    // earlier matrix, which changes the iterates within the PPE tolerance, not bit for bit).
    prm.solver = mps::PpeSolver::cg_jacobi;
    return prm;
  }
  static CouplingOptions options() {
    CouplingOptions o;
    o.particles.dp = dp;
    return o;
  }
  explicit Scene(bool shortcuts = false)
      : s(fem::Structure<2>(test::plate(H / 2, L, H).mesh(), fem::StVenantKirchhoff{1e7, 0.4, 1100.0})),
        iface(s, "top", options()), fluid(parameters(shortcuts)) {
    iface.attach(fluid, "plate");
    fluid.add_fluid_box(Vec2(0, H), Vec2(L, H + 0.04));
  }
  // One serial staggered step (the structure's state at n on the interface).
  void staggered_step() {
    iface.move_particles(s, fluid);
    fluid.step(dt);
    iface.collect_loads(s, fluid);
    iface.apply_loads(s);
    s.step(dt);
  }
  // What each restore test starts from: three staggered steps (a moving state with built neighbour
  // lists), the state at n saved, and one try of the trial u_n + dt v_n.
  struct FirstTry {
    mps::Fluid<2>::State fluid_n;
    fem::Structure<2>::State structure_n;
    Eigen::VectorXd trial;
  };
  FirstTry first_try() {
    for (int k = 0; k < 3; ++k) staggered_step();
    FirstTry f{fluid.state(), s.state(), s.displacements() + dt * s.velocities()};
    evaluate(f.trial);
    return f;
  }
  // One sub-iteration: the interface at a trial displacement at n+1, fluid, loads, structure.
  void evaluate(const Eigen::VectorXd& trial) {
    iface.move_particles_to(s, trial, s.newmark_velocity(trial, dt), fluid);
    fluid.step(dt);
    iface.collect_loads(s, fluid);
    iface.apply_loads(s);
    s.step(dt);
  }
};

double max_difference(const std::vector<Vec2>& a, const std::vector<Vec2>& b) {
  double m = 0;
  for (std::size_t i = 0; i < a.size(); ++i) m = std::max(m, (a[i] - b[i]).lpNorm<Eigen::Infinity>());
  return m;
}
}  // namespace

TEST(couplingRestore, SameTrialGivesTheSameStepBitForBit) {
  Scene sc;
  const auto [fluid_n, structure_n, trial] = sc.first_try();
  const Eigen::VectorXd d1 = sc.s.displacements(), v1 = sc.s.velocities();
  const std::vector<Vec2> x1 = sc.fluid.positions();
  const std::vector<double> p1 = sc.fluid.pressure();
  ASSERT_GT((d1 - structure_n.u).norm(), 0.0);

  // Another trial in between, then back to the first.
  sc.fluid.restore_state(fluid_n);
  sc.s.restore_state(structure_n);
  sc.evaluate(trial + Eigen::VectorXd::Constant(trial.size(), 1e-5));
  sc.fluid.restore_state(fluid_n);
  sc.s.restore_state(structure_n);
  EXPECT_EQ(sc.fluid.time(), fluid_n.time);
  EXPECT_EQ(sc.fluid.step_count(), fluid_n.step);
  sc.evaluate(trial);
  EXPECT_EQ((sc.s.displacements() - d1).lpNorm<Eigen::Infinity>(), 0.0);
  EXPECT_EQ((sc.s.velocities() - v1).lpNorm<Eigen::Infinity>(), 0.0);
  EXPECT_EQ(max_difference(sc.fluid.positions(), x1), 0.0);
  EXPECT_TRUE(sc.fluid.pressure() == p1);
}

TEST(couplingRestore, SameTrialWithTheRetryShortcutsGivesTheSameStepToTheSolverTolerance) {
  Scene sc(true);
  const auto [fluid_n, structure_n, trial] = sc.first_try();
  const Eigen::VectorXd d1 = sc.s.displacements();
  const std::vector<double> p1 = sc.fluid.pressure();
  sc.fluid.restore_state(fluid_n);
  sc.s.restore_state(structure_n);
  sc.evaluate(trial + Eigen::VectorXd::Constant(trial.size(), 1e-5));
  sc.fluid.restore_state(fluid_n);
  sc.s.restore_state(structure_n);
  sc.evaluate(trial);  // starts its PPE from the other trial's solution, lists from the superset
  const double dd = (sc.s.displacements() - d1).norm() / (d1 - structure_n.u).norm();
  double dp_max = 0, p_max = 0;
  for (std::size_t i = 0; i < p1.size(); ++i)
    dp_max = std::max(dp_max, std::abs(sc.fluid.pressure()[i] - p1[i])), p_max = std::max(p_max, std::abs(p1[i]));
  std::printf("[retry shortcuts] |d - d1| / |d1 - u_n| = %.2e, max |p - p1| / max |p1| = %.2e\n", dd, dp_max / p_max);
  // why 1e-6 and 1e-7: the PPE is solved to 1e-8 of |b| either way (Jacobi-CG here), so the two
  // pressures differ by that residual through the matrix's conditioning, and the step's displacement
  // increment sees it through the load. Measured 1.1e-8 and 1.0e-9: the bounds leave 100x for
  // another platform's round-off; a missed restore differs by 1e-3 or more (the test below).
  EXPECT_LT(dp_max / p_max, 1e-6);
  EXPECT_LT(dd, 1e-7);
}

TEST(couplingRestore, IncompleteRestoresAreDetected) {
  // The wrong variants the test above guards against: the structure or the fluid not restored.
  // Each changes the repeated step. (The neighbour lists are in the state too: over these few steps
  // from rest they are identical before and after a step, so a test of them would not bite here.)
  Scene sc;
  const auto [fluid_n, structure_n, trial] = sc.first_try();
  const Eigen::VectorXd d1 = sc.s.displacements();
  const std::vector<Vec2> x1 = sc.fluid.positions();

  sc.fluid.restore_state(fluid_n);  // structure left at n+1
  sc.evaluate(trial);
  EXPECT_GT((sc.s.displacements() - d1).lpNorm<Eigen::Infinity>(), 0.0);

  sc.s.restore_state(structure_n);  // fluid left at n+1
  sc.evaluate(trial);
  EXPECT_GT(max_difference(sc.fluid.positions(), x1), 0.0);
}

TEST(couplingRestore, NewmarkVelocityOfTheStepsOwnResult) {
  // The trial velocity is the one the structure's step gives for the same displacement.
  Scene sc;
  for (int k = 0; k < 2; ++k) sc.staggered_step();
  const auto n = sc.s.state();
  sc.staggered_step();
  const Eigen::VectorXd u1 = sc.s.displacements(), v1 = sc.s.velocities();
  sc.s.restore_state(n);
  EXPECT_LE((sc.s.newmark_velocity(u1, dt) - v1).lpNorm<Eigen::Infinity>(), 1e-12 * v1.lpNorm<Eigen::Infinity>());
  EXPECT_THROW(sc.s.restore_state(fem::Structure<2>::State{}), std::invalid_argument);
}
