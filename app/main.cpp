// mpsfem: the one executable. Cases are data: `mpsfem validate cases/cantilever` reads
// cases/cantilever/case.toml and needs no recompilation.
// Exit codes: 0 success / every gate passed, 1 a gate failed or the run stopped numerically,
// 2 bad input (nothing written), 130 interrupted.
#include <CLI/CLI.hpp>

#include <array>
#include <cmath>
#include <cstdlib>
#include <optional>
#include <filesystem>
#include <iostream>

#include "core/case_file.hpp"
#include "core/error.hpp"
#include "core/interrupt.hpp"
#include "core/units.hpp"
#include "io/killed_file_recovery.hpp"
#include "bench.hpp"
#include "scene/simulation.hpp"
#include "validation/src/run_folder.hpp"
#include "validation/src/runner.hpp"

namespace fs = std::filesystem;
using namespace mpsfem;

namespace {

fs::path case_file_of(const std::string& arg) {
  const fs::path p(arg);
  if (fs::is_directory(p)) return p / "case.toml";
  return p;
}

std::string case_name_of(const fs::path& case_file) { return fs::absolute(case_file).parent_path().filename().string(); }

fs::path reference_dir_of(const std::string& arg) {
  if (!arg.empty()) return arg;
  if (const char* env = std::getenv("MPSFEM_REFERENCE_DIR")) return env;
  return {};
}

void print_stage_table(const scene::RunResult& r) {
  std::cout << "\n| stage | wall time [s] | share |\n|---|---|---|\n";
  double total = 0.0;
  for (const auto& s : r.stages) total += s.seconds;
  for (const auto& s : r.stages)
    std::cout << "| " << s.name << " | " << s.seconds << " | " << (total > 0 ? 100.0 * s.seconds / total : 0.0)
              << " % |\n";
  std::cout << "\nsteps " << r.steps;
  if (r.fluid_solves > r.steps && r.steps > 0)
    std::cout << " (fluid steps solved " << r.fluid_solves << ": " << static_cast<double>(r.fluid_solves) / r.steps
              << " per step, sub-iterations and halvings)";
  if (r.fluid_solves > 0)
    std::cout << ", PPE iterations " << r.ppe_iterations << " (" << static_cast<double>(r.ppe_iterations) / r.fluid_solves
              << " per solve)";
  std::cout << ", Newton iterations " << r.newton_iterations << ", wall time " << r.wall_time_s << " s, peak memory "
            << r.peak_memory_mib << " MiB\nresults: " << r.out_dir << "/results.h5 (+ results.xdmf, probes.csv)\n";
}

// --checkpoint-every: "600" (s), "10 min", "1 h"; 0 turns interval checkpoints off.
double wall_interval_of(const std::string& text) {
  if (text.empty()) return -1;  // the case's
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    throw InputError("--checkpoint-every", text, "expected a wall-clock time such as \"600 s\" or \"10 min\"");
  }
  std::string unit = text.substr(used);
  unit.erase(0, unit.find_first_not_of(' '));
  const auto u = unit.empty() ? std::optional<Unit>(Unit{{0, 0, 1}, 1.0}) : parse_unit(unit);
  if (!u || u->dimension != std::array<int, 3>{0, 0, 1} || !(v >= 0) || !std::isfinite(v))
    throw InputError("--checkpoint-every", text, "expected a non-negative wall-clock time such as \"600 s\" or \"10 min\"");
  return v * u->to_si;
}

struct RestartOptions {
  std::string dir;           // --restart DIR
  bool any_revision = false;
  double checkpoint_every = -1;
};

