#pragma once
// Every tunable of the MPS solver, with its unit, in one place. Defaults follow the paper
// (Zhang, Zhao & Wan 2021, sec. 2.1) where it gives a value and standard MPS practice otherwise.
#include <limits>

#include "core/vec.hpp"

namespace mpsfem::mps {

/// Pressure-gradient model.
enum class GradientForm {
  /// (p_j - p_min,i): Koshizuka & Oka 1996. Every pair term is repulsive and a uniform pressure
  /// produces no force, so particle disorder does not turn bulk pressure into noise. Default.
  minimum_pressure,
  /// (p_j + p_i): the paper's eq. (4). Antisymmetric pair force (momentum-conserving) but a
  /// disordered lattice turns the absolute pressure 2 p_i into a spurious force.
  paper_sum,
};

/// How wall-layer pressures are obtained.
enum class WallPressure {
  /// Paper (sec. 2.1): wall particles are PPE unknowns like fluid particles. Default.
  ppe,
  /// Wall particles are not unknowns: in the fluid rows they (and the ghosts) enter as the
  /// hydrostatic mirror of the row's particle (Neumann), and after the solve each wall particle
  /// takes the kernel average of its fluid neighbours plus the hydrostatic increment
  /// (Adami et al. 2012 style). Not the default: at step 1 the mirror and the u = 0 walls in the
  /// divergence source both hold the water up (1.5x hydrostatic).
  extrapolated,
};

/// Linear solver of the pressure Poisson equation (a symmetric positive definite system).
enum class PpeSolver {
  cg_jacobi,        ///< own allocation-free Jacobi-preconditioned CG, OpenMP SpMV
  eigen_cg_jacobi,  ///< Eigen::ConjugateGradient<RowMajor, Lower|Upper, DiagonalPreconditioner>
  eigen_cg_ic,      ///< Eigen::ConjugateGradient with IncompleteCholesky (AMD ordering)
  cholmod,          ///< CHOLMOD supernodal Cholesky (direct), symbolic analysis per step
  amg,              ///< hypre PCG preconditioned by one BoomerAMG V-cycle (AmgOptions) (default)
};

/// BoomerAMG settings of PpeSolver::amg (hypre's codes in amg_solver.cpp). Defaults chosen by
/// `mpsfem bench` on the dam break (figures below, 1 thread); the PPE matrix has ~44 entries a row
/// (r_e,lap = 4.01 dp).
struct AmgOptions {
  enum class Coarsening { hmis, pmis, falgout };
  enum class Interpolation { ext_i, classical };
  enum class Smoother { gauss_seidel, symmetric_gauss_seidel, l1_gauss_seidel };
  /// The hierarchy is built from the matrix of every setup_interval-th solve and preconditions
  /// the solves in between (each a new matrix with the same unknowns; hypre smooths the finest
  /// level with the new matrix). Valid: CG needs only a fixed SPD preconditioner within one
  /// solve; a stale one costs iterations, not accuracy. Measured at the dam-break impact
  /// (10 mm, steps 450-500): 6 iterations rebuilding every solve, 6 at 10, 7 at 25, 8 at 50,
  /// while one setup costs ~3 solves; 25 was the cheapest per step at 5, 2.5 and 10 mm.
  int setup_interval = 25;
  /// Strength of connection theta. The usual 0.25 (2D Poisson, 5-point) builds the same 6-
  /// iteration preconditioner as 0.5 on this wide stencil at twice the setup cost (dam break,
  /// 5 mm: 49 vs 27 ms); 0.5 is also the usual 3D value.
  double strong_threshold = 0.5;
  Coarsening coarsening = Coarsening::hmis;  // PMIS: more iterations at the same setup cost
  /// ext+i: 8 iterations at 2.5 mm against 10 with classical, for 2 ms more setup per hierarchy
  Interpolation interpolation = Interpolation::ext_i;
  /// Gauss-Seidel forward down, backward up: the cheapest symmetric smoother that is valid for
  /// a reused hierarchy (reused_hierarchy_needs in amg_solver.hpp)
  Smoother smoother = Smoother::gauss_seidel;
};

template <int dim> Vec<dim> default_gravity() {
  Vec<dim> g = Vec<dim>::Zero();
  g[dim - 1] = -9.81;
  return g;
}

template <int dim> struct Parameters {
  // --- physics
  double dp = 0.01;                               // initial particle spacing [m]
  double density = 1000.0;                        // fluid density rho [kg/m^3]
  double viscosity = 1.0e-6;                      // kinematic viscosity nu [m^2/s]; 0 skips the stage
  Vec<dim> gravity = default_gravity<dim>();      // [m/s^2]; the last axis is vertical

  // --- kernel radii (eq. 3), in units of dp
  double re_density = 2.1;     // r_e for number density, gradient, divergence, eq. 10 [dp]
  double re_laplacian = 4.01;  // r_e for the Laplacian (PPE, viscosity) [dp]

  // --- PPE source (eq. 9)
  double gamma = 0.01;  // weight of the number-density term [-] (paper: 0.01)
  /// Artificial compressibility [1/Pa]: adds (rho/dt^2) * c * p to the PPE diagonal. 0 = none.
  /// Needed only if a fluid body has no free surface (closed tank), where the pure-Neumann
  /// system is singular.
  double compressibility = 0.0;

  WallPressure wall_pressure = WallPressure::ppe;
  /// With WallPressure::ppe, ghost neighbours in the PPE Laplacian: true (default) = hydrostatic
  /// mirror of the row's particle (Neumann, RHS term: the ghosts complete the r_e,lap stencil of
  /// the wall and near-wall rows); false = left out (one-sided stencil at the wall).
  bool ghost_neumann = true;

  // --- free surface (eq. 10 and the number-density criterion)
  double surface_beta = 0.97;      // n < beta n0 makes a particle a surface candidate [-]
  double surface_beta_low = 0.80;  // n < beta_low n0: surface regardless of F (spray) [-]
  double surface_alpha = 0.9;      // candidate is surface if |F| > alpha |F|0 [-] (paper: 0.9)

  // --- pressure
  GradientForm gradient = GradientForm::minimum_pressure;
  bool clamp_negative_pressure = true;  // p < 0 -> 0 after the solve (no tension in MPS water)
  /// Pressure gradient used to move the fluid. true (default): first-order consistent
  ///   C_i (D/n0) sum_j (p_j - p_i) / r_ij^2 r_ij W_ij,  C_i = [(D/n0) sum_j W r (x) r / r^2]^-1
  /// (difference form with the corrective matrix of Khayyer & Gotoh 2011 / Randles & Libersky
  /// 1996); `gradient` is then only the fallback where C_i is ill-conditioned (a few isolated
  /// neighbours). false: the uncorrected `gradient` form everywhere. Why: both repulsive forms
  /// (p_min, paper_sum) act as central pair repulsions, and a square lattice held together by pair
  /// repulsion is unstable to rows sliding past each other (the neighbour straight above pushes a
  /// particle further the way it moved). Growth rate sqrt(K), K ~ 800 1/s^2 for p_min at dp = 10 mm
  /// (any depth; ~ g/dp), K ~ 800 1/s^2 per cm of depth for paper_sum: this is the still-water
  /// instability (Fluid docs). The consistent gradient has no such stiffness (exact for a linear
  /// pressure on any arrangement) and also gives a free-surface particle its full rho g support.
  bool consistent_gradient = true;
  /// Whether the consistent gradient of a fluid particle samples the dry boundary particles of the
  /// rigid walls (a wall particle on the free surface, p = 0: the wall above the water line, and the
  /// ghosts behind it). false: their p = 0 is not a sample of the pressure field (continued above the
  /// water, hydrostatics is negative there; the PPE's p = 0 is a Dirichlet value on the surface, not
  /// a field value off it), and counted in C_i's moment matrix they fill the surface particle's
  /// missing upper half: C_i then no longer restores its full rho g support, and the surface row next
  /// to a wall sinks and drifts. Measured (ci tiers, walls above the water): largest speed in still
  /// water 1.49 -> 0.45 % of sqrt(g h) in 2D, 2.26 -> 0.78 % in the 3D box (cases/still_water_3d).
  /// A structure's interface particles are always sampled (their surface flag comes from
  /// neighbourhoods the thin-structure filter cuts). Default true (every neighbour, the behaviour
  /// before session 14): false is not yet safe in the coupled cases. Left out with the interface
  /// particles too, the oil entered sloshing_baffle's baffle at 0.636 s (ci, deep filling); rigid
  /// walls only, antoci_gate's ci run diverged at 0.389 s (15 % halved steps). The fluid-only still
  /// water cases set it false.
  bool dry_walls_in_gradient = true;
  /// PPE Laplacian of a fluid particle with a free-surface neighbour within r_e,lap: the kernel
  /// weight missing from its neighbourhood (n0_lap - sum_j W_ij, walls and ghosts included) is air
  /// at p = 0 (added to the diagonal, Dirichlet) instead of the zero flux of a truncated stencil,
  /// which over-pressured the row under the surface (1.6x hydrostatic at step 1). Default true.
  bool ppe_air_neighbours = true;
  /// PPE source of a wall row: the divergence sees the wall moving with the fluid's tangential
  /// slip over it, so that only normal flux counts (pressure_poisson.cpp, wall_slip_divergence).
  /// Default true; false: the wall's own velocity (dam break, dp = 10 mm: impulse at S1 41 % low
  /// with it, 9 % with slip; cases/dam_break/README.md).
  bool wall_slip_divergence = true;
  /// Turbulent wall shear on the first fluid layer (operators.hpp, wall_shear_velocity_change):
  /// smooth-wall log law, no free constant. Off by default (the paper's model has none); the
  /// viscous term alone gives a laminar wall, negligible at dp >> sqrt(nu t). Needs viscosity > 0.
  bool wall_function = false;
  /// Dynamic stabilisation (Tsuruta et al. 2013, see operators.hpp): pairs closer than
  /// ds_distance * dp are pushed apart by rho/2 ((ds_distance dp - r) / dt)^2 in the gradient.
  /// The consistent gradient has no repulsion of its own; this supplies it for compressed pairs
  /// only. At 1.0 it is inactive on the rest lattice; above 1 it acts on the rest lattice (1.05:
  /// still water 4x noisier). 0 = off [dp].
  double ds_distance = 1.0;

  // --- linear solver
  PpeSolver solver = PpeSolver::amg;  // why: fluid.hpp, "PPE solver"
  double ppe_tolerance = 1.0e-8;   // relative residual |b - A p| / |b| [-]
  int ppe_max_iterations = 5000;   // not converged after this many -> NumericalError
  bool ppe_warm_start = true;      // previous pressure as the initial guess
  /// A step taken again from the same state (a coupling sub-iteration, restore_state then step
  /// with the same dt) starts its PPE solve from the last try's solution instead of the step-n
  /// pressure: the tries differ by the interface trial only. The answer is the same to the solver's
  /// tolerance; the saving is in PCG iterations (lib/mps/fluid.hpp "Retried steps").
  bool ppe_retry_guess = true;
  AmgOptions amg;  // PpeSolver::amg only

  // --- time step: fixed if dt_fixed > 0, else min(dt_max, courant dp / u_max)
  double dt_fixed = 0.0;   // [s]
  double courant = 0.2;    // [-]
  double dt_max = 1.0e-3;  // [s]

  // --- collision model (Lee et al. 2011), off by default
  bool collision = false;
  double collision_distance = 0.85;    // pairs closer than this are corrected [dp] (Lee et al.)
  double collision_restitution = 0.2;  // coefficient of restitution [-]
  /// false: only pairs with a wall or ghost particle are corrected (fluid against a structure's or
  /// the tank's wall layer), fluid-fluid pairs are left to the pressure
  bool collision_fluid_pairs = true;

  // --- housekeeping
  /// A step whose start was saved (save_state: a coupling's sub-iterations may take it again)
  /// builds its neighbour lists from a superset of radius r_e + search_skin dp, kept for the
  /// step's later tries while no particle has moved more than half the skin from where the
  /// superset was built (the tries differ by the interface trial: micrometres). 0: every try
  /// searches afresh. [dp]
  double search_skin = 0.1;
  int reorder_interval = 50;  // re-sort fluid particles by cell every this many steps (0: never)

  // --- health checks
  /// A fluid particle closer than this to a ghost particle has crossed the wall layer (ghosts
  /// exist only on the solid side of it) [dp].
  double penetration_distance = 0.5;
  /// Domain box [m]; a particle outside it is an error. If domain_min > domain_max (the default)
  /// the box is the initial bounding box of all particles grown by half its extent each way.
  Vec<dim> domain_min = Vec<dim>::Constant(std::numeric_limits<double>::infinity());
  Vec<dim> domain_max = Vec<dim>::Constant(-std::numeric_limits<double>::infinity());

  // --- probes
  double level_strip_halfwidth = 1.0;  // water_level_at: half-width of the vertical strip [dp]
  /// ... a vertical gap wider than this separates two wet segments [dp]: a strip of half-width dp
  /// holds two particle columns, so gaps are <= dp in water; 1.5 dp is an air hole.
  double level_max_gap = 1.5;
};

}  // namespace mpsfem::mps
