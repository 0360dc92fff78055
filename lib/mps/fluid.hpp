#pragma once
// Fluid<dim>: the semi-implicit MPS solver (standard projection scheme, sec. 2.1 of the paper).
//
// One step(dt):
//   boundary motion     prescribed groups move to t + dt (external drivers call
//                       set_boundary_state before step)
//   explicit terms      u* = u + dt (g + nu lap u)   (viscous stage skipped when nu = 0),
//                       x* = x + dt u*               (fluid only)
//   neighbour search    at x* (and, every reorder_interval steps, cell reordering of the fluid)
//   [pair filters]      drop pairs that must not interact (add_pair_filter; thin structures)
//   [collision]         optional (Lee et al. 2011)
//   density + surface   n* (eq. 8), free surface (n and |F|, eq. 10)
//   PPE assembly/solve  eq. 9; fluid + wall unknowns, surface p = 0, ghosts interpolated
//   correction          u = u* - dt/rho (grad p + DS),  x = x* + dt (u - u*)
//   health checks       NaN/Inf, domain box, wall penetration; PPE convergence in the solve
//
// Design choices (measured on the still-water and dam-break set-ups, see lib/mps/tests, bench):
//  - gradient: first-order consistent by default (Parameters::consistent_gradient): the difference
//    form (p_j - p_i) times the corrective matrix (Khayyer & Gotoh 2011), plus dynamic
//    stabilisation (Tsuruta et al. 2013) for pairs closer than dp. The cause of the still-water
//    blow-up (0.3-0.6 s without collision) was the repulsive forms: (p_j - p_min) and the
//    paper's (p_j + p_i) act as central pair repulsions, and a square lattice held up by pair
//    repulsion is unstable to rows sliding past each other (row-alternating wall-parallel
//    velocity, invisible to the divergence and, to first order, to n). Growth rate ~ sqrt(g/dp),
//    independent of dt, as measured (e-folding ~0.06 s at 10 mm, ~0.04 s at 5 mm; slower with
//    weaker gravity); it is seeded where the lattice is perturbed first, along the walls and the
//    free surface. The (p_j + p_i) form's stiffness grows with depth (hence "worse" in still
//    water). The consistent gradient is exact for a linear pressure on any arrangement, so it has
//    no such stiffness, and it gives the surface particles their full rho g support (the uncorrected
//    forms give them half, which over-pressured the row below).
//    The uncorrected GradientForm (p_min default, or paper_sum) is used only where the corrective
//    matrix is ill-conditioned, or everywhere with consistent_gradient = false.
//  - wall pressure: WallPressure::ppe (paper: walls are PPE unknowns), ghosts as hydrostatic
//    mirrors in the PPE rows (ghost_neumann). Ghost pressure after the solve: its source wall
//    particle (BoundaryBlock::source, else the nearest wall particle of the group)
//    + rho g.(x_g - x_w), 0 behind a dry (surface) wall particle.
//    WallPressure::extrapolated double-counts the wall support (1.5x hydrostatic at step 1).
//  - PPE near the free surface: missing neighbours count as air at p = 0 (ppe_air_neighbours).
//  - free surface: n < 0.8 n0, or n < 0.97 n0 with |F| > 0.9 |F|0 (free_surface.hpp).
//  - negative pressure clamped to 0 after the solve (no tension; avoids tensile clumping).
//  - PPE solver: hypre PCG + BoomerAMG, warm-started, the hierarchy rebuilt every 25 solves
//    (AmgOptions). Its iterations stay flat (7 -> 8 -> 10 from 5 to 1.25 mm) where the own
//    Jacobi-PCG's grow like 1/dp (134 -> 271 -> 544). Dam break, 1 thread, `mpsfem bench
//    --threads 1 --radius-laplacian 4.01 --steps 20 --warmup 5` (machine shared, load ~10):
//    PPE solve 25 / 155 / 552 ms per step at 5 / 2.5 / 1.25 mm against Jacobi-PCG's 71 / 691 /
//    5694; particle-steps/s 110 k / 93 k / 108 k against 65 k / 33 k / 18 k, so the cost per
//    particle-step at 1.25 mm is 1.0x that at 5 mm (Jacobi-PCG: 3.6x). Costs: peak memory
//    48 / 95 / 278 MiB against 27 / 58 / 149 (hypre's copy of A, the hierarchy, MPI), and
//    Debian's hypre is not built with OpenMP, so the AMG solve does not speed up with threads.
//    Earlier (5 mm, 2 threads, Jacobi-PCG 14 ms/step): Eigen CG-Jacobi 22, Eigen CG-IC 52,
//    CHOLMOD 203 ms/step.
//  - Retried steps: a coupling sub-iteration restores the state at n and steps again with the
//    interface at a new trial. Its PPE starts from the previous try's solution (ppe_retry_guess),
//    which differs from this try's by the trial's effect only, instead of from the pressure at n;
//    its neighbour lists are filtered from a superset of radius r_e + search_skin built by the
//    step's first try (NeighborSearch::build_from), while no particle has moved half the skin.
//  - the collision model is off by default; with the defaults above still water is stable
//    without it (test_mps_still_water.cpp).
#include <array>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "core/rotating_frame.hpp"
#include "core/stage_timer.hpp"
#include "core/vec.hpp"
#include "mps/generation.hpp"
#include "mps/lattice_constants.hpp"
#include "mps/linear_solver.hpp"
#include "mps/neighbor_search.hpp"
#include "mps/parameters.hpp"
#include "mps/pair_filter.hpp"
#include "mps/particles.hpp"
#include "mps/pressure_poisson.hpp"
#include "mps/wall_motion.hpp"