int run_command(const std::string& case_arg, const std::string& out, const std::string& tier,
                const std::vector<std::string>& sets, const fs::path& reference_dir, long max_steps,
                const RestartOptions& ro) {
  const auto file = case_file_of(case_arg);
  auto cf = CaseFile::load(file, tier, sets);
  cf->set_reference_dir(reference_dir);
  auto sim = scene::build(*cf);
  cf->root().skip("validation");
  cf->check_all_read();
  std::cerr << "resolved parameters (SI):\n" << cf->resolved_toml() << "active:\n";
  for (const auto& s : sim->active_stages()) std::cerr << "  " << s << "\n";
  scene::RunOptions o;
  if (!ro.dir.empty() && !out.empty() && fs::path(out) != fs::path(ro.dir))
    throw InputError("--out", out, "a restarted run continues in its own folder (--restart " + ro.dir + "): drop --out");
  o.out_dir = !ro.dir.empty() ? fs::path(ro.dir) : out.empty() ? fs::path("out") / (case_name_of(file) + "-run") : fs::path(out);
  o.restart = !ro.dir.empty();
  o.any_revision = ro.any_revision;
  o.checkpoint_interval_s = ro.checkpoint_every;
  o.label = case_name_of(file);
  o.case_name = case_name_of(file);
  o.tier = tier;
  o.parameters_toml = cf->resolved_toml();
  o.parameters_json = cf->resolved_json();
  o.max_steps = max_steps;
  const auto result = sim->run(o);
  print_stage_table(result);
  if (result.restarted_at_step >= 0)
    std::cout << "restarted at step " << result.restarted_at_step << ": the stage times cover the steps since, the "
              << "wall time and the iteration counts the whole run\n";
  if (result.interrupted) throw Interrupted(result.failure);
  validation::write_run_summary(o.out_dir, result);
  if (result.failed) throw NumericalError(result.failure);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"mpsfem: partitioned MPS-FEM solver and V&V suite (Zhang, Zhao & Wan 2021)"};
  app.require_subcommand(1);

  // run has its own tier (none: the case's base); validate's and sweep's default to ci. (One shared
  // variable took ci from their defaults, and `mpsfem run CASE` ran the ci tier.)
  std::string case_arg, out, tier, run_tier, reference_dir, from;
  std::vector<std::string> sets, vary;
  bool no_plots = false;
  bool stability = false;

  auto* run = app.add_subcommand("run", "run a case and write results.h5 / results.xdmf / probes.csv");
  run->add_option("case", case_arg, "case directory (holding case.toml) or case file")->required();
  run->add_option("--out", out, "output directory (default out/<case>-run)");
  run->add_option("--tier", run_tier, "apply the overrides of [tiers.<tier>] (e.g. ci, full; default: none, the case's base)");
  run->add_option("--set", sets, "override a value: key=value (dotted key, TOML value or \"5 mm\")");
  run->add_option("--reference-dir", reference_dir,
                  "directory of the public reference data, for motions read from it (default: $MPSFEM_REFERENCE_DIR)");
  long max_steps = 0;
  run->add_option("--max-steps", max_steps,
                  "stop after this many steps, counted from the run's start (0: run to the end); the stopped run "
                  "leaves a checkpoint and can be continued with --restart")
      ->check(CLI::NonNegativeNumber);
  RestartOptions restart;
  std::string checkpoint_every;
  run->add_option("--restart", restart.dir,
                  "continue the run in DIR from its checkpoint (same case, --tier and --set; results.h5 and "
                  "probes.csv keep their records up to it)");
  bool any_revision = false;
  run->add_flag("--any-revision", any_revision, "with --restart: continue a checkpoint written by another code revision");
  run->add_option("--checkpoint-every", checkpoint_every,
                  "wall-clock time between checkpoints, e.g. \"10 min\" (default: the case's "
                  "time.checkpoint_wall_interval, 30 min; 0: only when interrupted)");

  auto* validate = app.add_subcommand("validate", "run a case with its variants, compute metrics, apply gates, plot");
  validate->add_option("case", case_arg, "case directory or case file")->required();
  validate->add_option("--out", out, "output directory (default out/<case>-<tier>)");
  validate->add_option("--tier", tier, "ci (coarse, minutes) or full (paper resolution)")->default_val("ci");
  validate->add_option("--set", sets, "override a value: key=value");
  validate->add_option("--reference-dir", reference_dir,
                       "directory of the public reference curves (default: $MPSFEM_REFERENCE_DIR)");
  validate->add_flag("--no-plots", no_plots, "skip the matplotlib figures");
  bool check_only = false;
  validate->add_flag("--check", check_only,
                     "build every run and read every reference it needs, then stop: nothing is run or written");
  std::string plan_json;
  validate->add_option("--plan-json", plan_json, "with --check: write every run's size and time span to this JSON file");
  int jobs = 1;
  validate->add_option("--jobs", jobs,
                       "run this many of the runs at a time, each in its own process on threads / jobs OpenMP "
                       "threads (the PPE's AMG solve is single-threaded: two one-thread runs beat two two-thread runs "
                       "one after the other)")
      ->check(CLI::PositiveNumber);
  std::string only_run;
  validate->add_option("--only-run", only_run, "(internal: what --jobs starts) run only this run of the validate")
      ->group("");
  validate->add_option("--from", from,
                       "re-evaluate an earlier validate's output folder (or one run's folder, as the base run) "
                       "without running: metrics, gates, tables, figures (default --out: that folder)");

  std::string restart_validate;
  for (auto* sub : {validate}) {
    sub->add_option("--restart", restart_validate,
                    "continue the interrupted validate whose output folder is DIR: interrupted runs continue from "
                    "their checkpoints, finished ones are taken as they are (their parameters checked)");
    sub->add_flag("--any-revision", any_revision,
                  "with --restart or --from: take checkpoints and run folders written by another code revision (the "
                  "parameters it did not have yet are printed and taken as resolved now)");
    sub->add_option("--checkpoint-every", checkpoint_every, "wall-clock time between checkpoints (see run)");
  }

  auto* sweep = app.add_subcommand("sweep", "run the product of varied values; tabulate metrics against cost");
  sweep->add_option("case", case_arg, "case directory or case file")->required();
  sweep->add_option("--vary", vary, "key=v1,v2,... (repeatable)")->required();
  sweep->add_option("--out", out, "output directory (default out/<case>-sweep)");
  sweep->add_option("--tier", tier, "tier to start from")->default_val("ci");
  sweep->add_option("--set", sets, "override a value for every variant: key=value");
  sweep->add_option("--reference-dir", reference_dir, "directory of the public reference curves");
  sweep->add_flag("--no-plots", no_plots, "skip the matplotlib figures");
  sweep->add_flag("--stability", stability, "classify every variant: stable, wrong (a gate fails) or unstable (stopped); write envelope.md/.csv/.png");
  sweep->add_option("--restart", restart_validate, "continue the interrupted sweep whose output folder is DIR");
  sweep->add_flag("--any-revision", any_revision, "with --restart: continue checkpoints written by another code revision");
  sweep->add_option("--checkpoint-every", checkpoint_every, "wall-clock time between checkpoints (see run)");
  sweep->add_option("--jobs", jobs, "run this many variants at a time, each in its own process (see validate --jobs)")
      ->check(CLI::PositiveNumber);
  sweep->add_option("--only-run", only_run, "(internal: what --jobs starts) run only this variant's folder")->group("");

  std::string h5_file;
  auto* recover = app.add_subcommand("recover", "make the results.h5 of a killed run readable by every HDF5 reader "
                                                "(ParaView); the writer must have ended");
  recover->add_option("file", h5_file, "results.h5")->required()->check(CLI::ExistingFile);

  app::BenchOptions bo;
  auto* bench = app.add_subcommand("bench", "throughput of the pipeline: particle-steps/s, ms per stage, PPE (and "
                                            "coupling sub-) iterations, peak memory, a memory-bandwidth triad (a benchmark, not a test)");
  bench->add_option("case", bo.case_arg, "case to benchmark")->default_val("cases/dam_break");
  bench->add_option("--dp", bo.spacings, "particle spacings (\"case\": the case's own)")->delimiter(',')->default_str("5 mm,2.5 mm,1.25 mm");
  bench->add_option("--threads", bo.threads, "OpenMP thread counts")->delimiter(',')->default_str("1,2");
  bench->add_option("--radius-laplacian", bo.laplacian_radii, "Laplacian radii r_e/dp (\"case\": the case's own)")->delimiter(',')->default_str("4.01,3.1");
  bench->add_option("--steps", bo.steps, "timed steps per run")->default_val(50);
  bench->add_option("--warmup", bo.warmup, "untimed steps before them")->default_val(10);
  bench->add_option("--set", bo.overrides, "override a case value: key=value");
  bench->add_option("--tier", bo.tier, "the case's tier (default: its base)");

  CLI11_PARSE(app, argc, argv);
  if (bench->parsed()) return app::bench(bo);
  if (recover->parsed()) {
    const bool changed = io::recover_killed_file(h5_file);
    std::cout << h5_file << (changed ? ": cleared the open-for-writing mark" : ": already closed cleanly") << "\n";
    return 0;
  }
  install_interrupt_handler();
  std::string continue_hint;  // how to continue an interrupted command

  try {
    restart.any_revision = any_revision;
    restart.checkpoint_every = wall_interval_of(checkpoint_every);
    if (run->parsed()) {
      const std::string dir = !restart.dir.empty() ? restart.dir : !out.empty() ? out : "out/" + case_name_of(case_file_of(case_arg)) + "-run";
      continue_hint = "mpsfem run " + case_arg + " --restart '" + dir + "'" + (run_tier.empty() ? "" : " --tier " + run_tier) +
                      (sets.empty() ? "" : " --set ...(the same)");
    }
    if (run->parsed()) return run_command(case_arg, out, run_tier, sets, reference_dir_of(reference_dir), max_steps, restart);

    validation::ValidateOptions vo;
    vo.case_file = case_file_of(case_arg);
    vo.tier = tier;
    vo.overrides = sets;
    vo.reference_dir = reference_dir_of(reference_dir);
    vo.plots = !no_plots;
    vo.python = MPSFEM_PYTHON;
    vo.plot_script = fs::path(MPSFEM_SOURCE_DIR) / "validation/plots/plot_validation.py";
    vo.restart = !restart_validate.empty();
    vo.any_revision = any_revision;
    vo.checkpoint_interval_s = restart.checkpoint_every;
    if (vo.restart && !out.empty() && fs::path(out) != fs::path(restart_validate))
      throw InputError("--out", out, "--restart " + restart_validate + " continues in that folder: drop --out");
    if (validate->parsed())
      vo.out_dir = vo.restart ? fs::path(restart_validate) : !out.empty() ? fs::path(out) : !from.empty() ? fs::path(from)
                                                           : fs::path("out") / (case_name_of(vo.case_file) + "-" + tier);
    else
      vo.out_dir = vo.restart ? fs::path(restart_validate)
                   : out.empty() ? fs::path("out") / (case_name_of(vo.case_file) + "-sweep") : fs::path(out);
    continue_hint = std::string("mpsfem ") + (validate->parsed() ? "validate " : "sweep ") + case_arg + " --tier " + tier +
                    " --restart '" + vo.out_dir.string() + "'" + (sets.empty() && vary.empty() ? "" : " (with the same --set/--vary)");
    if (validate->parsed()) {
      vo.from_dir = from;
      vo.check_only = check_only;
      vo.plan_json = plan_json;
      vo.jobs = jobs;
      vo.only_run = only_run;
      if (!only_run.empty()) continue_hint.clear();  // the --jobs validate that started it says how
      vo.executable = fs::read_symlink("/proc/self/exe");
      if (jobs > 1 && !from.empty()) throw InputError("--jobs", std::to_string(jobs), "--from runs nothing: drop --jobs");
      return validation::validate(vo);
    }
    validation::SweepOptions so;
    vo.jobs = jobs;
    vo.only_run = only_run;
    if (!only_run.empty()) continue_hint.clear();  // the --jobs sweep that started it says how
    vo.executable = fs::read_symlink("/proc/self/exe");
    so.base = vo;
    so.stability = stability;
    for (const auto& v : vary) {
      const auto eq = v.find('=');
      if (eq == std::string::npos) throw InputError("--vary", v, "expected key=v1,v2,...");
      std::vector<std::string> values;
      std::string rest = v.substr(eq + 1), cur;
      for (char c : rest) {
        if (c == ',') values.push_back(cur), cur.clear();
        else cur += c;
      }
      values.push_back(cur);
      so.vary.emplace_back(v.substr(0, eq), values);
    }
    return validation::sweep(so);
  } catch (const InputError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  } catch (const Interrupted& e) {
    std::cerr << "stopped: " << e.what() << " (results so far are flushed and readable)\n";
    if (!continue_hint.empty()) std::cerr << "continue with: " << continue_hint << "\n";
    return 130;
  } catch (const NumericalError& e) {
    std::cerr << "numerical failure: " << e.what() << " (results so far are flushed and readable)\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "internal error: " << e.what() << "\n";
    return 3;
  }
}
