#pragma once
// `mpsfem validate` and `mpsfem sweep`: run a case (and its variants), compute its metrics against
// the references, apply the gates, write metrics.json / sweep tables and the plots.
#include <filesystem>
#include <string>
#include <vector>

namespace mpsfem::validation {

struct ValidateOptions {
  std::filesystem::path case_file;
  std::string tier = "ci";
  std::vector<std::string> overrides;
  std::filesystem::path out_dir;
  // --from: re-evaluate the runs in this folder (one subfolder per run, as `validate` writes them,
  // or a single run's folder, taken as the base run) instead of running them.
  std::filesystem::path from_dir;
  std::filesystem::path reference_dir;  // empty: none given
  std::filesystem::path python = "/usr/bin/python3";
  std::filesystem::path plot_script;    // validation/plots/plot_validation.py
  bool plots = true;
  bool progress = true;
  /// --check: build every run and read every reference it needs, then stop (nothing run or written)
  bool check_only = false;
  /// With check_only: also write every run's size and time span here as JSON (for cost estimates).
  std::filesystem::path plan_json;
  /// --restart: continue an interrupted validate (or sweep) in out_dir. A run whose folder holds a
  /// checkpoint continues from it; one that finished (run.toml, no checkpoint) is taken as it is,
  /// after its parameters are checked as --from checks them; the others run.
  bool restart = false;
  bool any_revision = false;          // with restart: checkpoints of another code revision too
  double checkpoint_interval_s = -1;  // < 0: the case's time.checkpoint_wall_interval
  /// --jobs: run this many of the runs at a time, each in its own process (`executable validate
  /// ... --only-run NAME`, a sweep's `... --only-run variant_K`) on threads / jobs OpenMP threads. Pays where a run cannot use every
  /// core: the PPE's AMG solve is single-threaded (README "Coupled runs").
  int jobs = 1;
  std::filesystem::path executable;  // this program (for the --jobs processes)
  /// --only-run (internal, what --jobs starts): run only this run of the validate into its folder
  /// (continuing its checkpoint there), write its summary, and stop: no metrics, gates or plots.
  std::string only_run;
};

/// 0 when every gate passes, 1 when one fails. Bad input throws InputError before anything is
/// written: a case error, a reference curve that is missing or malformed, with --from a run folder
/// whose parameters.toml differs from the run's parameters as resolved now (outside [validation]).
int validate(const ValidateOptions& options);

struct SweepOptions {
  ValidateOptions base;
  std::vector<std::pair<std::string, std::vector<std::string>>> vary;  // key -> values (text)
  /// --stability: a stability envelope (issue #19). Each variant is classified: unstable (the run
  /// stopped on a numerical failure: the added-mass alarm, a health check, an invariant, a solver;
  /// its diagnostic kept; or it finished failing a metric marked `stability = true`), wrong (it finished and a gate of the case fails) or stable (it finished
  /// and every gate passes). Writes envelope.md / envelope.csv and envelope.png; an unstable
  /// variant is then a result, not a failure of the sweep.
  bool stability = false;
};

/// Runs the full product of the varied values; writes sweep.csv, sweep.md and error-vs-cost plots.
/// Returns 0, or 1 when a variant failed numerically (recorded in the table; not with stability).
int sweep(const SweepOptions& options);

}  // namespace mpsfem::validation
