#pragma once
// The simulation of one scene in dim dimensions: the components the case names, the probes, and
// the time loop. The coupled step (paper Fig. 3) is `advance()`.
#include <vector>

#include "core/rotating_frame.hpp"
#include "core/stage_timer.hpp"
#include "mps/fluid.hpp"
#include "scene/probe.hpp"
#include "scene/scene_check.hpp"
#include "scene/simulation.hpp"
#include "scene/coupling_component.hpp"
#include "scene/structure_component.hpp"

namespace mpsfem::io {
class ResultsFile;
}
namespace mpsfem {
class StateArchive;
}

namespace mpsfem::scene {

struct TimeControl {
  double end = 0.0;              // [s]
  double dt = 0.0;               // [s] fixed step; 0: the fluid's Courant-limited step
  double dt_max = 0.0;           // [s] ceiling of the adaptive step
  double output_interval = 0.0;  // [s] between field snapshots
  double probe_interval = 0.0;   // [s] between probe samples
  double checkpoint_wall_interval = 0.0;  // [s] of wall-clock time between checkpoints; 0: only on an interrupt
};

template <int dim>
class SceneSimulation final : public Simulation {
public:
  SceneSimulation(TimeControl time, std::unique_ptr<mps::Fluid<dim>> fluid, std::vector<StructureComponent<dim>> structures,
                  std::vector<CouplingComponent<dim>> couplings, std::vector<Probe> probes,
                  std::vector<SceneCheck> checks = {}, std::shared_ptr<const RotatingFrame<dim>> frame = nullptr);

  RunResult run(const RunOptions& options) override;
  double end_time() const override { return time_.end; }
  double dt_ceiling() const override { return time_.dt > 0 ? time_.dt : time_.dt_max; }
  bool fixed_dt() const override { return time_.dt > 0; }
  RunSize size() const override;
  std::vector<std::string> active_stages() const override;
  std::vector<std::string> probe_names() const override {
    std::vector<std::string> out;
    for (const auto& p : probes_) out.push_back(p.name);
    return out;
  }

private:
  /// One step of the scene, the serial staggered scheme of the paper's Fig. 3: interface particles
  /// to the structure's state, fluid step, interface loads, structure step. With a sub-iterated
  /// coupling scheme (aitken, iqn_ils) the step is advance_subiterated instead.
  void advance(double dt);
  /// One strongly coupled step: Dirichlet-Neumann block Gauss-Seidel on the structure's
  /// displacement at n+1, accelerated (lib/coupling/interface_accelerator.hpp).
  /// A step that fails is taken again as two halves, `halvings` levels deep (step_halvings).
  void advance_subiterated(double dt, int halvings);
  void subiterated_step(double dt);
  /// The fluid and the coupled structure back to the state subiterated_step saved at the step's start.
  void restore_step_start();
  /// The case's invariants ([checks]); the first violated one stops the run (NumericalError).
  void check_invariants(long step, double t);
  double next_dt(double t) const;
  /// In a rolling frame: structure k's apparent body force for its next step, which ends at t_next.
  void apply_frame_load(std::size_t k, double t_next);
  // The time loop's own state, kept in a checkpoint with the components'.
  struct LoopState {
    double t = 0, next_probe = 0, next_output = 0;
    long step = 0;
    double wall_time_s = 0;  // of the run before this process (a restarted run's earlier parts)
  };
  /// Everything a restarted run continues from (lib/core/state_archive.hpp), saved or loaded.
  void archive(StateArchive& a, LoopState& loop);
  void write_checkpoint(const RunOptions& o, io::ResultsFile& out, LoopState loop);
  void declare_output(io::ResultsFile& out) const;
  /// What the run will write: its snapshots, probe rows, and two checkpoints (the one being
  /// written beside the last), in bytes; checked against the disk's free space before it starts.
  std::uintmax_t output_bytes_estimate() const;
  void write_snapshot(io::ResultsFile& out, double t) const;

  TimeControl time_;
  std::unique_ptr<mps::Fluid<dim>> fluid_;
  std::vector<StructureComponent<dim>> structures_;
  std::vector<CouplingComponent<dim>> couplings_;
  std::vector<int> coupling_of_;             // per structure: its interface, or -1
  std::vector<double> structure_window_dt_;  // per structure: fluid time since its last step
  std::unique_ptr<coupling::InterfaceAccelerator> accelerator_;  // null: staggered
  // Sub-iterated steps: the state at step n, kept as members so that their buffers are reused.
  typename mps::Fluid<dim>::State fluid_state_n_;
  typename fem::Structure<dim>::State structure_state_n_;
  std::vector<Probe> probes_;
  std::vector<SceneCheck> checks_;
  std::shared_ptr<const RotatingFrame<dim>> frame_;  // null: the inertial frame
  StageTimer timer_;
  int stage_structure_ = -1, stage_output_ = -1, stage_probes_ = -1, stage_interface_motion_ = -1,
      stage_interface_loads_ = -1, stage_checks_ = -1, stage_subiteration_ = -1;
  long newton_iterations_ = 0, ppe_iterations_ = 0, fluid_solves_ = 0;
  Eigen::VectorXd u_before_, load_before_;  // a staggered structure step's displacement and load at its start
};

}  // namespace mpsfem::scene
