#include "mps/amg_solver.hpp"

#include <HYPRE.h>
#include <HYPRE_krylov.h>
#include <HYPRE_parcsr_ls.h>
#include <mpi.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <numeric>
#include <stdexcept>
#include <string>
#include <utility>

namespace mpsfem::mps {
namespace {

/// MPI for hypre, once per process. Started by mpirun (OMPI_COMM_WORLD_SIZE set), Open MPI is
/// left as configured; otherwise it is a singleton and, unless the user set them:
///  - ess_singleton_isolated: no orted daemon. The daemon's PMIx server needs a network
///    interface: without one (e.g. `unshare -n`) MPI_Init aborts ("The PMIx server's listener
///    thread failed to start").
///  - btl = self: the only transport a one-process communicator needs.
///  - if = ^posix_ipv4,linux_ipv6: no interface discovery, which has nothing to discover with
///    btl = self and prints "opal_ifinit: unable to find network interfaces" without a network.
///  - orte_tmpdir_base = a directory of the process's own (mkdtemp under $TMPDIR or /tmp), removed
///    at exit. Open MPI 4.1 makes its session tree's top level, /tmp/ompi.<host>.<uid>, on every
///    start and removes it when the last process leaves; two processes making it at the same
///    instant abort the one that loses ("A call to mkdir was unable to create the desired
///    directory ... File exists", open-mpi/ompi#8510). It failed a unit test in CI twice (sessions
///    27 and 28), when ctest started two tests together; validate --jobs starts runs the same way.
/// Finalised at exit.
std::string own_session_base;  // removed at exit; empty when the user chose the directory

void ensure_mpi() {
  static std::once_flag once;
  std::call_once(once, [] {
    int started = 0;
    MPI_Initialized(&started);
    if (started) return;  // the host program owns MPI
    if (!std::getenv("OMPI_COMM_WORLD_SIZE")) {
      setenv("OMPI_MCA_ess_singleton_isolated", "1", 0);
      setenv("OMPI_MCA_btl", "self", 0);
      setenv("OMPI_MCA_if", "^posix_ipv4,linux_ipv6", 0);
      if (!std::getenv("OMPI_MCA_orte_tmpdir_base")) {
        const char* tmp = std::getenv("TMPDIR");
        std::string dir = std::string(tmp && *tmp ? tmp : "/tmp") + "/mpsfem-ompi-XXXXXX";
        if (mkdtemp(dir.data())) {  // else Open MPI's default (and its race)
          own_session_base = dir;
          setenv("OMPI_MCA_orte_tmpdir_base", dir.c_str(), 1);
        }
      }
    }
    int provided = 0;  // only the thread that calls hypre calls MPI; hypre itself is not threaded
    MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);  // errors abort (MPI default)
    HYPRE_Init();
    std::atexit([] {
      int done = 0;
      MPI_Finalized(&done);
      if (!done) HYPRE_Finalize(), MPI_Finalize();
      std::error_code ignored;  // a directory left behind is only litter in /tmp
      if (!own_session_base.empty()) std::filesystem::remove_all(own_session_base, ignored);
    });
  });
}

// The PCG's preconditioner setup: none, the hierarchy is built (or reused) before the solve.
HYPRE_Int no_setup(HYPRE_Solver, HYPRE_ParCSRMatrix, HYPRE_ParVector, HYPRE_ParVector) { return 0; }

HYPRE_ParCSRMatrix parcsr(HYPRE_IJMatrix m) {
  void* o = nullptr;
  HYPRE_IJMatrixGetObject(m, &o);
  return static_cast<HYPRE_ParCSRMatrix>(o);
}

HYPRE_ParVector parvec(HYPRE_IJVector v) {
  void* o = nullptr;
  HYPRE_IJVectorGetObject(v, &o);
  return static_cast<HYPRE_ParVector>(o);
}

}  // namespace

struct AmgSolver::Hypre {
  AmgOptions opt;
  int n = -1;
  std::vector<HYPRE_Int> rows, ncols, zeros;  // 0..n-1; entries per row; n zeros
  HYPRE_IJVector b = nullptr, x = nullptr;
  // This solve's matrix, freed after it: hypre's BoomerAMGSolve puts the matrix it is given on
  // level 0, so a hierarchy never touches the matrix it was built from after the setup (checked
  // with valgrind over reused hierarchies: no access to freed memory). Saves a copy of A.
  HYPRE_IJMatrix a = nullptr;
  HYPRE_Solver amg = nullptr, pcg = nullptr;
  int solves_since_setup = 0;
  long setups = 0;
  CsrSystem setup_matrix;  // the matrix of the current hierarchy (archive(): a restart rebuilds it)

