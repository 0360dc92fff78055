#pragma once
// Accelerators of the interface fixed point of a strongly coupled (sub-iterated) step:
// Dirichlet-Neumann block Gauss-Seidel, x~ -> H(x~) = the structure's displacement at n+1 after a
// fluid step with the interface at x~ and a structure step under its loads. The plain iteration
// x~ <- H(x~) diverges under strong added mass (spectral radius of H' > 1), hence:
//   Aitken (Kuttler & Wall 2008, Comput. Mech. 43:61): x~ += omega_k r_k with the dynamic
//     relaxation omega_k = -omega_{k-1} r_{k-1}.(r_k - r_{k-1}) / |r_k - r_{k-1}|^2, omega_0 given;
//   IQN-ILS (Degroote, Bathe & Vierendeels 2009, Comput. Struct. 87:793): V = differences of the
//     residuals r = H(x~) - x~, W = differences of the outputs H(x~); c = argmin |V c + r| (QR),
//     x~ += W c + r. The first iteration of a step without columns relaxes with omega_0.
// No fluid or FE dependency: vectors in, vector out (unit tests on x = A x + b).
#include <Eigen/Core>
#include <deque>
#include <memory>
#include <string>
#include <vector>

#include "core/state_archive.hpp"

namespace mpsfem::coupling {

enum class CouplingScheme { staggered, aitken, iqn_ils };
CouplingScheme parse_coupling_scheme(const std::string& s);  ///< throws std::invalid_argument
std::string to_string(CouplingScheme s);

struct SubiterationOptions {
  CouplingScheme scheme = CouplingScheme::staggered;
  /// Converged when |r| <= tolerance |H(x~) - x_n| (2-norms over all structure dofs; x_n: the
  /// state at the step's start, so the measure is relative to the step's increment).
  double tolerance = 1e-3;
  /// Also converged when the residual's RMS per node |r| / sqrt(nodes) <= absolute_tolerance [m]
  /// (0: off). For the steps where the structure barely moves (a plate resting at its turning
  /// point), whose small increment makes the relative test ask for a residual below the fluid's
  /// own step-to-step noise.
  double absolute_tolerance = 0;
  /// The same floor as a residual velocity [m/s] (0: off): converged when the RMS per node
  /// <= absolute_rate_tolerance * dt. A step's increment scales with dt, so a floor in metres set for
  /// one dt accepts a larger share of the increment at a smaller one: at 0.1 ms, 1e-7 m was ~10 % of
  /// sloshing_baffle's increment, and its interface energy account grew by 1.39e-3 J/m per s, against
  /// 5.2e-6 at ~0.8 ms (cases/sloshing_baffle README, "Session 26"). In m/s the floor keeps its
  /// share at every dt, as "1e-4 dp" keeps it at every dp.
  double absolute_rate_tolerance = 0;
  int max_subiterations = 50;
  /// Relaxation of the first iteration (Aitken, and IQN-ILS before it has columns); Kuttler & Wall:
  /// 0.5 or less for strong added mass.
  double omega0 = 0.5;
  int reuse_steps = 0;              ///< IQN-ILS: keep the columns of this many previous steps
  double filter_tolerance = 1e-10;  ///< IQN-ILS QR filter: drop columns with |R_ii| < tol * |R|_F
  /// At max_subiterations: take the step with its last iterate if |r|/|d - d_n| <= accept_residual
  /// (counted, and recorded by the coupling_residual probe), else stop the run. 0: always stop.
  double accept_residual = 0;
  /// A step that fails (sub-iterations stalled beyond accept_residual, or a numerical failure of the
  /// fluid or the structure within it) is taken again from its start as two steps of dt/2, at most
  /// this many halvings deep (counted); then the run stops. 0: it stops at once.
  int step_halvings = 0;
  /// The interface particles' velocity for a trial x~: the step's mean (x~ - x_n) / dt, with which
  /// they move from x_n to x~ as the fluid's own particles move (x_{n+1} = x_n + dt u_{n+1}); or the
  /// Newmark end-of-step velocity, which differs from it by (v_{n+1} - v_n) / 2 (trapezoidal rule),
  /// a difference that alternates in sign from step to step.
  enum class TrialVelocity { mean, newmark } trial_velocity = TrialVelocity::mean;

  /// The step's convergence test: relative = |r| / |d - d_n|, rms = |r| / sqrt(nodes) [m], dt [s].
  bool converged(double relative, double rms, double dt) const {
    return relative <= tolerance || (absolute_tolerance > 0 && rms <= absolute_tolerance) ||
           (absolute_rate_tolerance > 0 && rms <= absolute_rate_tolerance * dt);
  }
  /// The test as the log says it: "|r|/|d - d_n| <= 1e-4 or RMS |r| per node <= 1e-08 m".
  std::string describe_convergence() const;
};

class InterfaceAccelerator {
public:
  virtual ~InterfaceAccelerator() = default;
  /// A new time step (a new fixed-point problem) begins.
  virtual void start_step() = 0;
  /// The next trial from the current trial x~ and its output H(x~).
  virtual Eigen::VectorXd next(const Eigen::VectorXd& trial, const Eigen::VectorXd& output) = 0;
  /// Columns of the least-squares model in use (IQN-ILS; 0 for Aitken), for reports and tests.
  virtual int columns() const { return 0; }
  /// The step's iterations are discarded (it failed and is taken again as halves): what they
  /// taught must not carry over to later steps.
  virtual void abandon_step() {}
  /// What carries over between steps (IQN-ILS's reused columns), for a restarted run.
  virtual void archive(StateArchive& a) = 0;
};

class AitkenRelaxation final : public InterfaceAccelerator {
public:
  explicit AitkenRelaxation(double omega0);
  void start_step() override;
  Eigen::VectorXd next(const Eigen::VectorXd& trial, const Eigen::VectorXd& output) override;
  double omega() const { return omega_; }
  void archive(StateArchive& a) override;

private:
  double omega0_, omega_;
  Eigen::VectorXd last_residual_;  // empty at the start of a step
};

class IqnIls final : public InterfaceAccelerator {
public:
  IqnIls(double omega0, int reuse_steps, double filter_tolerance);
  void start_step() override;
  Eigen::VectorXd next(const Eigen::VectorXd& trial, const Eigen::VectorXd& output) override;
  int columns() const override;
  void abandon_step() override;  ///< drops this step's columns (kept otherwise with reuse_steps > 0)
  void archive(StateArchive& a) override;

private:
  struct Column {
    Eigen::VectorXd dr, dx;  // differences of residuals and of outputs
    long step;               // the time step it comes from
  };
  double omega0_, filter_tolerance_;
  int reuse_steps_;
  long step_ = 0;
  std::deque<Column> columns_;  // newest first
  Eigen::VectorXd last_residual_, last_output_;
};

/// The accelerator of a sub-iterated scheme; throws std::invalid_argument for staggered.
std::unique_ptr<InterfaceAccelerator> make_accelerator(const SubiterationOptions& o);

}  // namespace mpsfem::coupling
