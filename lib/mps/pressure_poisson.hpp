#pragma once
// Assembly of the pressure Poisson equation, eq. (9), as an SPD system A p = b:
//   -<lap p>_i = -(1-gamma) rho/dt div(u*)_i + gamma rho/dt^2 (n*_i - n0)/n0
// Unknowns: every fluid particle, and every wall particle if WallPressure::ppe (a fixed set, so
// the system size never changes and the solver's buffers are reused). Rows of free-surface particles are the identity (p = 0,
// Dirichlet) and their columns are dropped from the other rows, which keeps A symmetric.
// Boundary particles that are not unknowns (ghosts; walls too with WallPressure::extrapolated)
// enter row i as the hydrostatic mirror p_j = p_i + rho g.(x_j - x_i): a known right-hand-side
// term (Neumann wall condition dp/dn = rho g.n) that keeps A symmetric and makes a hydrostatic
// field an exact discrete solution next to the wall.
#include <vector>

#include "mps/linear_solver.hpp"
#include "mps/operators.hpp"
#include "mps/particles.hpp"

namespace mpsfem::mps {

template <int dim> class PressurePoisson {
public:
  /// Fixes the unknown set: fluid and wall particles of p (call after particles are added).
  void set_unknowns(const Particles<dim>& p, bool walls_are_unknowns);
  /// Fills system() from the provisional state (positions c.x, velocities p.velocity, number
  /// density p.number_density, surface flags). OpenMP over rows. `body`: the body force per unit
  /// mass of every particle (a rolling frame's); null: prm.gravity everywhere.
  void assemble(const OperatorContext<dim>& c, const Particles<dim>& p, const Parameters<dim>& prm,
                double dt, double n0, const std::vector<Vec<dim>>* body = nullptr);
  const CsrSystem& system() const { return sys_; }
  /// Initial guess from the particles' current pressure (0 on surface rows).
  void guess_from(const Particles<dim>& p, std::vector<double>& x) const;
  /// The same from a previous solution of this system's rows (a retried step), surface rows 0.
  void guess_from_solution(const Particles<dim>& p, const std::vector<double>& previous, std::vector<double>& x) const;
  /// Writes the solution to the particles' pressure.
  void scatter(const std::vector<double>& x, Particles<dim>& p) const;
  const std::vector<std::uint32_t>& particle_of_unknown() const { return particle_; }

private:
  CsrSystem sys_;
  std::vector<std::uint32_t> particle_;  // unknown -> particle
  std::vector<int> unknown_;             // particle -> unknown or -1 (ghost)
};

}  // namespace mpsfem::mps
