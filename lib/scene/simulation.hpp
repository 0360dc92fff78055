#pragma once
// A scene built from a case file: only the components it names, behind one dimension-free
// interface (the dimension is read from the case and dispatched once, in build()).
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "core/case_file.hpp"
#include "scene/run_result.hpp"

namespace mpsfem::scene {

struct RunOptions {
  std::filesystem::path out_dir;  // results.h5, results.xdmf, probes.csv, parameters.toml
  std::string label;              // for the progress line
  bool progress = true;
  std::string case_name, tier;
  std::string parameters_toml, parameters_json;  // the resolved case, stored with the results
  // Benchmarks: stop after max_steps (0: run to the end time); the stage timers and the wall
  // time restart after warmup_steps, so that start-up costs stay out of the figures.
  long max_steps = 0;
  long warmup_steps = 0;
  // Checkpoints (out_dir/checkpoint.h5): every checkpoint_interval_s of wall-clock time (< 0: the
  // case's [time] checkpoint_wall_interval; 0: none) and when interrupted (SIGINT/SIGTERM).
  double checkpoint_interval_s = -1;
  // Continue the run in out_dir from its checkpoint: the case, tier and resolved parameters must be
  // the checkpoint's (InputError otherwise, before anything is written), and so must the code
  // revision unless any_revision. results.h5 and probes.csv keep the records up to the checkpoint.
  bool restart = false;
  bool any_revision = false;
  bool checkpoint_at_max_steps = true;  // a run stopped by max_steps can be continued (benchmarks: off)
};

/// The resolved parameter that changes no result, beside [validation]: a checkpoint (restart) and
/// a run folder (validate --from) are not refused for it.
inline constexpr const char* checkpoint_interval_key = "time.checkpoint_wall_interval";

class Simulation {
public:
  virtual ~Simulation() = default;
  /// Runs to the end time. A numerical failure (NaN, escape, a solver not converging) or an
  /// interrupt stops the run: the results written so far are flushed and closed (they stay
  /// readable), and the result says failed/interrupted with the diagnostic.
  virtual RunResult run(const RunOptions& options) = 0;
  virtual double end_time() const = 0;
  /// The fixed time step, or the ceiling of the adaptive one [s] (cost estimates).
  virtual double dt_ceiling() const = 0;
  /// Whether the time step is fixed ([time] dt), not adapted below dt_max by the Courant limit.
  virtual bool fixed_dt() const = 0;
  virtual RunSize size() const = 0;
  /// One line per active component and stage, for the run log.
  virtual std::vector<std::string> active_stages() const = 0;
  /// The probes' names, in case-file order (what a validation may refer to).
  virtual std::vector<std::string> probe_names() const = 0;
};

/// Reads every table of the case except [validation] (strictly: type, unit, range) and builds the
/// simulation. The caller runs CaseFile::check_all_read() once it has read what else it needs.
std::unique_ptr<Simulation> build(CaseFile& file);

/// Whether `checkpoint` continues the run `o` describes (case, tier, resolved parameters, code
/// revision unless o.any_revision): InputError naming it otherwise. run() checks it too; a caller
/// with several runs (validate, sweep) checks them all before the first one starts.
void check_checkpoint(const std::filesystem::path& checkpoint, const RunOptions& o);

/// The code revision this binary was built from (git, at configure time).
std::string code_revision();

}  // namespace mpsfem::scene
