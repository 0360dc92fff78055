#pragma once
// PpeSolver::amg: hypre's PCG preconditioned by one BoomerAMG V-cycle per iteration, run on
// MPI_COMM_SELF (one process, the same problem as the other solvers). MPI is initialised on the
// first construction, as a singleton that needs no mpirun, no daemon and no network.
#include <memory>
#include <vector>

#include "core/state_archive.hpp"
#include "mps/linear_solver.hpp"

namespace mpsfem::mps {

/// Why AmgOptions::setup_interval > 1 rules out the l1 smoother: hypre applies a reused hierarchy
/// to the new matrix on the finest level (BoomerAMGSolve replaces level 0 by it), and the l1
/// smoother's row norms are the old matrix's, cached at setup. A row that was a free-surface row
/// (norm 1) and is now an interior one (diagonal ~ 1e5) is then over-relaxed 1e5-fold: the V-cycle
/// is no longer positive definite and CG breaks down (measured: dam break, 5 mm, interval 5).
inline constexpr const char* reused_hierarchy_needs =
    "a hierarchy reused for several solves (amg_setup_interval > 1) needs a smoother that reads "
    "the current matrix: gauss_seidel or symmetric_gauss_seidel, not l1_gauss_seidel";

class AmgSolver {
public:
  explicit AmgSolver(const AmgOptions& options);
  ~AmgSolver();
  AmgSolver(const AmgSolver&) = delete;
  AmgSolver& operator=(const AmgSolver&) = delete;

  /// x: initial guess on entry, solution on exit. Not converged (iteration limit, breakdown,
  /// a failed setup): converged = false, as the other solvers report it.
  SolveResult solve(const CsrSystem& a, std::vector<double>& x, double tolerance, int max_iterations);
  /// Hierarchies built so far (one per setup_interval solves).
  long setups() const;
  /// The hierarchy's place in its reuse cycle and the matrix it was built from (kept for this), so
  /// that a restarted run rebuilds the same hierarchy and solves as the run it continues.
  void archive(StateArchive& a);

private:
  struct Hypre;
  std::unique_ptr<Hypre> h_;
};

}  // namespace mpsfem::mps