namespace mpsfem::mps {

/// The wall and ghost particles of one solid: a contiguous, fixed index range of Particles.
template <int dim> struct BoundaryGroup {
  std::string name;
  std::size_t first = 0, count = 0;        // particle index range [first, first + count)
  std::vector<Vec<dim>> reference;         // positions at rest, for prescribed motions [m]
  std::shared_ptr<const Motion<dim>> motion;  // null: static, or driven through set_boundary_state
  std::vector<std::int32_t> ghost_source;  // BoundaryBlock::source (group-local); empty: nearest wall
};

enum class Stage : int {
  boundary_motion,
  explicit_terms,
  neighbour_search,
  pair_filter,
  collision,
  density_surface,
  ppe_assembly,
  ppe_solve,
  correction,
  health_check,
  count_
};
constexpr int stage_count = static_cast<int>(Stage::count_);
const char* stage_name(Stage s);

struct StepReport {
  long step = 0;             // index of the completed step (1 for the first)
  double time = 0;           // time at the end of the step [s]
  double dt = 0;             // [s]
  int ppe_unknowns = 0;      // fluid + wall particles
  int ppe_iterations = 0;
  double ppe_residual = 0;   // relative residual [-]
  int surface_particles = 0;
  std::array<double, stage_count> stage_seconds{};  // wall time of each stage in this step [s]
};

template <int dim> class Fluid {
public:
  explicit Fluid(const Parameters<dim>& prm);

  // --- set-up (before the first step)
  /// Adds fluid particles (initial velocity v [m/s]); returns how many.
  std::size_t add_fluid(const std::vector<Vec<dim>>& x, const Vec<dim>& v = Vec<dim>::Zero());
  std::size_t add_fluid_box(const Vec<dim>& lo, const Vec<dim>& hi);
  /// Adds a solid's wall + ghost particles as a new boundary group; returns the group id.
  int add_boundary(const BoundaryBlock<dim>& block, const std::string& name);
  int add_tank(const Vec<dim>& lo, const Vec<dim>& hi, const std::string& name = "tank");
  /// ghost_where_covered: where another solid (a boundary particle of another group: a wall box, a
  /// structure's interface particles) sits one dp across a wetted face, that face's layer is made of
  /// ghosts, not wall particles, by apply_covered_faces (once every group is in): as a tank's walls are
  /// beyond its cavity (generate_tank: wall particles only within dp of the water's side). Without
  /// it every particle within dp of a wetted face is a wall particle (a PPE unknown), also under or
  /// beside another box (plate_3d README "Where the deficit comes from").
  int add_solid_box(const Vec<dim>& lo, const Vec<dim>& hi, const std::string& name, unsigned wetted_faces = ~0u,
                    bool ghost_where_covered = false);
  /// Makes the covered parts of ghost_where_covered boxes ghosts (once; the first step does it if
  /// no one did: call it when every boundary group is in). Returns how many wall particles it retyped.
  std::size_t apply_covered_faces();

  /// Pairs to drop after every neighbour search (applied in the order added; see pair_filter.hpp).
  void add_pair_filter(std::shared_ptr<PairFilter<dim>> filter);

  /// Solve in a rolling frame (core/rotating_frame.hpp): every fluid particle gets the frame's
  /// apparent body force b(x, v, t) in place of gravity, and the wall mirror (ghost pressures, the
  /// PPE's ghost Neumann term) uses b at its wall particle: dp/dn = rho b.n, the hydrostatics of
  /// the accelerating tank. The walls themselves stay at rest in the frame.
  void set_frame(std::shared_ptr<const RotatingFrame<dim>> frame);
  const RotatingFrame<dim>* frame() const { return frame_.get(); }

  // --- moving boundaries
  void set_motion(int group, std::shared_ptr<const Motion<dim>> motion);
  /// External driver (e.g. FEM coupling): positions [m] and velocities [m/s] of every particle
  /// of the group, in group order, to be used by the next step.
  void set_boundary_state(int group, std::span<const Vec<dim>> x, std::span<const Vec<dim>> v);
  /// Pressures [Pa] of the group's particles after the last step (wall: PPE, ghost: interpolated).
  std::span<const double> pressures(int group) const;
  /// The same as the PPE solved them, before the negative-pressure clamp. Only the wall particles'
  /// entries are meaningful (ghosts are no PPE unknowns: theirs are left from the previous step's
  /// interpolation). For loads on a structure, which read wall particles: the clamp is a device for the
  /// fluid particles' stability, and applied to the load it makes a sub-iterated step's fixed-point
  /// map flat wherever a trial state turns the whole interface to suction (cases/antoci_gate).
  std::span<const double> solved_pressures(int group) const;
  const BoundaryGroup<dim>& group(int g) const { return groups_.at(g); }
  int group_count() const { return static_cast<int>(groups_.size()); }

  // --- time stepping
  /// dt_fixed if set, else min(dt_max, courant dp / max |u|) over fluid particles [s].
  double stable_dt() const;
  StepReport step();
  StepReport step(double dt);

  // --- state
  /// What a step reads and writes, for sub-iterated coupling (restore_state(state()) after a step
  /// puts the fluid back where it was): the particle arrays, the neighbour lists (the viscous term
  /// uses the previous step's), the PPE warm start, time and step count. The stage timer and the
  /// linear solver's hierarchy-reuse counter continue.
  struct State {
    Particles<dim> particles;
    NeighborSearch<dim> neighbors;
    std::vector<double> ppe_solution;
    double time = 0;
    long step = 0;
  };
  /// Initialises the fluid first if it has not stepped yet (so that a restored state is complete).
  State state();
  /// state() into an existing State, reusing its buffers (no allocation once sized).
  void save_state(State& s);
  void restore_state(const State& s);
  /// What a restarted run continues from (lib/core/state_archive.hpp): State's contents (every
  /// particle array, the neighbour lists, the PPE warm start, time, step) and the domain bounds.
  /// Loading needs the fluid as the case builds it (same particle count).
  void archive(StateArchive& a);
  const Particles<dim>& particles() const { return p_; }
  /// Mutable state, for tests and drivers that need to edit particles directly.
  Particles<dim>& mutable_particles() { return p_; }
  const std::vector<Vec<dim>>& positions() const { return p_.position; }
  const std::vector<Vec<dim>>& velocities() const { return p_.velocity; }
  const std::vector<double>& pressure() const { return p_.pressure; }
  const std::vector<ParticleType>& types() const { return p_.type; }
  const std::vector<std::uint8_t>& surface() const { return p_.surface; }
  std::size_t fluid_count() const { return p_.size() - boundary_count_; }
  std::size_t boundary_count() const { return boundary_count_; }
  double time() const { return time_; }
  long step_count() const { return step_; }
  const Parameters<dim>& parameters() const { return prm_; }
  const LatticeConstants<dim>& constants() const { return lc_; }
  const StageTimer& timer() const { return timer_; }
  const NeighborSearch<dim>& neighbors() const { return nb_; }
  /// The last assembled PPE system (rows, nonzeros), for cost figures.
  const CsrSystem& ppe_system() const { return ppe_.system(); }

  // --- probes
  double water_level_at(const Vec<dim>& base) const;  // see probes.hpp
  double pressure_at(const Vec<dim>& point) const;    // see probes.hpp (radius re_density; not through pair filters)
  double kinetic_energy() const;                       // see probes.hpp
  double potential_energy() const;                     // see probes.hpp (the parameters' gravity)

private:
  Parameters<dim> prm_;
  LatticeConstants<dim> lc_;
  Particles<dim> p_;
  std::size_t boundary_count_ = 0;
  std::vector<BoundaryGroup<dim>> groups_;
  struct CoveredFaces {  // a ghost_where_covered box
    int group;
    Vec<dim> lo, hi;
    unsigned wetted;
  };
  std::vector<CoveredFaces> covered_faces_;
  bool covered_applied_ = false;
  std::vector<std::int32_t> ghost_source_;  // boundary particle -> wall particle it copies (-1: none)
  std::vector<char> rigid_wall_;            // boundary particle of a rigid wall group (no structure behind it)
  NeighborSearch<dim> nb_;
  std::vector<std::shared_ptr<PairFilter<dim>>> filters_;
  PressurePoisson<dim> ppe_;
  LinearSolver solver_;
  std::shared_ptr<const RotatingFrame<dim>> frame_;  // null: the inertial frame, body force = gravity
  std::vector<Vec<dim>> body_;  // with a frame: the body force per unit mass of every particle
  StageTimer timer_;
  std::array<int, stage_count> stage_id_{};
  // per-step buffers, sized once
  std::vector<Vec<dim>> work_;           // viscous acceleration / collision velocity change
  std::vector<double> x_solve_;
  std::vector<double> solved_boundary_pressure_;  // boundary particles' PPE pressure before the clamp
  // The last solved PPE solution and the step it solved (time, step count, dt before the step):
  // a retry of that step starts from it (Parameters::ppe_retry_guess).
  std::vector<double> last_solution_;
  struct StepKey {
    double time = -1, dt = 0;
    long step = -1;
    bool operator==(const StepKey&) const = default;
  } last_solution_key_;
  // Retried steps' neighbour superset (Parameters::search_skin): the step whose start was saved
  // last, the step the superset belongs to, and the positions it was built at.
  StepKey saved_at_, super_at_;
  NeighborSearch<dim> super_;
  std::vector<Vec<dim>> super_x_;
  std::vector<std::uint32_t> order_;
  std::vector<std::uint64_t> keys_;
  typename Particles<dim>::Scratch scratch_;
  double time_ = 0;
  long step_ = 0;
  bool initialised_ = false;

  void initialise();
  void map_ghosts();
  void search();  // neighbour lists at the current positions, then the pair filters
  void reorder_fluid();
  void interpolate_ghost_pressure();
  /// With a frame: body_ at time t from the current positions (and the fluid's velocities).
  void update_body(double t);
  const Vec<dim>& body(std::size_t i) const { return frame_ ? body_[i] : prm_.gravity; }
  void collide(double dt);
  OperatorContext<dim> context() const;
  [[noreturn]] void fail(std::size_t particle, const std::string& what) const;
};

}  // namespace mpsfem::mps
