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

  /// Energy the partitioned step has created at the interface so far [J, per unit depth in 2D]
  /// (the energy transfer analysis of Piperno & Farhat 2001). Over a structure step the structure
  /// receives F . du, with F = (F_n + F_n+1) / 2 the load average of Newmark's energy identity
  /// (gamma = 1/2, beta = 1/4), and the fluid gives F . dx, dx the move of the interface it saw:
  /// staggered, the previous step's du; sub-iterated, the converged trial's move, du to the
  /// tolerance. Zero for a strongly coupled step; an added-mass instability makes it grow.
  double interface_energy_error = 0;
  /// The work the interface load did on the structure so far, step by step in magnitude,
  /// sum |F . du| [J, per unit depth in 2D]: the scale of the account (the alarm's energy share).
  double interface_work = 0;
  Eigen::VectorXd seen_displacement;  // the structure displacement at which the fluid last saw the interface

  /// A structure step's share: its loads before (F_n) and after (F_n+1), its displacement before
  /// and after, and the displacement at which the fluid's step placed the interface particles.
  void account_interface_energy(const Eigen::VectorXd& load_before, const Eigen::VectorXd& load_after,
                                const Eigen::VectorXd& u_before, const Eigen::VectorXd& u_after, const Eigen::VectorXd& seen) {
    if (seen_displacement.size() != seen.size()) seen_displacement = u_before;  // the first step: at rest before
    if (load_after.size() == u_after.size()) {
      const auto du = (u_after - u_before) - (seen - seen_displacement);  // an expression, no temporary
      const double before = load_before.size() == u_after.size() ? load_before.dot(du) : 0.0;
      interface_energy_error += 0.5 * (load_after.dot(du) + before);
      const auto moved = u_after - u_before;
      const double before_moved = load_before.size() == u_after.size() ? load_before.dot(moved) : 0.0;
      interface_work += std::abs(0.5 * (load_after.dot(moved) + before_moved));
    }
    seen_displacement = seen;
  }
};

/// Reads [coupling.<name>] and attaches the interface particles to the fluid (before its first step).
template <int dim>
CouplingComponent<dim> read_coupling(Section c, const std::string& name, std::vector<StructureComponent<dim>>& structures,
                                     mps::Fluid<dim>& fluid);

}  // namespace mpsfem::scene
