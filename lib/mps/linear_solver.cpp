#include "mps/linear_solver.hpp"

#include "mps/amg_solver.hpp"

#include <Eigen/CholmodSupport>
#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCore>
#include <cmath>

namespace mpsfem::mps {

using RowMat = Eigen::SparseMatrix<double, Eigen::RowMajor, int>;
using ColMat = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;

struct LinearSolver::EigenSolvers {
  RowMat a;
  ColMat ac;
  // Lower|Upper on a row-major matrix: Eigen's SpMV then runs in parallel with OpenMP.
  Eigen::ConjugateGradient<RowMat, Eigen::Lower | Eigen::Upper, Eigen::DiagonalPreconditioner<double>> cg_jacobi;
  Eigen::ConjugateGradient<RowMat, Eigen::Lower | Eigen::Upper,
                           Eigen::IncompleteCholesky<double, Eigen::Lower, Eigen::AMDOrdering<int>>> cg_ic;
  Eigen::CholmodSupernodalLLT<ColMat, Eigen::Lower> cholmod;
  std::vector<int> last_row_start, last_col;  // pattern of the last symbolic analysis
  bool analysed = false;
  long reuses = 0;
};

LinearSolver::LinearSolver(PpeSolver kind, const AmgOptions& amg)
    : kind_(kind), eigen_(std::make_unique<EigenSolvers>()),
      amg_(kind == PpeSolver::amg ? std::make_unique<AmgSolver>(amg) : nullptr) {}
LinearSolver::~LinearSolver() = default;
LinearSolver::LinearSolver(LinearSolver&&) noexcept = default;
LinearSolver& LinearSolver::operator=(LinearSolver&&) noexcept = default;
long LinearSolver::symbolic_reuses() const { return eigen_->reuses; }
void LinearSolver::archive(StateArchive& a) {
  if (amg_) amg_->archive(a);  // the other solvers keep no state between solves that changes an answer
}

double relative_residual(const CsrSystem& a, const std::vector<double>& x) {
  double rr = 0, bb = 0;
#pragma omp parallel for schedule(static) reduction(+ : rr, bb)
  for (int i = 0; i < a.n; ++i) {
    double s = a.rhs[i];
    for (int k = a.row_start[i]; k < a.row_start[i + 1]; ++k) s -= a.val[k] * x[a.col[k]];
    rr += s * s;
    bb += a.rhs[i] * a.rhs[i];
  }
  return bb > 0 ? std::sqrt(rr / bb) : std::sqrt(rr);
}

SolveResult LinearSolver::pcg_jacobi(const CsrSystem& a, std::vector<double>& x, double tol, int maxit) {
  const int n = a.n;
  r_.resize(n), z_.resize(n), p_.resize(n), q_.resize(n), inv_diag_.resize(n);  // no-op once sized
  SolveResult res;
  double bb = 0, rz = 0, rr = 0;
#pragma omp parallel for schedule(static) reduction(+ : bb, rz, rr)
  for (int i = 0; i < n; ++i) {
    double s = a.rhs[i], d = 1;
    for (int k = a.row_start[i]; k < a.row_start[i + 1]; ++k) {
      s -= a.val[k] * x[a.col[k]];
      if (a.col[k] == i) d = a.val[k];
    }
    inv_diag_[i] = 1.0 / d;
    r_[i] = s;
    z_[i] = s * inv_diag_[i];
    p_[i] = z_[i];
    bb += a.rhs[i] * a.rhs[i];
    rz += s * z_[i];
    rr += s * s;
  }
  if (bb == 0) {  // b = 0: the solution is 0
    std::fill(x.begin(), x.end(), 0.0);
    res.converged = true;
    return res;
  }
  const double stop = tol * tol * bb;
  res.residual = std::sqrt(rr / bb);
  if (rr <= stop) return res.converged = true, res;
  for (int it = 1; it <= maxit; ++it) {
    double pq = 0;
#pragma omp parallel for schedule(static) reduction(+ : pq)
    for (int i = 0; i < n; ++i) {
      double s = 0;
      for (int k = a.row_start[i]; k < a.row_start[i + 1]; ++k) s += a.val[k] * p_[a.col[k]];
      q_[i] = s;
      pq += p_[i] * s;
    }
    const double alpha = rz / pq;
    double rz_new = 0;
    rr = 0;
#pragma omp parallel for schedule(static) reduction(+ : rz_new, rr)
    for (int i = 0; i < n; ++i) {
      x[i] += alpha * p_[i];
      r_[i] -= alpha * q_[i];
      z_[i] = r_[i] * inv_diag_[i];
      rz_new += r_[i] * z_[i];
      rr += r_[i] * r_[i];
    }
    res.iterations = it;
    res.residual = std::sqrt(rr / bb);
    if (rr <= stop) return res.converged = true, res;
    const double beta = rz_new / rz;
    rz = rz_new;
#pragma omp parallel for schedule(static)
    for (int i = 0; i < n; ++i) p_[i] = z_[i] + beta * p_[i];
  }
  return res;
}

SolveResult LinearSolver::solve(const CsrSystem& a, std::vector<double>& x, double tol, int maxit) {
  x.resize(a.n);
  if (kind_ == PpeSolver::cg_jacobi) return pcg_jacobi(a, x, tol, maxit);
  if (kind_ == PpeSolver::amg) return amg_->solve(a, x, tol, maxit);

  auto& e = *eigen_;
  SolveResult res;
  Eigen::Map<const Eigen::VectorXd> b(a.rhs.data(), a.n);
  Eigen::Map<Eigen::VectorXd> xv(x.data(), a.n);
  if (kind_ == PpeSolver::cholmod) {
    // CSR of a symmetric A read as CSC is A itself.
    Eigen::Map<const ColMat> view(a.n, a.n, a.nonzeros(), a.row_start.data(), a.col.data(), a.val.data());
    e.ac = view;
    // The pattern changes whenever a particle gains or loses a neighbour; when it did not
    // (e.g. water at rest) the symbolic analysis (ordering, elimination tree) is reused.
    const bool same = e.analysed && static_cast<int>(e.last_col.size()) == a.nonzeros() &&
                      e.last_row_start == a.row_start &&
                      std::equal(e.last_col.begin(), e.last_col.end(), a.col.begin());
    if (same) {
      ++e.reuses;
    } else {
      e.cholmod.analyzePattern(e.ac);
      e.last_row_start = a.row_start;
      e.last_col.assign(a.col.begin(), a.col.begin() + a.nonzeros());
      e.analysed = true;
    }
    e.cholmod.factorize(e.ac);
    if (e.cholmod.info() != Eigen::Success) return res;  // not converged: not positive definite
    xv = e.cholmod.solve(b);
    res.residual = relative_residual(a, x);
    res.converged = res.residual <= tol;
    return res;
  }
  Eigen::Map<const RowMat> view(a.n, a.n, a.nonzeros(), a.row_start.data(), a.col.data(), a.val.data());
  e.a = view;
  auto run = [&](auto& cg) {
    cg.setTolerance(tol);
    cg.setMaxIterations(maxit);
    cg.compute(e.a);
    Eigen::VectorXd guess = xv;
    xv = cg.solveWithGuess(b, guess);
    res.iterations = static_cast<int>(cg.iterations());
    res.residual = cg.error();
    res.converged = cg.info() == Eigen::Success;
  };
  if (kind_ == PpeSolver::eigen_cg_jacobi) run(e.cg_jacobi);
  else run(e.cg_ic);
  return res;
}

}  // namespace mpsfem::mps
