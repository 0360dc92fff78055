// Interface accelerators on a linear fixed point x = H(x) = A x + b whose plain iteration diverges
// (eigenvalues of A in [-3, -1.5], the sign and size of a strong added-mass effect: the fluid's
// reaction opposes and exceeds the structure's own response).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "coupling/interface_accelerator.hpp"

using namespace mpsfem::coupling;

namespace {
constexpr int n = 10;

struct LinearProblem {
  Eigen::MatrixXd A;
  Eigen::VectorXd b, exact;
  explicit LinearProblem(unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    Eigen::MatrixXd M(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) M(i, j) = u(rng);
    const Eigen::MatrixXd Q = Eigen::HouseholderQR<Eigen::MatrixXd>(M).householderQ();
    Eigen::VectorXd lambda(n);
    for (int i = 0; i < n; ++i) lambda[i] = -1.5 - 1.5 * i / (n - 1.0);
    A = Q * lambda.asDiagonal() * Q.transpose();
    b = Eigen::VectorXd::NullaryExpr(n, [&] { return u(rng); });
    exact = (Eigen::MatrixXd::Identity(n, n) - A).lu().solve(b);
  }
  Eigen::VectorXd H(const Eigen::VectorXd& x) const { return A * x + b; }
};

// Evaluations of H until |H(x~) - x~| <= tol |H(x~)| (max_evaluations + 1 if never).
int solve(const LinearProblem& p, InterfaceAccelerator& acc, Eigen::VectorXd& x, int max_evaluations,
          double tol = 1e-10) {
  acc.start_step();
  for (int k = 1; k <= max_evaluations; ++k) {
    const Eigen::VectorXd y = p.H(x);
    if ((y - x).norm() <= tol * y.norm()) {
      x = y;
      return k;
    }
    x = acc.next(x, y);
  }
  return max_evaluations + 1;
}
}  // namespace

TEST(interfaceAccelerator, PlainIterationDiverges) {
  const LinearProblem p(1);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  const double r0 = (p.H(x) - x).norm();
  for (int k = 0; k < 20; ++k) x = p.H(x);
  EXPECT_GT((p.H(x) - x).norm(), 1e3 * r0);  // spectral radius 3: the test problem is a hard one
}

TEST(interfaceAccelerator, AitkenConverges) {
  for (unsigned seed : {1u, 2u, 3u}) {
    const LinearProblem p(seed);
    AitkenRelaxation acc(0.5);
    Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
    const int k = solve(p, acc, x, 200);
    // why 200: one scalar relaxation for a spread spectrum (condition 2 of 1 - lambda) contracts by
    // ~(4 - 2.5)/(4 + 2.5) = 0.23 per iteration at best; 200 leaves room for the dynamic search.
    EXPECT_LE(k, 200) << "seed " << seed;
    EXPECT_LT((x - p.exact).norm(), 1e-8 * p.exact.norm()) << "seed " << seed;
  }
}

TEST(interfaceAccelerator, IqnIlsConvergesInAtMostNPlusTwoEvaluations) {
  for (unsigned seed : {1u, 2u, 3u}) {
    const LinearProblem p(seed);
    IqnIls acc(0.5, 0, 1e-12);
    Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
    // On a linear n-dim problem the n difference columns of n+1 evaluations span the space: the
    // (n+1)-th update is exact, and the (n+2)-th evaluation confirms it.
    const int k = solve(p, acc, x, n + 2);
    EXPECT_LE(k, n + 2) << "seed " << seed;
    EXPECT_LT((x - p.exact).norm(), 1e-8 * p.exact.norm()) << "seed " << seed;
  }
}

TEST(interfaceAccelerator, IqnIlsWithoutItsColumnsFails) {
  // The wrong variant: a filter that drops every column leaves the constant relaxation omega0,
  // which does not converge in n + 2 evaluations (spectral radius of I + 0.5 (A - I) is 1).
  const LinearProblem p(1);
  IqnIls acc(0.5, 0, 2.0);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  EXPECT_GT(solve(p, acc, x, n + 2), n + 2);
}

