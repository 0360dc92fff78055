#include "coupling/fluid_structure_interface.hpp"

#include <stdexcept>

#include "coupling/fluid_normals.hpp"

namespace mpsfem::coupling {

template <int dim>
FluidStructureInterface<dim>::FluidStructureInterface(const fem::Structure<dim>& s, const std::string& group,
                                                      const CouplingOptions& options)
    : options_(options), window_(options.load_window), structure_(&s) {
  options_.particles.separate_sides = options_.thin_structure_filter;
  particles_ = std::make_unique<InterfaceParticles<dim>>(s, group, options_.particles);
  const double re = options_.re > 0 ? options_.re : options_.particles.dp;
  motion_ = std::make_unique<InterfaceMotion<dim>>(*particles_, s, options_.interpolation, re);
  load_ = make_interface_load(options_.interpolation, *particles_, s, re);
}

template <int dim>
int FluidStructureInterface<dim>::attach(mps::Fluid<dim>& fluid, const std::string& name) {
  fluid_group_ = fluid.add_boundary(particles_->block(), name);
  if (options_.thin_structure_filter) {
    const auto& prm = fluid.parameters();
    filter_ = std::make_shared<ThinStructureFilter<dim>>(*structure_, *particles_, fluid.group(fluid_group_).first,
                                                         prm.re_laplacian * prm.dp, options_.clamp_extension);
    fluid.add_pair_filter(filter_);
  }
  return fluid_group_;
}

template <int dim>
void FluidStructureInterface<dim>::require_attached() const {
  if (fluid_group_ < 0) throw std::logic_error("coupling: interface not attached to a fluid");
}

template <int dim>
void FluidStructureInterface<dim>::move_particles(const fem::Structure<dim>& s, mps::Fluid<dim>& fluid) {
  require_attached();
  motion_->apply(s, fluid, fluid_group_);
  if (filter_) filter_->update(s);
}

template <int dim>
void FluidStructureInterface<dim>::move_particles_to(const fem::Structure<dim>& s, const Eigen::VectorXd& u,
                                                     const Eigen::VectorXd& v, mps::Fluid<dim>& fluid) {
  require_attached();
  motion_->apply(u, v, fluid, fluid_group_);
  if (filter_) filter_->update(s);
}

template <int dim>
ForceAudit<dim> FluidStructureInterface<dim>::collect_loads(const fem::Structure<dim>& s, const mps::Fluid<dim>& fluid,
                                                            const Vec<dim>& center) {
  require_attached();
  const std::span<const double> p =
      options_.unclamped_load ? fluid.solved_pressures(fluid_group_) : fluid.pressures(fluid_group_);
  std::vector<Vec<dim>> d = structure_traction_directions(*particles_, s);
  if (options_.fluid_normals) {
    const double re = options_.normal_re > 0 ? options_.normal_re : 2.1 * options_.particles.dp;
    d = fluid_normals(fluid, fluid_group_, *particles_, re, std::span<const Vec<dim>>(d));
  }
  const Eigen::VectorXd f = load_->nodal_forces(p, d);
  window_.add(f);
  return audit_forces(f, *particles_, s, p, std::span<const Vec<dim>>(d), center);
}

template <int dim>
void FluidStructureInterface<dim>::apply_loads(fem::Structure<dim>& s) {
  s.set_external_forces(window_.take());
}

template class FluidStructureInterface<2>;
template class FluidStructureInterface<3>;

}  // namespace mpsfem::coupling
