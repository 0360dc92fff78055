#pragma once
// Solvers for the PPE system A p = b, A symmetric positive definite, stored as CSR (row-major;
// by symmetry the same arrays are also A in CSC, which is how CHOLMOD receives it).
#include <memory>
#include <vector>

#include "core/state_archive.hpp"
#include "mps/parameters.hpp"

namespace mpsfem::mps {

struct CsrSystem {
  int n = 0;
  std::vector<int> row_start;  // n + 1
  std::vector<int> col;        // sorted within each row
  std::vector<double> val;
  std::vector<double> rhs;     // b
  int nonzeros() const { return row_start.empty() ? 0 : row_start[n]; }
};

struct SolveResult {
  int iterations = 0;     // CG iterations (0 for the direct solver)
  double residual = 0.0;  // |b - A x| / |b| on exit [-]
  bool converged = false;
};

class AmgSolver;

class LinearSolver {
public:
  /// amg: settings of PpeSolver::amg (ignored by the others).
  explicit LinearSolver(PpeSolver kind = PpeSolver::cg_jacobi, const AmgOptions& amg = {});
  ~LinearSolver();
  LinearSolver(LinearSolver&&) noexcept;
  LinearSolver& operator=(LinearSolver&&) noexcept;

  /// x: initial guess on entry (ignored by the direct solver), solution on exit.
  SolveResult solve(const CsrSystem& a, std::vector<double>& x, double tolerance, int max_iterations);
  PpeSolver kind() const { return kind_; }
  /// Times the CHOLMOD symbolic analysis was skipped because the pattern was unchanged.
  long symbolic_reuses() const;
  /// What carries over between solves (the AMG hierarchy's reuse cycle), for a restarted run.
  void archive(StateArchive& a);

private:
  PpeSolver kind_;
  // own PCG work vectors, sized once
  std::vector<double> r_, z_, p_, q_, inv_diag_;
  struct EigenSolvers;
  std::unique_ptr<EigenSolvers> eigen_;
  std::unique_ptr<AmgSolver> amg_;  // PpeSolver::amg only (it starts MPI)
  SolveResult pcg_jacobi(const CsrSystem& a, std::vector<double>& x, double tol, int maxit);
};

/// |b - A x| / |b| (|b| = 0: |A x|), OpenMP.
double relative_residual(const CsrSystem& a, const std::vector<double>& x);

}  // namespace mpsfem::mps