TEST(interfaceAccelerator, IqnIlsReuseSavesIterations) {
  // A second step (new b, same A): the previous step's columns already model A.
  const LinearProblem p(4);
  LinearProblem q = p;
  q.b = -0.7 * p.b + Eigen::VectorXd::Constant(n, 0.1);
  q.exact = (Eigen::MatrixXd::Identity(n, n) - q.A).lu().solve(q.b);
  int second[2];
  for (int reuse : {0, 1}) {
    IqnIls acc(0.5, reuse, 1e-12);
    Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
    solve(p, acc, x, 50);
    x = Eigen::VectorXd::Zero(n);
    second[reuse] = solve(q, acc, x, 50);
    EXPECT_LT((x - q.exact).norm(), 1e-8 * q.exact.norm()) << "reuse " << reuse;
  }
  EXPECT_LT(second[1], second[0]);
}

TEST(interfaceAccelerator, IqnIlsForgetsAnAbandonedStep) {
  // A step that failed (taken again as halves) must not leave its columns to the next steps.
  const LinearProblem p(5);
  IqnIls acc(0.5, 4, 1e-12);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  acc.start_step();  // step 1: four updates, three columns, kept for reuse
  for (int k = 0; k < 4; ++k) x = acc.next(x, p.H(x));
  const int kept = acc.columns();
  EXPECT_EQ(kept, 3);
  acc.start_step();  // step 2 iterates, then fails
  x.setZero();
  for (int k = 0; k < 3; ++k) x = acc.next(x, p.H(x));
  EXPECT_EQ(acc.columns(), kept + 2);
  acc.abandon_step();
  EXPECT_EQ(acc.columns(), kept);
}

TEST(interfaceAccelerator, SchemeNames) {
  EXPECT_EQ(parse_coupling_scheme("iqn_ils"), CouplingScheme::iqn_ils);
  EXPECT_EQ(to_string(CouplingScheme::aitken), "aitken");
  EXPECT_THROW(parse_coupling_scheme("Aitken"), std::invalid_argument);
  EXPECT_THROW(make_accelerator({}), std::invalid_argument);
}

// The step's convergence test (SubiterationOptions::converged): the relative test, the floor in
// metres, and the floor as a residual velocity, which scales with the step.
TEST(interfaceAccelerator, ConvergenceFloorsInMetresAndInMetresPerSecond) {
  SubiterationOptions o;
  o.tolerance = 1e-4;
  EXPECT_TRUE(o.converged(1e-4, 1.0, 1e-3));    // the relative test alone
  EXPECT_FALSE(o.converged(2e-4, 1e-12, 1e-3)); // no floor set: a tiny residual is not enough
  o.absolute_tolerance = 1e-7;
  EXPECT_TRUE(o.converged(0.5, 1e-7, 1e-4));    // the floor in metres, whatever the step
  EXPECT_TRUE(o.converged(0.5, 1e-7, 1e-3));
  EXPECT_FALSE(o.converged(0.5, 1.1e-7, 1e-3));
  o.absolute_tolerance = 0;
  o.absolute_rate_tolerance = 1e-4;             // 1e-4 m/s: 1e-7 m at 1 ms, 1e-8 m at 0.1 ms
  EXPECT_TRUE(o.converged(0.5, 0.99e-7, 1e-3));
  EXPECT_FALSE(o.converged(0.5, 1.01e-7, 1e-3));
  EXPECT_FALSE(o.converged(0.5, 0.99e-7, 1e-4)); // the same residual at a 10x smaller step is not
  EXPECT_TRUE(o.converged(0.5, 0.99e-8, 1e-4));
  EXPECT_EQ(o.describe_convergence(), "|r|/|d - d_n| <= 0.0001 or RMS |r| per node <= 0.0001 m/s * dt");
  o.absolute_tolerance = 1e-8;
  EXPECT_EQ(o.describe_convergence(),
            "|r|/|d - d_n| <= 0.0001 or RMS |r| per node <= 1e-08 m or RMS |r| per node <= 0.0001 m/s * dt");
}
