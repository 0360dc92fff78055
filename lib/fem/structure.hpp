#pragma once
// Elastic structure solver of the MPS-FEM scheme (paper §2.2): total-Lagrangian finite elements
// with a St. Venant-Kirchhoff material, Newmark time integration (eqs. 22-29) and Newton
// iterations in every step (geometric nonlinearity). Linear solves use CHOLMOD.
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/state_archive.hpp"
#include "core/error.hpp"
#include "core/vec.hpp"
#include "fem/mesh.hpp"
#include "fem/reference_element.hpp"
#include "fem/st_venant_kirchhoff.hpp"

namespace mpsfem::fem {

/// A state with an inverted (or non-finite) element: det F <= 0 at an integration point. Newton's
/// start may be one while the step's solution is not (Structure::step then starts elsewhere).
class InvertedElement : public NumericalError {
public:
  using NumericalError::NumericalError;
};

/// A symmetry (roller) support: the displacement component normal to a plane, `component`, held
/// at zero on the nodes of a (dim-1)-dimensional physical group every facet of which lies in a
/// plane X[component] = const; the other components stay free.
struct SymmetryPlane {
  std::string group;
  int component = 0;  ///< 0 x, 1 y, 2 z
};

/// Why `plane` cannot be a symmetry plane of `mesh` (no such facet group, a component outside the
/// dimension, a facet not normal to the component's axis); empty if it can.
template <int dim>
std::string symmetry_plane_problem(const Mesh<dim>& mesh, const SymmetryPlane& plane);

template <int dim>
struct StructureOptions {
  PlaneModel plane_model = PlaneModel::plane_strain;  ///< 2D only
  double thickness = 1.0;  ///< 2D: out-of-plane depth [m]; forces and energies are per this depth
  /// Rayleigh damping C = alpha M + beta K0. K0 is the initial (reference-state) stiffness, not
  /// the tangent: C stays a constant matrix, so the damping force C v is linear in v and the
  /// Newton tangent is exact. It is not objective: K0 v is not zero for a finite rotation, and a
  /// plate bending far (its material points on arcs) moves along K0's stiff membrane directions, so
  /// beta also damps the large-deflection motion itself: fine for hydrostatic_plate's small
  /// deflection, wrong for liao_2d's plate (tip 78 mm of 90): beta = 2e-3 s, a first-mode damping
  /// ratio of 3 % by beta omega_1 / 2, cut its first peak to 31.5 mm (cases/liao_2d/README.md,
  /// "Measured": "Plate damping"). kelvin_voigt_time is the objective alternative (below). A free
  /// plate spun rigidly by 34 degrees loses all its energy to beta = 1.6 ms and 5e-5 of it to
  /// tau = 1.6 ms (test FemKelvinVoigt.ARigidSpinKeepsItsEnergy).
  double rayleigh_alpha = 0.0;  ///< [1/s]
  double rayleigh_beta = 0.0;   ///< [s]
  /// Kelvin-Voigt material damping, objective under large rotation: the second Piola-Kirchhoff
  /// stress gains tau C : dE/dt, with C the material's elasticity tensor and dE/dt = sym(F^T dF/dt)
  /// the rate of Green-Lagrange strain, which is zero for any rigid motion (a rigidly spinning
  /// body keeps its energy). In the linear regime it is beta = tau stiffness-proportional
  /// damping: mode k is damped by zeta_k = tau omega_k / 2. The Newton tangent carries the rate's
  /// dependence on u through Newmark's dv/du = gamma / (beta dt) in its material part; the term
  /// dF^T dF/dt is left out (linear, not quadratic, convergence where it matters).
  double kelvin_voigt_time = 0.0;  ///< tau [s]
  Vec<dim> gravity = Vec<dim>::Zero();  ///< body force per unit mass [m/s^2], consistent load
  double newmark_beta = 0.25, newmark_gamma = 0.5;  ///< average acceleration: unconditionally stable
  /// Newton converges when ||R||_2 <= residual_tolerance * F, F = the largest of ||f_int|| (all
  /// dofs, so reactions count), ||f_ext||, ||M a||, ||C v||; or, to stop at round-off, when the last
  /// correction ||du||_inf <= increment_tolerance * ||u_{n+1} - u_n||_inf.
  double residual_tolerance = 1e-8;
  double increment_tolerance = 1e-10;
  int max_newton_iterations = 20;
  /// Keep the factorized effective matrix across iterations and steps (same dt) while it contracts
  /// the residual >= 10x per correction; re-form it otherwise. false: full Newton every iteration.
  bool reuse_tangent = true;
  bool lumped_mass = false;  ///< false: consistent mass; true: HRZ diagonal lumping (safe for quad8/9, tri6)
  std::vector<std::string> clamps;  ///< physical groups whose nodes have every dof fixed
  std::vector<SymmetryPlane> symmetry_planes;  ///< one dof per node fixed at zero (rollers)
  int rule_degree = 0;  ///< Gauss rule degree; 0: 2 x order (full integration)
  /// OpenMP threads for element assembly; 0: OpenMP's default. 1 by default: on the 2D benchmark
  /// meshes (<= 1e4 dofs) on 2 shared cores, 2 threads measured no faster, often slower.
  int threads = 1;
};

struct StepReport {
  int newton_iterations = 0;  ///< corrections (linear solves) in this step
  double residual_norm = 0;   ///< ||R||_2 at the accepted state [N]
  int factorizations = 0;     ///< tangents formed and factorized in this step
  double time = 0;            ///< time reached [s]
};

/// A material point located in the mesh: element index and reference coordinates.
struct PointLocation {
  int element = -1;
  Eigen::Vector3d local = Eigen::Vector3d::Zero();
};

/// Nodal Cauchy stress (always 3x3; in 2D plane strain sigma_zz is included) and von Mises.
struct NodalStress {
  std::vector<Eigen::Matrix3d> cauchy;
  std::vector<double> von_mises;
};

/// One elastic body. Degrees of freedom are node-major (dof = node * dim + d). Not safe for
/// concurrent calls on the same object (assembly buffers are shared); separate objects are.
template <int dim>
class Structure {
public:
  using VectorField = std::function<Vec<dim>(const Vec<dim>& X)>;