  ~Hypre() {
    int done = 0;
    MPI_Finalized(&done);
    if (done) return;  // hypre's memory went with the process teardown
    drop_hierarchy();
    drop_vectors();
  }
  void drop_hierarchy() {
    if (amg) HYPRE_BoomerAMGDestroy(amg), amg = nullptr;
  }
  void drop_vectors() {
    if (pcg) HYPRE_ParCSRPCGDestroy(pcg), pcg = nullptr;
    if (b) HYPRE_IJVectorDestroy(b), b = nullptr;
    if (x) HYPRE_IJVectorDestroy(x), x = nullptr;
  }
  HYPRE_IJVector make_vector() const {
    HYPRE_IJVector v = nullptr;
    HYPRE_IJVectorCreate(MPI_COMM_SELF, 0, n - 1, &v);
    HYPRE_IJVectorSetObjectType(v, HYPRE_PARCSR);
    HYPRE_IJVectorInitialize(v);
    HYPRE_IJVectorAssemble(v);
    return v;
  }
  void resize(int size) {  // the unknowns change only when particles are added
    drop_hierarchy();
    drop_vectors();
    n = size;
    rows.resize(n), ncols.resize(n), zeros.assign(n, 0);
    std::iota(rows.begin(), rows.end(), 0);
    b = make_vector(), x = make_vector();
    HYPRE_ParCSRPCGCreate(MPI_COMM_SELF, &pcg);
    HYPRE_PCGSetTwoNorm(pcg, 1);  // stop on |r|_2 / |b|_2, as the other solvers
    HYPRE_PCGSetPrintLevel(pcg, 0);
  }
  void load_matrix(const CsrSystem& s) {
    for (int i = 0; i < n; ++i) ncols[i] = s.row_start[i + 1] - s.row_start[i];
    HYPRE_IJMatrixCreate(MPI_COMM_SELF, 0, n - 1, 0, n - 1, &a);
    HYPRE_IJMatrixSetObjectType(a, HYPRE_PARCSR);
    HYPRE_IJMatrixSetDiagOffdSizes(a, ncols.data(), zeros.data());  // one process: no off-diagonal block
    HYPRE_IJMatrixInitialize(a);
    HYPRE_IJMatrixSetValues(a, n, ncols.data(), rows.data(), s.col.data(), s.val.data());
    HYPRE_IJMatrixAssemble(a);
  }
  void build_hierarchy() {
    drop_hierarchy();
    HYPRE_BoomerAMGCreate(&amg);
    HYPRE_BoomerAMGSetPrintLevel(amg, 0);
    HYPRE_BoomerAMGSetMaxIter(amg, 1);  // a preconditioner: one V-cycle from a zero guess
    HYPRE_BoomerAMGSetTol(amg, 0.0);
    using O = AmgOptions;
    HYPRE_BoomerAMGSetCoarsenType(amg, opt.coarsening == O::Coarsening::hmis   ? 10
                                       : opt.coarsening == O::Coarsening::pmis ? 8
                                                                               : 6);
    HYPRE_BoomerAMGSetInterpType(amg, opt.interpolation == O::Interpolation::ext_i ? 6 : 0);
    HYPRE_BoomerAMGSetPMaxElmts(amg, 4);  // hypre's recommendation with HMIS/PMIS + ext+i
    HYPRE_BoomerAMGSetStrongThreshold(amg, opt.strong_threshold);
    // hypre relax codes, down / up: 3 / 4 hybrid Gauss-Seidel forward / backward, 6 / 6 hybrid
    // symmetric GS, 13 / 14 l1 GS forward / backward. Down and up mirror each other so the
    // V-cycle is symmetric (CG needs a symmetric preconditioner); the coarsest level is solved
    // exactly (9). 3, 4, 6 read the diagonal of the matrix they are given at solve time.
    const auto [down, up] = opt.smoother == O::Smoother::gauss_seidel           ? std::pair{3, 4}
                            : opt.smoother == O::Smoother::symmetric_gauss_seidel ? std::pair{6, 6}
                                                                                  : std::pair{13, 14};
    HYPRE_BoomerAMGSetCycleRelaxType(amg, down, 1);
    HYPRE_BoomerAMGSetCycleRelaxType(amg, up, 2);
    HYPRE_BoomerAMGSetCycleRelaxType(amg, 9, 3);
    HYPRE_BoomerAMGSetup(amg, parcsr(a), parvec(b), parvec(x));
    solves_since_setup = 0;
    ++setups;
  }
};

