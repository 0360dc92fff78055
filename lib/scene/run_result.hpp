#pragma once
// What a finished (or stopped) run hands back: its probe histories, its size and its cost.
#include <map>
#include <string>
#include <vector>

#include "core/stage_timer.hpp"
#include "core/time_series.hpp"

namespace mpsfem::scene {

struct RunSize {
  long structure_nodes = 0;
  long structure_elements = 0;
  long structure_dofs = 0;
  long fluid_particles = 0;
  long boundary_particles = 0;
  double particle_spacing = 0;  // the fluid's dp [m]; 0 without a fluid
};

struct RunResult {
  std::vector<std::string> probe_names;        // in case-file order
  std::map<std::string, TimeSeries> probes;    // SI units
  std::vector<std::string> active_stages;      // what this scene built
  std::vector<StageTimer::Row> stages;         // wall time per stage
  RunSize size;
  long steps = 0;
  long fluid_solves = 0;       // fluid steps taken, sub-iterations and halved steps included
  long ppe_iterations = 0;     // summed over the fluid solves
  long ppe_rows = 0, ppe_nonzeros = 0;  // the last PPE system's size
  long newton_iterations = 0;  // summed over the steps and structures
  double simulated_time_s = 0.0;
  double wall_time_s = 0.0;
  double peak_memory_mib = 0.0;
  std::string out_dir;
  // A run that stopped early (numerical failure or interrupt) still returns what it recorded.
  bool failed = false;
  bool interrupted = false;
  std::string failure;
  // A restarted run: the step it continued from (the stage times cover the steps since; the wall
  // time and the iteration counts cover the whole run). -1: not restarted.
  long restarted_at_step = -1;
  std::string revision;  // the code revision that ran it (a restarted run: the last part's)
};

}  // namespace mpsfem::scene