  Structure(Mesh<dim> mesh, const StVenantKirchhoff& material, const StructureOptions<dim>& options = {});
  ~Structure();
  Structure(Structure&&) noexcept;
  Structure& operator=(Structure&&) noexcept;

  /// Sets v0(X) on the free nodes and the consistent initial acceleration M a0 = f_ext - f_int - C v0.
  void set_initial_velocity(const VectorField& v0);
  /// Nodal forces (size num_dofs, node-major: dof = node*dim + d) added to gravity from the next
  /// step on; they stay until replaced. The fluid coupling calls this every step.
  void set_external_forces(const Eigen::VectorXd& nodal);
  /// A body force per unit mass that depends on the material point's current position x = X + u
  /// and velocity v: a rolling frame's apparent gravity, Euler, centrifugal and Coriolis terms
  /// (core/rotating_frame.hpp).
  using BodyAcceleration = std::function<Vec<dim>(const Vec<dim>& x, const Vec<dim>& v)>;
  /// Sets the consistent load rho int N b(x, v) dV of b at the current state (x and v interpolated
  /// at the Gauss points), added to the external force from the next step on until replaced:
  /// evaluate it at the start of every step (an explicit body force: its lag is one step).
  void set_body_acceleration(const BodyAcceleration& b);
  /// Fixes every dof of the group's nodes at u(X) (static problems, patch tests). Throws
  /// InputError if the group does not exist.
  void prescribe_displacement(const std::string& group, const VectorField& u);
  /// Overwrites the displacement state (tests, restarts). No acceleration is recomputed.
  void set_displacement(const Eigen::VectorXd& u);

  /// The time-stepping state (u, v, a, t and the nodal forces set), for sub-iterated coupling:
  /// restore_state(state()) after a step puts the structure back where it was before it. The
  /// factorization kept for tangent reuse is not part of it (it only changes the Newton iterates,
  /// within the Newton tolerance).
  struct State {
    Eigen::VectorXd u, v, a, nodal_external;
    double time = 0;
  };
  State state() const { return {u_, v_, a_, nodal_external_, time_}; }
  /// state() into an existing State, reusing its buffers.
  void save_state(State& s) const { s.u = u_, s.v = v_, s.a = a_, s.nodal_external = nodal_external_, s.time = time_; }
  void restore_state(const State& s);
  /// State's contents for a restarted run (lib/core/state_archive.hpp); loading needs the same mesh.
  void archive(StateArchive& a);
  /// Velocity at t + dt that Newmark (eqs. 28, 29) gives for the displacement u_next at t + dt from
  /// the current state: the velocity consistent with a trial displacement.
  Eigen::VectorXd newmark_velocity(const Eigen::VectorXd& u_next, double dt) const;

  /// One Newmark step of size dt with Newton iterations. Throws NumericalError (naming time,
  /// element/node, quantity) on non-convergence, NaN/Inf or an inverted element; the state is
  /// then left as it was before the step.
  StepReport step(double dt);
  /// The same step with Newton started from `start` (displacements at n+1, all dofs; the fixed
  /// dofs must hold their u_n) instead of the predictor: a coupling sub-iteration starts
  /// from the previous try's result, which differs by the change of the load. Falls back to the
  /// predictors where `start` inverts an element. The converged result is the same to the Newton
  /// tolerance.
  StepReport step(double dt, const Eigen::VectorXd& start);
  /// Static equilibrium f_int(u) = f_ext in `increments` equal load increments (Newton in each).
  StepReport solve_static(int increments = 1);

  double time() const { return time_; }
  int num_nodes() const { return mesh_.num_nodes(); }
  int num_elements() const { return mesh_.num_elements(); }
  int num_dofs() const { return dim * mesh_.num_nodes(); }
  int num_free_dofs();
  const Mesh<dim>& mesh() const { return mesh_; }
  const StVenantKirchhoff& material() const { return material_; }
  const StructureOptions<dim>& options() const { return options_; }