AmgSolver::AmgSolver(const AmgOptions& options) : h_(std::make_unique<Hypre>()) {
  if (options.setup_interval < 1) throw std::invalid_argument("AmgOptions: setup_interval must be >= 1");
  if (options.setup_interval > 1 && options.smoother == AmgOptions::Smoother::l1_gauss_seidel)
    throw std::invalid_argument(reused_hierarchy_needs);
  ensure_mpi();
  h_->opt = options;
}
AmgSolver::~AmgSolver() = default;
long AmgSolver::setups() const { return h_->setups; }

void AmgSolver::archive(StateArchive& a) {
  auto& h = *h_;
  int built = h.amg != nullptr && h.opt.setup_interval > 1;  // interval 1: every solve builds its own
  a.value("hierarchy", built);
  a.value("solves_since_setup", h.solves_since_setup);
  a.value("setups", h.setups);
  if (!built) return;
  auto& m = h.setup_matrix;
  a.value("n", m.n);
  a.integers("row_start", m.row_start);
  a.integers("col", m.col);
  a.doubles("val", m.val);
  if (!a.loading()) return;
  a.expect_size("row_start", m.row_start.size(), static_cast<std::size_t>(m.n) + 1);
  // col and val are buffers at least nonzeros() long (the assembly reuses them)
  a.expect_size("col", std::min(m.col.size(), static_cast<std::size_t>(m.nonzeros())), static_cast<std::size_t>(m.nonzeros()));
  a.expect_size("val", std::min(m.val.size(), static_cast<std::size_t>(m.nonzeros())), static_cast<std::size_t>(m.nonzeros()));
  const int since = h.solves_since_setup;
  const long setups = h.setups;
  if (m.n != h.n) h.resize(m.n);
  h.load_matrix(m);
  h.build_hierarchy();
  HYPRE_IJMatrixDestroy(h.a);
  h.a = nullptr;
  h.solves_since_setup = since, h.setups = setups;
}

SolveResult AmgSolver::solve(const CsrSystem& s, std::vector<double>& x, double tol, int maxit) {
  auto& h = *h_;
  SolveResult res;
  x.resize(s.n);
  double bb = 0;
  for (int i = 0; i < s.n; ++i) bb += s.rhs[i] * s.rhs[i];
  if (bb == 0) {  // b = 0: the solution is 0 (hypre returns it too, but reports no convergence)
    std::fill(x.begin(), x.end(), 0.0);
    res.converged = true;
    return res;
  }
  if (s.n != h.n) h.resize(s.n);
  h.load_matrix(s);
  if (!h.amg || h.solves_since_setup >= h.opt.setup_interval) {
    h.build_hierarchy();
    if (h.opt.setup_interval > 1) {  // copy-assignment: the buffers are reused
      h.setup_matrix.n = s.n;
      h.setup_matrix.row_start = s.row_start;
      h.setup_matrix.col = s.col;
      h.setup_matrix.val = s.val;
    }
  }
  ++h.solves_since_setup;
  HYPRE_IJVectorSetValues(h.b, h.n, h.rows.data(), s.rhs.data());
  HYPRE_IJVectorSetValues(h.x, h.n, h.rows.data(), x.data());
  HYPRE_PCGSetTol(h.pcg, tol);
  HYPRE_PCGSetMaxIter(h.pcg, maxit);
  HYPRE_ParCSRPCGSetPrecond(h.pcg, HYPRE_BoomerAMGSolve, no_setup, h.amg);
  const auto A = parcsr(h.a);
  const auto B = parvec(h.b), X = parvec(h.x);
  HYPRE_ParCSRPCGSetup(h.pcg, A, B, X);
  HYPRE_ParCSRPCGSolve(h.pcg, A, B, X);
  HYPRE_Int iterations = 0, converged = 0;
  HYPRE_Real residual = 0;
  HYPRE_PCGGetNumIterations(h.pcg, &iterations);
  HYPRE_PCGGetFinalRelativeResidualNorm(h.pcg, &residual);
  HYPRE_PCGGetConverged(h.pcg, &converged);
  const bool failed = HYPRE_GetError() != 0;  // non-convergence, breakdown, or a failed setup
  HYPRE_ClearAllErrors();
  HYPRE_IJVectorGetValues(h.x, h.n, h.rows.data(), x.data());
  HYPRE_IJMatrixDestroy(h.a);
  h.a = nullptr;
  res.iterations = iterations;
  res.residual = residual;
  res.converged = converged && !failed && residual <= tol;
  return res;
}

}  // namespace mpsfem::mps
