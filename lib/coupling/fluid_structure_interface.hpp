#pragma once
// One wetted structure surface coupled to the MPS fluid (paper §3.1, CSS scheme, Fig. 3): owns the
// interface particles, their motion, the load transfer and the load averaging window.
//
// Per fluid step (structure at step n known):
//   iface.move_particles(structure, fluid);   // x, v of the boundary group from the FE state
//   fluid.step(dt);
//   iface.collect_loads(structure, fluid);    // wall pressures -> nodal forces, into the window
//   if (iface.loads_ready()) { iface.apply_loads(structure); structure.step(k dt); }
#include <memory>
#include <string>

#include "coupling/force_audit.hpp"
#include "coupling/interface_load.hpp"
#include "coupling/interface_motion.hpp"
#include "coupling/interface_particles.hpp"
#include "coupling/interpolation.hpp"
#include "coupling/load_window.hpp"
#include "coupling/thin_structure_filter.hpp"
#include "fem/structure.hpp"
#include "mps/fluid.hpp"

namespace mpsfem::coupling {

struct CouplingOptions {
  InterfaceOptions particles;                      ///< dp, wall depth, ghost layers
  Interpolation interpolation = Interpolation::sfbi;
  double re = 0;                                   ///< KFBI radius for motion and loads [m]; <= 0: dp
  int load_window = 1;                             ///< fluid steps averaged per structure step
  bool fluid_normals = false;                      ///< load along the paper's n^F instead of -n^S
  /// Load the structure with the wall particles' pressure as the PPE solved it, negative values
  /// included (mps::Fluid::solved_pressures), instead of the clamped one the fluid moves with.
  bool unclamped_load = false;
  double normal_re = 0;                            ///< radius of n^F [m]; <= 0: 2.1 dp
  /// Thin structures do not leak (thin_structure_filter.hpp): the fluid's neighbour lists lose
  /// every pair that sees through the structure, and the particles of opposite faces stay apart
  /// (sets particles.separate_sides). false: the earlier behaviour, for comparison.
  bool thin_structure_filter = true;
  /// The filter's clamp extension (thin_structure_filter.hpp): the support beyond a clamp does
  /// not connect the structure's two sides. 2D.
  bool clamp_extension = false;
};

template <int dim>
class FluidStructureInterface {
public:
  /// `s` must stay at the same address (it is read by reference in later calls only).
  FluidStructureInterface(const fem::Structure<dim>& s, const std::string& group, const CouplingOptions& options);

  /// Adds the boundary group to the fluid (before its first step) and remembers its id; with
  /// thin_structure_filter, also registers the filter with the fluid.
  int attach(mps::Fluid<dim>& fluid, const std::string& name);
  int fluid_group() const { return fluid_group_; }

  /// The boundary group's positions and velocities (and the filter's barrier) from s's state.
  void move_particles(const fem::Structure<dim>& s, mps::Fluid<dim>& fluid);
  /// The same for a trial state of the structure (nodal u, v on all dofs): sub-iterated coupling.
  /// The filter's barrier follows s's own state (step n while the step sub-iterates, as in the
  /// staggered scheme), so that it stays the same in every sub-iteration of a step.
  void move_particles_to(const fem::Structure<dim>& s, const Eigen::VectorXd& u, const Eigen::VectorXd& v,
                         mps::Fluid<dim>& fluid);
  /// Nodal forces from the fluid's last step, added to the averaging window; returns their audit
  /// (moments about `center`).
  ForceAudit<dim> collect_loads(const fem::Structure<dim>& s, const mps::Fluid<dim>& fluid,
                                const Vec<dim>& center = Vec<dim>::Zero());
  bool loads_ready() const { return window_.full(); }
  /// What carries over from step to step (the load window; the particles and the filter's barrier
  /// are set from the structure at the start of every step), for a restarted run.
  void archive(StateArchive& a) { window_.archive(a); }
  /// Averaged window load -> s.set_external_forces; starts a new window.
  void apply_loads(fem::Structure<dim>& s);

  const InterfaceParticles<dim>& particles() const { return *particles_; }
  const InterfaceMotion<dim>& motion() const { return *motion_; }
  const InterfaceLoad<dim>& load() const { return *load_; }
  const CouplingOptions& options() const { return options_; }
  /// Null without thin_structure_filter or before attach.
  const ThinStructureFilter<dim>* filter() const { return filter_.get(); }

private:
  void require_attached() const;
  CouplingOptions options_;
  std::unique_ptr<InterfaceParticles<dim>> particles_;  // heap: the load keeps a pointer to it
  std::unique_ptr<InterfaceMotion<dim>> motion_;
  std::unique_ptr<InterfaceLoad<dim>> load_;
  LoadWindow window_;
  const fem::Structure<dim>* structure_;
  std::shared_ptr<ThinStructureFilter<dim>> filter_;
  int fluid_group_ = -1;
};

}  // namespace mpsfem::coupling