  const Vec<dim>& reference_position(int node) const { return mesh_.nodes[node]; }
  Vec<dim> displacement(int node) const { return u_.template segment<dim>(dim * node); }
  Vec<dim> velocity(int node) const { return v_.template segment<dim>(dim * node); }
  Vec<dim> acceleration(int node) const { return a_.template segment<dim>(dim * node); }
  const Eigen::VectorXd& displacements() const { return u_; }
  const Eigen::VectorXd& velocities() const { return v_; }
  const Eigen::VectorXd& accelerations() const { return a_; }

  /// Element and reference coordinates of material point X (reference configuration);
  /// element = -1 if X is outside the mesh (tolerance 1e-8 in reference coordinates).
  PointLocation locate(const Vec<dim>& X) const;
  /// Shape-function values at a located point (num_nodes of that element, its node order).
  Eigen::VectorXd shape_functions(const PointLocation& at) const;
  /// Displacement at material point X; throws std::out_of_range outside the mesh.
  Vec<dim> displacement_at(const Vec<dim>& X) const;

  NodalStress nodal_stress() const;
  double kinetic_energy() const;  ///< v^T M v / 2 [J per thickness in 2D]
  /// Every dof of the node is fixed (a clamp).
  bool node_clamped(int node) const {
    for (int d = 0; d < dim; ++d)
      if (!fixed_[dim * node + d]) return false;
    return true;
  }
  double strain_energy() const;   ///< integral of W(E) over the reference volume
  /// Potential energy of the self-weight, -f_g . u (zero at the reference configuration; zero
  /// without self-weight) [J per thickness in 2D].
  double gravity_potential_energy() const { return -gravity_force_.dot(u_); }
  /// Boundary facets of a (dim-1)-dimensional physical group; throws InputError if absent.
  const std::vector<BoundaryFacet>& boundary_facets(const std::string& group) const;
  /// Consistent nodal forces of a uniform traction t [Pa] on a group's facets (reference area).
  Eigen::VectorXd nodal_forces_from_traction(const std::string& group, const Vec<dim>& traction) const;

  /// The nodal forces of set_external_forces (all dofs; empty before the first call).
  const Eigen::VectorXd& applied_nodal_forces() const { return nodal_external_; }
  /// External force for the next step: consistent gravity load + set_external_forces (all dofs).
  Eigen::VectorXd external_force() const;
  /// Internal force f_int(u) at the current state (all dofs). On fixed dofs, f_int - f_ext is
  /// the support reaction.
  Eigen::VectorXd internal_force() const;
  /// Tangent stiffness dK = d f_int / du at the current state (all dofs, material + geometric).
  Eigen::SparseMatrix<double> tangent_stiffness() const;

private:
  StepReport step_from(double dt, const Eigen::VectorXd* start);  // start: null for the predictor
  // Per-node rows of dim components (shape-function gradients, nodal displacements).
  using Gradients = Eigen::Matrix<double, Eigen::Dynamic, dim, Eigen::RowMajor>;
  struct ElementData;
  struct Solver;
  void set_up_elements();
  void ensure_system();
  // t: the time the state belongs to, for error messages.
  /// v (with dv_du, Newmark's dv/du): nodal velocities for the Kelvin-Voigt stress; nullptr: elastic only.
  void element_kernel(int e, const Eigen::VectorXd& u, Eigen::VectorXd& fe, Eigen::MatrixXd* Ke, double t,
                      const Eigen::VectorXd* v = nullptr, double dv_du = 0) const;
  // f_int on all dofs and, if K != nullptr, the tangent's values on the free-dof pattern.
  void assemble(const Eigen::VectorXd& u, Eigen::VectorXd& fint, std::vector<double>* K, double t,
                const Eigen::VectorXd* v = nullptr, double dv_du = 0) const;
  Eigen::VectorXd gather_free(const Eigen::VectorXd& full) const;
  std::string element_name(int e) const;

  Mesh<dim> mesh_;
  StVenantKirchhoff material_;
  StructureOptions<dim> options_;
  double lambda_ = 0, mu_ = 0;
  double time_ = 0;
  Eigen::VectorXd u_, v_, a_, nodal_external_, gravity_force_, body_force_;
  std::vector<char> fixed_;
  std::vector<ElementData> elements_;
  bool system_ready_ = false;
  std::vector<int> free_dofs_;         // free index -> dof
  std::vector<int> free_index_;        // dof -> free index or -1
  std::size_t pattern_nonzeros_ = 0;
  Eigen::SparseMatrix<double> M_, K0_;  // on free dofs, same pattern
  std::unique_ptr<Solver> solver_;
  mutable std::vector<Eigen::VectorXd> fe_buffer_;
  mutable std::vector<Eigen::MatrixXd> Ke_buffer_;
};

}  // namespace mpsfem::fem
