// PpeSolver::amg (hypre BoomerAMG-preconditioned PCG) against the own Jacobi-CG, and its failures.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "core/error.hpp"
#include "mps/amg_solver.hpp"
#include "still_water_fixture.hpp"

using namespace mpsfem::mps;

namespace {

// 5-point Laplacian on an m x m lattice (Dirichlet outside) plus `shift` on the diagonal: SPD for
// shift > -8 sin^2(pi / (2 (m + 1))), indefinite below. A smooth + rough right-hand side.
CsrSystem lattice(int m, double shift = 0.0) {
  CsrSystem a;
  a.n = m * m;
  a.row_start.push_back(0);
  for (int j = 0; j < m; ++j)
    for (int i = 0; i < m; ++i) {
      const int r = j * m + i;
      auto add = [&](int c, double v) { a.col.push_back(c), a.val.push_back(v); };
      if (j > 0) add(r - m, -1);
      if (i > 0) add(r - 1, -1);
      add(r, 4 + shift);
      if (i < m - 1) add(r + 1, -1);
      if (j < m - 1) add(r + m, -1);
      a.row_start.push_back(static_cast<int>(a.col.size()));
      a.rhs.push_back(1.0 + std::sin(0.7 * r));
    }
  return a;
}

double max_abs(const std::vector<double>& v) {
  double m = 0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}

}  // namespace

TEST(mps_Amg, MatchesJacobiCgOnLatticePoisson) {
  const CsrSystem a = lattice(60);
  const double tol = 1e-10;
  std::vector<double> x_cg(a.n, 0.0), x_amg(a.n, 0.0);
  LinearSolver cg(PpeSolver::cg_jacobi), amg(PpeSolver::amg);
  const SolveResult rc = cg.solve(a, x_cg, tol, 5000);
  const SolveResult ra = amg.solve(a, x_amg, tol, 5000);
  ASSERT_TRUE(rc.converged);
  ASSERT_TRUE(ra.converged);
  // reported residual is the true one (hypre's is recursive; it drifts by rounding only: 10 %)
  EXPECT_LE(relative_residual(a, x_amg), 1.1 * tol);
  EXPECT_NEAR(ra.residual, relative_residual(a, x_amg), 0.1 * tol);
  // |dx| / |x| <= cond(A) * 2 tol; cond of the 60 x 60 Laplacian = cot^2(pi / 122) ~ 1.5e3
  const double cond = std::pow(1.0 / std::tan(M_PI / 122), 2);
  for (int i = 0; i < a.n; ++i) ASSERT_NEAR(x_amg[i], x_cg[i], cond * 2 * tol * max_abs(x_cg)) << "row " << i;
  // multigrid: iterations independent of the lattice size, far fewer than Jacobi-CG's ~ m
  EXPECT_LT(ra.iterations, 20);
  EXPECT_GT(rc.iterations, 5 * ra.iterations);
}

TEST(mps_Amg, WarmStartAndReusedHierarchyStillSolveToTolerance) {
  AmgOptions o;
  o.setup_interval = 3;
  AmgSolver s(o);
  std::vector<double> x(3600, 0.0);
  int first = 0;
  for (int k = 0; k < 3; ++k) {  // three different matrices, one hierarchy (from the first)
    const CsrSystem a = lattice(60, 0.05 * k);
    const SolveResult r = s.solve(a, x, 1e-9, 200);
    ASSERT_TRUE(r.converged) << "solve " << k;
    EXPECT_LE(relative_residual(a, x), 1.1e-9) << "solve " << k;
    if (k == 0) first = r.iterations;
  }
  EXPECT_EQ(s.setups(), 1);
  // the same system again from its own solution: warm start, nothing to do
  const CsrSystem a = lattice(60, 0.1);
  const SolveResult again = s.solve(a, x, 1e-9, 200);
  EXPECT_TRUE(again.converged);
  EXPECT_LT(again.iterations, first);
  EXPECT_EQ(s.setups(), 2);  // fourth solve: interval 3 is up
}

TEST(mps_Amg, IndefiniteSystemIsNotConverged) {
  // shift -0.5: eigenvalues 8 sin^2(.) - 0.5 on both sides of 0 (symmetric, not positive definite)
  const CsrSystem a = lattice(30, -0.5);
  LinearSolver s(PpeSolver::amg);
  std::vector<double> x(a.n, 0.0);
  const SolveResult r = s.solve(a, x, 1e-8, 200);
  EXPECT_FALSE(r.converged);
}

TEST(mps_Amg, UnconvergedPpeStopsTheRunWithNumericalError) {
  for (auto kind : {PpeSolver::cg_jacobi, PpeSolver::amg}) {
    auto prm = test::still_water_parameters();
    prm.solver = kind;
    prm.ppe_max_iterations = 1;  // a still-water PPE from rest needs more than one iteration
    prm.ppe_warm_start = false;
    Fluid<2> f(prm);
    test::fill_still_water(f, 0.2, 0.1);
    try {
      f.step();
      FAIL() << "expected NumericalError, solver " << static_cast<int>(kind);
    } catch (const mpsfem::NumericalError& e) {
      EXPECT_NE(std::string(e.what()).find("PPE did not converge"), std::string::npos) << e.what();
    }
  }
}

TEST(mps_Amg, ReusedHierarchyWithL1SmootherIsRejected) {
  AmgOptions o;
  o.smoother = AmgOptions::Smoother::l1_gauss_seidel;
  o.setup_interval = 1;
  EXPECT_NO_THROW(AmgSolver{o});
  o.setup_interval = 2;  // its cached row norms would be the old matrix's (reused_hierarchy_needs)
  EXPECT_THROW(AmgSolver{o}, std::invalid_argument);
}

// Open MPI's session directories go to a directory of this process's own (open-mpi/ompi#8510: two
// processes starting together raced on /tmp/ompi.<host>.<uid>); it exists while MPI runs.
TEST(mps_Amg, MpiRunsInASessionDirectoryOfItsOwn) {
  const CsrSystem a = lattice(10);
  LinearSolver s(PpeSolver::amg);
  std::vector<double> x(a.n, 0.0);
  ASSERT_TRUE(s.solve(a, x, 1e-8, 200).converged);
  const char* base = std::getenv("OMPI_MCA_orte_tmpdir_base");
  ASSERT_NE(base, nullptr);
  EXPECT_TRUE(std::filesystem::is_directory(base)) << base;
  EXPECT_EQ(std::filesystem::path(base).filename().string().rfind("mpsfem-ompi-", 0), 0u) << base;
}
