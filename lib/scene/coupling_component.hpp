#pragma once
// One fluid-structure interface of a scene ([coupling.<name>]): a structure's wetted physical
// group, the MPS boundary particles bound to it, SFBI or KFBI, and the latest force audit.
#include <memory>
#include <string>
#include <vector>

#include "core/case_file.hpp"
#include "coupling/alternation_monitor.hpp"
#include "coupling/fluid_structure_interface.hpp"
#include "coupling/interface_accelerator.hpp"
#include "scene/structure_component.hpp"

namespace mpsfem::scene {

template <int dim>
struct CouplingComponent {
  std::string name;
  int structure = -1;  // index into the scene's structures
  std::unique_ptr<coupling::FluidStructureInterface<dim>> interface;
  coupling::ForceAudit<dim> audit;  // of the last fluid step
  Vec<dim> moment_centre = Vec<dim>::Zero();
  coupling::SubiterationOptions subiteration;  // scheme and its settings (staggered: none)
  int subiterations = 1;                       // of the last step (staggered: 1)
  double subiteration_residual = 0;            // |r| / |d - d_n| at the last step's end (staggered: 0)
  long unconverged_steps = 0;                  // steps taken at max_subiterations under accept_residual
  long halved_steps = 0;                       // failed steps taken again as two halves (step_halvings)
  /// Stops the run when the interface force alternates step to step (coupling/alternation_monitor.hpp).
  coupling::AlternationMonitor<dim> alternation{20, 0.2};
};

/// Reads [coupling.<name>] and attaches the interface particles to the fluid (before its first step).
template <int dim>
CouplingComponent<dim> read_coupling(Section c, const std::string& name, std::vector<StructureComponent<dim>>& structures,
                                     mps::Fluid<dim>& fluid);

}  // namespace mpsfem::scene
