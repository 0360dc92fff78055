#include "validation/src/runner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <set>
#include <sstream>

#include <toml++/toml.h>

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <thread>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "core/error.hpp"
#include "core/interrupt.hpp"
#include "core/units.hpp"
#include "io/results_file.hpp"
#include "scene/simulation.hpp"
#include "validation/src/analytical.hpp"
#include "validation/src/curve_file.hpp"
#include "validation/src/gates.hpp"
#include "validation/src/metrics.hpp"
#include "validation/src/plan.hpp"
#include "validation/src/run_folder.hpp"
#include "validation/src/static_reference.hpp"

namespace fs = std::filesystem;

namespace mpsfem::validation {
namespace {

struct Run {
  std::string name;   // "base", "convergence/<label>", variant name, sweep label
  std::string group;  // "base", "convergence", variant name, "sweep"
  std::string label;  // legend text
  std::unique_ptr<CaseFile> file;
  std::unique_ptr<scene::Simulation> sim;
  scene::RunResult result;
  bool failed = false;
  std::string failure;
  bool summary_known = true;  // --from without run.toml: steps, sizes, cost unknown
  std::string unavailable;    // --from: why the run's data is missing (its metrics are then not passed)
  std::string twin;           // an earlier run of the same resolved parameters: not run, its results taken
  RunStatus status() const { return {name, failed, failure, result.simulated_time_s, result.steps, unavailable}; }
};

// Loads and builds one run; every input error surfaces here, before anything is written.
Run prepare(const ValidateOptions& o, const std::vector<std::string>& extra, std::string name, std::string group,
            std::string label, Plan* plan) {
  Run r;
  r.name = std::move(name);
  r.group = std::move(group);
  r.label = std::move(label);
  auto overrides = o.overrides;
  overrides.insert(overrides.end(), extra.begin(), extra.end());
  r.file = CaseFile::load(o.case_file, o.tier, overrides);
  r.file->set_reference_dir(o.reference_dir);
  r.sim = scene::build(*r.file);
  auto root = r.file->root();
  if (plan)
    *plan = Plan::read(root.section("validation"));
  else
    root.skip("validation");
  r.file->check_all_read();
  return r;
}

// Every probe the validation names (a metric's, a probe reference's, a figure's) is one of the base
// run's: a misspelt name would otherwise surface only after the runs.
void check_probe_names(const Plan& plan, const Run& base, const fs::path& case_file) {
  const auto names = base.sim->probe_names();
  auto check = [&](const std::string& key, const std::string& probe) {
    if (probe.empty() || std::find(names.begin(), names.end(), probe) != names.end()) return;
    std::string list;
    for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
    throw InputError(case_file.string(), key, "no probe named '" + probe + "' (the case's probes: " + list + ")");
  };
  for (const auto& m : plan.metrics) check("validation.metrics." + m.name + ".probe", m.probe);
  for (const auto& r : plan.references)
    if (r.kind == "probe") check("validation.references." + r.name + ".probe", r.probe);
  for (const auto& f : plan.figures) check("validation.figures." + f.name + ".probe", f.probe);
}

void load(Run& r, const fs::path& folder, bool any_revision);

// What a run folder holds for --restart (and, without it, whether it is safe to run into).
enum class FolderState { fresh, unfinished, finished };
FolderState folder_state(const fs::path& dir) {
  if (fs::exists(dir / "checkpoint.h5")) return FolderState::unfinished;
  if (fs::exists(dir / "run.toml") && fs::exists(dir / "probes.csv")) return FolderState::finished;
  return FolderState::fresh;
}

// How a run of this validate (or sweep) is run in `dir`: its identity (case, tier, resolved
// parameters) is also what a checkpoint there must match.
scene::RunOptions run_options(const Run& r, const ValidateOptions& o, const fs::path& dir) {
  scene::RunOptions ro;
  ro.restart = o.restart && folder_state(dir) == FolderState::unfinished;
  ro.any_revision = o.any_revision;
  ro.checkpoint_interval_s = o.checkpoint_interval_s;
  ro.out_dir = dir;
  ro.label = r.name;
  ro.progress = o.progress;
  ro.case_name = o.case_file.parent_path().filename().string();
  ro.tier = o.tier;
  ro.parameters_toml = r.file->resolved_toml();
  ro.parameters_json = r.file->resolved_json();
  return ro;
}

// Without --restart, a folder holding an unfinished run's checkpoint stops the command before any
// run starts (its hours of work are not overwritten); with it, the runs that finished are taken
// as they are. Called after every input is checked, before the first run.
void check_run_folders(const ValidateOptions& o, const std::vector<std::pair<Run*, fs::path>>& runs) {
  for (const auto& [r, dir] : runs) {
    const FolderState s = folder_state(dir);
    if (!o.restart && s == FolderState::unfinished)
      throw InputError((dir / "checkpoint.h5").string(), "",
                       "run '" + r->name + "' was interrupted here: continue with --restart (the same command, "
                       "and --out " + o.out_dir.string() + "), or delete the folder to start afresh");
    if (o.restart && s == FolderState::unfinished) {  // a checkpoint it cannot continue stops it now, not hours in
      scene::check_checkpoint(dir / "checkpoint.h5", run_options(*r, o, dir));
    }
    if (o.restart && s == FolderState::finished) {
      load(*r, dir, o.any_revision);  // parameters checked now, not after hours
      const std::string& rev = r->result.revision;
      if (rev != scene::code_revision() && !o.any_revision)
        throw InputError((dir / "run.toml").string(), "revision",
                         "run '" + r->name + "' finished with code revision " + (rev.empty() ? "(not recorded)" : rev) +
                             ", this binary is " + scene::code_revision() +
                             ": take it anyway with --any-revision, or delete the folder to run it again");
    }
  }
}

void execute(Run& r, const ValidateOptions& o, const fs::path& dir) {
  if (o.restart && folder_state(dir) == FolderState::finished) {
    std::cerr << "   finished before: taken from " << dir.string() << "\n";
    return;  // loaded by check_run_folders
  }
  r.result = r.sim->run(run_options(r, o, dir));
  if (r.result.interrupted) throw Interrupted(r.result.failure);
  write_run_summary(dir, r.result);
  r.failed = r.result.failed;
  r.failure = r.result.failure;
  if (r.failed) std::cerr << "run '" << r.name << "' stopped: " << r.failure << "\n";
}

// A twin is not run: say whose results it takes (both run paths, the tests read it).
void announce_twin(const Run& r) {
  std::cerr << "== run " << r.name << ": the resolved parameters of run '" << r.twin << "': its results\n";
}

// --jobs: the runs to run (with --restart: those not finished), each in its own process (`validate
// ... --only-run NAME`, or `sweep ... --only-run variant_K`: the same parameters, and with --restart
// the run's checkpoint continued), jobs at a time, the costliest first; then every run is read back
// from its folder as --restart reads a finished one. Ctrl-C reaches the processes directly; a
// SIGTERM to this one is passed on, so that every running run leaves its checkpoint.
extern "C" char** environ;
struct ProcessRun {
  Run* run;
  std::string folder;  // under o.out_dir; also the --only-run the process gets
};
void run_as_processes(const std::vector<ProcessRun>& runs, const ValidateOptions& o, const std::vector<std::string>& command) {
  int threads = 1;
#ifdef _OPENMP
  threads = omp_get_max_threads();
#endif
  std::vector<const ProcessRun*> queue;
  for (const auto& r : runs)
    if (!(o.restart && folder_state(o.out_dir / r.folder) == FolderState::finished)) queue.push_back(&r);
  auto cost = [](const ProcessRun* p) {
    const auto s = p->run->sim->size();
    const double units = double(s.fluid_particles + s.boundary_particles + s.structure_dofs);
    return units * p->run->sim->end_time() / std::max(p->run->sim->dt_ceiling(), 1e-12);
  };
  std::stable_sort(queue.begin(), queue.end(), [&](const ProcessRun* a, const ProcessRun* b) { return cost(a) > cost(b); });
  std::cerr << "== " << queue.size() << " run(s), " << std::min<std::size_t>(o.jobs, queue.size())
            << " at a time on " << threads << " thread(s) shared between them\n";

  // A run gets the threads divided by the runs that will run beside it: the last one alone gets
  // them all.
  auto start = [&](const ProcessRun& r, int per_job) {
    std::vector<std::string> env_text;
    for (char** e = environ; *e; ++e)
      if (std::string(*e).rfind("OMP_NUM_THREADS=", 0) != 0) env_text.emplace_back(*e);
    env_text.push_back("OMP_NUM_THREADS=" + std::to_string(per_job));
    std::vector<char*> envp;
    for (auto& e : env_text) envp.push_back(e.data());
    envp.push_back(nullptr);
    std::vector<std::string> args{o.executable.string()};
    args.insert(args.end(), command.begin(), command.end());
    args.insert(args.end(), {"--tier", o.tier, o.restart ? "--restart" : "--out", o.out_dir.string(), "--only-run",
                             r.folder, "--no-plots"});
    for (const auto& s : o.overrides) args.insert(args.end(), {"--set", s});
    if (!o.reference_dir.empty()) args.insert(args.end(), {"--reference-dir", o.reference_dir.string()});
    if (o.any_revision) args.push_back("--any-revision");
    if (o.checkpoint_interval_s >= 0)
      args.insert(args.end(), {"--checkpoint-every", std::to_string(o.checkpoint_interval_s) + " s"});
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    pid_t pid = 0;
    if (const int e = posix_spawn(&pid, o.executable.c_str(), nullptr, nullptr, argv.data(), envp.data()); e != 0)
      throw std::runtime_error("--jobs: cannot start " + o.executable.string() + ": " + std::strerror(e));
    return pid;
  };

  std::map<pid_t, const ProcessRun*> running;
  std::vector<std::string> broken, interrupted;  // runs whose process did not end as a run ends
  std::size_t next = 0;
  bool stopping = false;
  while ((!stopping && next < queue.size()) || !running.empty()) {  // stopping: no new run starts
    while (!stopping && next < queue.size() && running.size() < static_cast<std::size_t>(o.jobs)) {
      const std::size_t beside = std::min<std::size_t>(o.jobs, running.size() + (queue.size() - next));
      const int per_job = std::max(1, threads / static_cast<int>(beside));
      const ProcessRun* r = queue[next++];
      std::cerr << "== run " << r->run->name << ": started on " << per_job << " thread(s)\n";
      running[start(*r, per_job)] = r;
    }
    if (!stopping && interrupt_requested()) {
      stopping = true;
      for (const auto& [pid, r] : running) kill(pid, SIGTERM);
    }
    int status = 0;
    const pid_t done = waitpid(-1, &status, WNOHANG);
    if (done <= 0) {
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
      continue;
    }
    const auto it = running.find(done);
    if (it == running.end()) continue;
    const std::string name = it->second->run->name;
    running.erase(it);
    const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    if (code == 130 || code == 128 + SIGINT || code == 128 + SIGTERM) interrupted.push_back(name);
    else if (code != 0 && code != 1) broken.push_back("'" + name + "' (exit " + std::to_string(code) + ")");
  }
  if (!interrupted.empty() || stopping) {
    std::string list;
    for (const auto& n : interrupted) list += (list.empty() ? "" : ", ") + n;
    throw Interrupted("runs " + (list.empty() ? std::string("(none running)") : list) +
                      " interrupted; each left its checkpoint in " + o.out_dir.string() + "/<run>");
  }
  if (!broken.empty()) {
    std::string list;
    for (const auto& b : broken) list += (list.empty() ? "" : ", ") + b;
    throw std::runtime_error("--jobs: the process of run " + list + " ended without finishing its run (its message is above)");
  }
  for (const auto& r : runs) {
    load(*r.run, o.out_dir / r.folder, o.any_revision);
    if (r.run->failed) std::cerr << "run '" << r.run->name << "' stopped: " << r.run->failure << "\n";
  }
}

// Runs whose resolved parameters are an earlier run's (a convergence study's finest level that is
// the base run) are run once: the later ones are marked here and take the earlier one's results.
// (Outside [validation], which only the base run reads.)
void find_twins(std::vector<Run>& runs) {
  std::vector<toml::table> resolved;
  for (const auto& r : runs) resolved.push_back(toml::parse(r.file->resolved_toml()));
  for (std::size_t k = 1; k < runs.size(); ++k)
    for (std::size_t j = 0; j < k; ++j)
      if (runs[j].twin.empty() && differing_keys(resolved[j], resolved[k], "validation").empty()) {
        runs[k].twin = runs[j].name;
        break;
      }
}
void take_twins(std::vector<Run>& runs) {
  for (auto& r : runs) {
    if (r.twin.empty()) continue;
    const auto& t = *std::find_if(runs.begin(), runs.end(), [&](const Run& x) { return x.name == r.twin; });
    r.result = t.result;
    r.failed = t.failed;
    r.failure = t.failure;
    r.summary_known = t.summary_known;
    r.unavailable = t.unavailable;
  }
}

std::string fmt(double v) {
  if (!std::isfinite(v)) return std::isinf(v) ? (v > 0 ? "inf" : "-inf") : "n/a";
  std::ostringstream os;
  os << std::setprecision(4) << v;
  return os.str();
}

// --from: the run's probes and summary from `folder` instead of running it. The folder's
// parameters must be the run's as resolved now (outside [validation]), else InputError.
void load(Run& r, const fs::path& folder, bool any_revision) {
  r.result.out_dir = folder.string();
  if (!fs::exists(folder / "probes.csv")) {
    r.unavailable = (fs::is_directory(folder) ? "no probes.csv in run folder " : "run folder not found: ") + folder.string();
    r.summary_known = false;
    return;
  }
  const fs::path params = folder / "parameters.toml";
  if (!fs::exists(params))
    throw InputError(params.string(), "", "missing: cannot check that the run folder holds this case, tier and --set");
  toml::table recorded;
  try {
    recorded = toml::parse_file(params.string());
  } catch (const toml::parse_error& e) {
    throw InputError(params.string(), "", std::string("not valid TOML: ") + std::string(e.description()));
  }
  const toml::table now = toml::parse(r.file->resolved_toml());
  auto keys = differing_keys(recorded, now, "validation");
  keys.erase(std::remove(keys.begin(), keys.end(), scene::checkpoint_interval_key), keys.end());
  // Keys that the folder's older revision did not have (absent there, every other value the same):
  // taken with --any-revision, and said, as a checkpoint's are (scene::check_checkpoint).
  const auto absent_there = [&](const std::string& k) { return !recorded.at_path(k); };
  if (!keys.empty() && any_revision && std::all_of(keys.begin(), keys.end(), absent_there)) {
    const fs::path summary = folder / "run.toml";
    const std::string then = fs::exists(summary) ? read_run_summary(summary).revision : "";
    if (then != scene::code_revision()) {
      std::cerr << "warning: " << params.string() << ": written by revision " << (then.empty() ? "(not recorded)" : then)
                << ", which did not have " << keys.size() << " of this revision's parameters; taken as resolved now:";
      for (const auto& k : keys) std::cerr << " " << k;
      std::cerr << "\n";
      keys.clear();
    }
  }
  if (!keys.empty()) {
    std::ostringstream os;
    os << "run folder " << folder.string() << " was run with other parameters than the case resolves to now "
       << "(same case file, --tier and --set?):";
    const auto text = [](const toml::table& t, const std::string& key) {
      const auto v = t.at_path(key);
      std::ostringstream s;
      if (!v) s << "(absent)";
      else if (v.is_floating_point()) s << std::setprecision(10) << *v.value<double>();
      else s << v;
      return s.str();
    };
    for (std::size_t k = 0; k < keys.size() && k < 5; ++k)
      os << (k ? ";" : "") << " " << keys[k] << " = " << text(recorded, keys[k]) << " there, " << text(now, keys[k]) << " now";
    if (keys.size() > 5) os << "; and " << keys.size() - 5 << " more";
    throw InputError(params.string(), keys.front(), os.str());
  }
  auto probes = read_probes_csv(folder / "probes.csv");
  const fs::path summary = folder / "run.toml";
  if (fs::exists(summary)) {
    r.result = read_run_summary(summary);
  } else {
    // No summary: cost unknown; a run whose probes end early stopped (it is not passed).
    r.summary_known = false;
    r.result.wall_time_s = r.result.peak_memory_mib = std::nan("");
    static const std::vector<double> none;
    const auto& any = probes.empty() ? none : probes.begin()->second.t;
    r.result.simulated_time_s = any.empty() ? 0.0 : any.back();
    const double dt = any.size() >= 2 ? any[any.size() - 1] - any[any.size() - 2] : 0.0;
    if (any.empty() || any.back() + 1.5 * dt < r.sim->end_time()) {
      r.result.failed = true;
      r.result.failure = "probes.csv ends at t = " + fmt(r.result.simulated_time_s) + " s, before the end time " +
                         fmt(r.sim->end_time()) + " s (no run.toml says why)";
    }
  }
  r.result.probes = std::move(probes);
  r.result.out_dir = folder.string();
  r.failed = r.result.failed;
  r.failure = r.result.failure;
}

void load_all(std::vector<Run>& runs, const fs::path& dir, bool any_revision) {
  if (!fs::is_directory(dir)) throw InputError(dir.string(), "", "--from: folder not found");
  // A single run's folder (a sweep variant, an `mpsfem run` output) is the base run.
  const bool single = fs::exists(dir / "probes.csv");
  for (auto& r : runs) {
    if (!r.twin.empty()) continue;  // take_twins
    if (single && r.name != "base") {
      r.unavailable = "not run: " + dir.string() + " holds a single run, taken as the base run";
      r.summary_known = false;
      continue;
    }
    load(r, single ? dir : dir / r.name, any_revision);
  }
}

// The references of a plan, resolved once: curves and values by name before any run starts (a
// missing or malformed file, or no reference directory, is an InputError then), analytical
// solutions per probe and run when first asked for.
class References {
public:
  References(const Plan& plan, const ValidateOptions& o) : plan_(plan), o_(o) {}
  /// The runs of this validation, where a probe reference of another run looks (none: a sweep).
  void set_runs(const std::vector<Run>* runs) { runs_ = runs; }

  void check(const std::set<std::string>& names) {
    for (const auto& n : names)
      if (plan_.reference(n)->kind != "analytical" && plan_.reference(n)->kind != "probe") load_curve_or_value(n);
  }

  const Reference& get(const std::string& name, const std::string& probe, const Run& run) {
    static const Reference none;
    if (name.empty()) return none;
    const auto& spec = *plan_.reference(name);
    if (spec.kind != "analytical" && spec.kind != "probe") return load_curve_or_value(name);
    const std::string key = name + "\n" + probe + "\n" + run.name;
    if (auto it = cache_.find(key); it != cache_.end()) return it->second;
    if (spec.kind == "probe") {  // another probe of the same run, or a probe of another run
      Reference ref;
      const Run* of = &run;
      if (!spec.run.empty()) {
        of = nullptr;
        if (runs_)
          for (const auto& r : *runs_)
            if (r.name == spec.run) of = &r;
      }
      if (!of) {
        ref.missing = "run '" + spec.run + "' is not part of this evaluation";
      } else {
        const auto it = of->result.probes.find(spec.probe);
        if (of->failed) ref.missing = "run " + of->name + " failed";
        else if (it == of->result.probes.end()) ref.missing = "no probe named '" + spec.probe + "' in run " + of->name;
        else ref.curve = it->second;
      }
      ref.description = "probe '" + spec.probe + "' of " + (spec.run.empty() ? "the same run" : "run '" + spec.run + "'") +
                        (spec.source.empty() ? "" : " (" + spec.source + ")");
      return cache_[key] = ref;
    }
    auto a = spec.solution == "static_structure"
                 ? static_structure(*run.file, spec.target, spec.block, probe, run.sim->end_time())
                 : analytical_solution(spec.solution, spec.target, spec.block, probe, run.file->resolved(),
                                       run.sim->end_time(), o_.case_file.string());
    return cache_[key] = Reference{a.curve, a.scalars, "analytical: " + a.formula, ""};
  }

private:
  const Reference& load_curve_or_value(const std::string& name) {
    if (auto it = cache_.find(name); it != cache_.end()) return it->second;
    const auto& spec = *plan_.reference(name);
    Reference ref;
    if (spec.kind == "value") {
      ref.scalars["value"] = spec.value;
      std::ostringstream os;
      os << "value " << spec.value << (spec.source.empty() ? "" : " (" + spec.source + ")");
      ref.description = os.str();
    } else {
      const std::string key = "validation.references." + name + ".file";
      if (o_.reference_dir.empty())
        throw InputError(o_.case_file.string(), key,
                         "no reference directory: pass --reference-dir or set MPSFEM_REFERENCE_DIR (needed for " +
                             spec.file + ")");
      const fs::path p = o_.reference_dir / spec.file;
      if (!fs::exists(p)) throw InputError(p.string(), key, "reference file missing");
      ref.curve = read_reference_curve(p.string(), spec);
      ref.description = "curve " + p.string() + (spec.source.empty() ? "" : " (" + spec.source + ")") +
                        (spec.zero_at_start ? ", shifted to start at 0" : "");
    }
    return cache_[name] = ref;
  }

  const Plan& plan_;
  const ValidateOptions& o_;
  std::map<std::string, Reference> cache_;
  const std::vector<Run>* runs_ = nullptr;
};

// The references the metrics evaluated on the given runs (and the figures) use.
std::set<std::string> used_references(const Plan& plan, bool base_only, bool figures) {
  std::set<std::string> names;
  for (const auto& m : plan.metrics)
    if (!base_only || m.run == "base")
      for (const auto* n : {&m.reference, &m.reference_upper})
        if (!n->empty()) names.insert(*n);
  if (figures)
    for (const auto& f : plan.figures) names.insert(f.references.begin(), f.references.end());
  return names;
}

// The results.h5 of a run: <dir>/<run>/, or with --from on a single run's folder, <dir>/ itself.
fs::path snapshot_results(const fs::path& dir, const std::string& run, bool from) {
  const fs::path p = fs::absolute(dir / run / "results.h5");
  if (from && run == "base" && !fs::exists(p) && fs::exists(dir / "results.h5")) return fs::absolute(dir / "results.h5");
  return p;
}

MetricResult evaluate_one(const MetricSpec& m, const Run& r, References& refs) {
  const auto it = r.result.probes.find(m.probe);
  return evaluate(m, it == r.result.probes.end() ? nullptr : &it->second, refs.get(m.reference, m.probe, r), r.status(),
                  refs.get(m.reference_upper, m.probe, r));
}

// The metric on its run; with minus_run, minus the same metric on that run (e.g. how much earlier
// the impact comes without the gate). The gate, if any, is then re-applied to the difference.
MetricResult evaluate_run(const MetricSpec& m, const Run& r, References& refs, const std::vector<Run>& runs) {
  MetricResult res = evaluate_one(m, r, refs);
  if (m.minus_run.empty()) return res;
  const Run* other = nullptr;
  for (const auto& o : runs)
    if (o.name == m.minus_run) other = &o;
  res.definition += " on run '" + m.run + "' minus the same on run '" + m.minus_run + "'";
  if (!other) {
    res.missing = "no run named '" + m.minus_run + "'";
  } else {
    const MetricResult b = evaluate_one(m, *other, refs);
    if (!b.missing.empty() && res.missing.empty()) res.missing = "run " + m.minus_run + ": " + b.missing;
    res.value -= b.value;
    res.measured = res.value;
    res.reference_value = std::nan("");
  }
  apply_gate(m, res);
  return res;
}

// A run's count (steps, nodes): n/a when --from found no summary.
std::string count_text(long v, const Run& r) { return r.summary_known ? std::to_string(v) : "n/a"; }

std::string gate_text(const MetricResult& m) {
  if (m.limit) return "<= " + fmt(*m.limit);
  if (m.range) return "[" + fmt(m.range->first) + ", " + fmt(m.range->second) + "]";
  return "(report)";
}

toml::array to_array(const std::vector<double>& v) {
  toml::array a;
  for (double x : v) a.push_back(x);
  return a;
}

toml::table metric_json(const MetricResult& m) {
  toml::table t;
  if (std::isfinite(m.value)) t.insert("value", m.value);
  else t.insert("value", fmt(m.value));
  if (m.limit) t.insert("limit", *m.limit);
  if (m.range) t.insert("limit", toml::array{m.range->first, m.range->second});
  if (!m.limit && !m.range) t.insert("limit", "none (reported only)");
  t.insert("pass", m.pass);
  // the measured quantity and the reference's, for relative errors: their sign (early or late,
  // above or below) is not in the gated |value|
  if (std::isfinite(m.reference_value) && std::isfinite(m.measured)) {
    t.insert("measured", m.measured);
    t.insert("reference_value", m.reference_value);
  }
  if (const auto e = signed_error(m)) t.insert("signed_error", *e);
  // energy_created gates the largest gain; its net change is signed (< 0: energy removed)
  if (m.kind == "energy_created" && std::isfinite(m.measured)) t.insert("net_change", m.measured);
  if (!m.cycle_means.empty()) t.insert("cycle_means", to_array(m.cycle_means));
  t.insert("reference", m.reference);
  t.insert("run", m.run);
  t.insert("definition", m.definition);
  t.insert("why", m.why);
  if (!m.missing.empty()) t.insert("missing", m.missing);
  return t;
}

void write_text(const fs::path& p, const std::string& text);

// A paper's parameter table beside the resolved parameters of the runs standing for its columns;
// also written to <out>/<table>.md.
std::string parameter_table(const ParameterTableSpec& spec, const std::vector<Run>& runs, const fs::path& out_dir) {
  toml::table paper;
  try {
    paper = toml::parse_file(spec.paper);
  } catch (const toml::parse_error& e) {
    throw InputError(spec.paper, "", std::string("cannot read the paper's table: ") + std::string(e.description()));
  }
  const toml::table* t = paper[spec.table].as_table();
  if (!t) throw InputError(spec.paper, spec.table, "no such table");
  std::ostringstream os;
  os << "\n### " << (*t)["title"].value_or(spec.table) << " (paper) beside this run's resolved parameters\n\n| quantity |";
  for (const auto& c : spec.columns) os << " paper (" << c << ") | here (" << c << ") |";
  os << "\n|---|";
  for (std::size_t k = 0; k < spec.columns.size(); ++k) os << "---|---|";
  os << "\n";
  for (const auto& row : spec.rows) {
    os << "| " << row.quantity << (row.unit.empty() ? "" : " [" + row.unit + "]") << " |";
    const toml::array* pv = (*t)[row.quantity].as_array();
    for (std::size_t k = 0; k < spec.columns.size(); ++k) {
      std::ostringstream pcell;
      if (pv && k < pv->size()) {
        if (auto d = pv->get(k)->value<double>()) pcell << *d;
        else if (auto str = pv->get(k)->value<std::string>()) pcell << *str;
      }
      std::string here = "-";
      for (const auto& r : runs) {
        if (r.name != spec.columns[k] || !r.file) continue;
        std::ostringstream h;
        if (row.key == "@fluid_particles") h << r.result.size.fluid_particles;
        else if (row.key == "@structure_elements") h << r.result.size.structure_elements;
        else if (auto v = r.file->resolved().at_path(row.key); v.is_number())
          h << *v.value<double>() / (row.unit.empty() ? 1.0 : parse_unit(row.unit)->to_si);
        else if (auto str = v.value<std::string>()) h << *str;
        else h << "(not set)";
        here = h.str();
      }
      os << " " << (pcell.str().empty() ? "-" : pcell.str()) << " | " << here << " |";
    }
    os << "\n";
  }
  write_text(out_dir / (spec.table + ".md"), os.str());
  return os.str();
}

toml::table run_json(const Run& r) {
  toml::table t = r.summary_known ? run_summary(r.result) : toml::table{{"summary", "unknown"}};
  t.insert("label", r.label);
  t.insert("out_dir", r.result.out_dir);
  if (!r.unavailable.empty()) t.insert("missing", r.unavailable);
  return t;
}

void write_text(const fs::path& p, const std::string& text) {
  std::ofstream out(p);
  if (!out) throw std::runtime_error("cannot write " + p.string());
  out << text;
}

std::string to_json(const toml::table& t) {
  std::ostringstream os;
  os << toml::json_formatter{t} << "\n";
  return os.str();
}

// Series for the plots: every probe of the requested runs, and the reference curves.
toml::table figure_json(const FigureSpec& f, const std::vector<Run>& runs, const Plan& plan, References& refs,
                        const fs::path& out_dir) {
  toml::table fig;
  fig.insert("name", f.name);
  fig.insert("title", f.title);
  fig.insert("x_label", f.x_label);
  fig.insert("y_label", f.y_label);
  fig.insert("file", (out_dir / (f.name + ".png")).string());
  toml::array series;
  for (const Run& r : runs) {
    bool wanted = false;
    for (const auto& g : f.runs) wanted = wanted || g == r.group || g == r.name;
    auto it = r.result.probes.find(f.probe);
    if (!wanted || it == r.result.probes.end()) continue;
    std::vector<double> y = it->second.y;
    for (auto& v : y) v *= f.y_scale;
    series.push_back(toml::table{{"label", r.label + (r.failed ? " (stopped)" : "")}, {"style", "line"},
                                 {"t", to_array(it->second.t)},
                                 {"y", to_array(y)}});
  }
  // A run that completed, else any: a curve needs no run state, an analytical solution only the
  // scene's parameters, which a stopped run has too.
  const Run* any = runs.empty() ? nullptr : &runs.front();
  for (const Run& r : runs)
    if (!r.failed && r.unavailable.empty()) {
      any = &r;
      break;
    }
  for (const auto& name : f.references) {
    if (!any) break;
    const auto& ref = refs.get(name, f.probe, *any);
    TimeSeries c = ref.curve;
    if (c.empty() && ref.scalars.count("value"))
      c = TimeSeries{{0.0, any->sim->end_time()}, {ref.scalars.at("value"), ref.scalars.at("value")}};
    for (auto& v : c.y) v *= f.y_scale;
    const auto* spec = plan.reference(name);
    series.push_back(toml::table{{"label", spec->source.empty() ? name : spec->source},
                                 {"style", spec->style == "points" || (spec->style.empty() && spec->kind == "curve" && c.size() < 30)
                                               ? "points" : "reference"},
                                 {"t", to_array(c.t)}, {"y", to_array(c.y)}});
  }
  fig.insert("series", series);
  return fig;
}

void run_plots(const ValidateOptions& o, const fs::path& plot_data) {
  if (!o.plots) return;
  if (o.plot_script.empty() || !fs::exists(o.plot_script)) {
    std::cerr << "plots skipped: plot script not found (" << o.plot_script << ")\n";
    return;
  }
  const std::string cmd = "\"" + o.python.string() + "\" \"" + o.plot_script.string() + "\" \"" + plot_data.string() + "\"";
  if (std::system(cmd.c_str()) != 0) std::cerr << "plots failed: " << cmd << "\n";
}

void print_table(const std::vector<MetricResult>& ms, std::ostream& os) {
  os << "\n| metric | run | value | signed error | gate | pass |\n|---|---|---|---|---|---|\n";
  for (const auto& m : ms) {
    std::string verdict = m.pass ? "PASS" : "FAIL";
    if (m.missing.rfind("run failed", 0) == 0)
      verdict = "FAIL (" + m.missing.substr(0, m.missing.find(')') + 1) + ": see the runs table)";
    else if (m.missing.rfind("not run", 0) == 0) verdict = "NOT RUN (" + m.missing.substr(9) + "; not passed)";
    else if (!m.missing.empty()) verdict = "FAIL (" + m.missing + ")";
    os << "| " << m.name << " | " << m.run << " | " << fmt(m.value) << " | " << signed_error_text(m) << " | "
       << gate_text(m) << " | " << verdict << " |\n";
  }
}

// The numeric value of a TOML literal such as "6 mm" or 0.006 (for refinement ratios).
double literal_value(const std::string& literal) {
  std::string s = literal;
  if (!s.empty() && (s.front() == '"' || s.front() == '\'')) s = s.substr(1, s.size() - 2);
  std::size_t used = 0;
  double v = std::stod(s, &used);
  const auto rest = s.substr(used);
  if (rest.find_first_not_of(' ') != std::string::npos)
    if (auto u = parse_unit(rest)) v *= u->to_si;
  return v;
}

std::vector<MetricResult> convergence_study(const ConvergenceSpec& c, const std::vector<Run>& runs, const Plan& plan,
                                            References& refs, toml::table& json, std::string& md) {
  std::vector<const Run*> study;
  const Run* finest = nullptr;
  for (const auto& r : runs) {
    if (r.group == "convergence") study.push_back(&r);
    if (r.group == "convergence_reference") finest = &r;
  }
  std::vector<double> h;
  for (const auto& v : c.values) h.push_back(literal_value(v));
  std::map<std::string, std::vector<MetricResult>> per_metric;
  std::map<std::string, MetricResult> finest_results;
  for (const auto& name : c.metrics)
    for (const auto& m : plan.metrics)
      if (m.name == name) {
        for (const Run* r : study) per_metric[name].push_back(evaluate_one(m, *r, refs));
        if (finest) finest_results[name] = evaluate_one(m, *finest, refs);
      }

  // q of each study run: the change of the measured quantity vs the finest run, else the value.
  std::map<std::string, std::vector<ConvergencePoint>> points;
  for (const auto& name : c.metrics)
    for (std::size_t i = 0; i < study.size(); ++i) {
      const auto& e = per_metric[name][i];
      ConvergencePoint p{study[i]->name, e.value, e.missing};
      if (finest) {
        const auto& f = finest_results[name];
        p.q = std::abs(e.measured - f.measured) / std::abs(f.measured);
        if (p.missing.empty() && !f.missing.empty()) p.missing = "finest run " + finest->name + ": " + f.missing;
      }
      points[name].push_back(p);
    }

  std::ostringstream t;
  t << "\n## Convergence in " << c.parameter << (finest ? " (self-convergence against " + finest->label + ")" : "")
    << "\n\n| " << c.parameter << " | nodes | particles | wall time [s] |";
  for (const auto& name : c.metrics) t << " " << name << " | measured |" << (finest ? " change vs finest |" : "");
  t << "\n|---|---|---|---|";
  for (std::size_t k = 0; k < c.metrics.size(); ++k) t << (finest ? "---|---|---|" : "---|---|");
  t << "\n";
  toml::array rows;
  const auto size_cells = [&](const Run& r) {
    t << " | " << count_text(r.result.size.structure_nodes, r) << " | " << count_text(r.result.size.fluid_particles, r) << " | "
      << fmt(r.result.wall_time_s) << " |";
  };
  for (std::size_t i = 0; i < study.size(); ++i) {
    const Run& r = *study[i];
    t << "| " << c.labels[i];
    size_cells(r);
    toml::table row{{"run", r.name}, {"value", h[i]}};
    if (r.summary_known)
      row.insert("wall_time_s", r.result.wall_time_s), row.insert("steps", r.result.steps),
          row.insert("structure_nodes", r.result.size.structure_nodes),
          row.insert("fluid_particles", r.result.size.fluid_particles);
    for (const auto& name : c.metrics) {
      const auto& e = per_metric[name][i];
      t << " " << fmt(e.value) << " | " << fmt(e.measured) << " |";
      if (std::isfinite(e.value)) row.insert(name, e.value);
      if (std::isfinite(e.measured)) row.insert(name + ".measured", e.measured);
      if (finest) {
        const double d = points[name][i].q;
        t << " " << fmt(d) << " |";
        if (std::isfinite(d)) row.insert(name + ".change_vs_finest", d);
      }
    }
    t << "\n";
    rows.push_back(row);
  }
  if (finest) {
    t << "| " << c.finest_label << " (finest)";
    size_cells(*finest);
    for (const auto& name : c.metrics)
      t << " " << fmt(finest_results[name].value) << " | " << fmt(finest_results[name].measured) << " | 0 |";
    t << "\n";
  }

  std::vector<MetricResult> gates;
  toml::table orders, gcis;
  const std::string rule = " from one " + c.parameter + " to the next finer; passes when every q_{i+1} <= q_i (1 + " +
                           fmt(c.relative_slack) + ")";
  for (const auto& name : c.metrics) {
    const auto abs_it = c.absolute_slack.find(name);
    const double abs_slack = abs_it == c.absolute_slack.end() ? 0.0 : abs_it->second;
    MetricResult g = convergence_gate(points[name], c.relative_slack, abs_slack);
    g.name = "convergence." + name;
    g.kind = "convergence";
    g.run = "convergence";
    g.why = c.why;
    const std::string floor = abs_slack > 0 ? " + max(0, " + fmt(abs_slack) + " - " + fmt(c.relative_slack) + " |q_i|)" : "";
    if (finest) {
      g.definition = "largest relative growth of q = |m(h) - m(finest)| / |m(finest)| (m: the measured quantity of " + name +
                     ")" + rule + floor;
      g.reference = "run " + finest->name;
    } else {
      g.definition = "largest relative growth of q = " + name + rule + floor;
    }
    gates.push_back(g);
    if (!g.missing.empty()) continue;
    const auto& q = points[name];
    const std::size_t n = q.size();
    // Observed order of the change vs the finest run between the two finest of the study.
    if (finest) {
      const auto p = observed_order(q[n - 2].q, q[n - 1].q, h[n - 2], h[n - 1]);
      if (p) orders.insert(name, *p);
      t << "\nobserved order of " << name << " (" << c.labels[n - 2] << " -> " << c.labels[n - 1]
        << ", change vs the finest): " << (p ? fmt(*p) : "n/a (the change does not shrink)");
    }
    // Roache's GCI of the three finest solutions (reported, not gated).
    std::vector<double> f, hs;
    std::vector<std::string> labels;
    for (std::size_t i = 0; i < n; ++i) f.push_back(per_metric[name][i].measured), hs.push_back(h[i]), labels.push_back(c.labels[i]);
    if (finest) f.push_back(finest_results[name].measured), hs.push_back(literal_value(c.finest)), labels.push_back(c.finest_label);
    const std::size_t m = f.size();
    if (m < 3) continue;
    std::string why;
    const auto gci = grid_convergence_index(f[m - 3], f[m - 2], f[m - 1], hs[m - 3], hs[m - 2], hs[m - 1], 1.25, &why);
    const std::string over = labels[m - 3] + ", " + labels[m - 2] + ", " + labels[m - 1];
    t << "\nGCI of " << name << " (measured quantity, " << over << "; Fs = 1.25, reported): ";
    if (!gci) {
      t << "n/a (" << why << ")";
      continue;
    }
    t << "p = " << fmt(gci->p) << ", GCI_fine = " << fmt(100.0 * gci->gci_fine) << " % (+- "
      << fmt(gci->gci_fine * std::abs(f[m - 1])) << " on " << fmt(f[m - 1])
      << "), asymptotic ratio GCI_coarse / (r^p GCI_fine) = " << fmt(gci->asymptotic_ratio);
    gcis.insert(name, toml::table{{"solutions", over}, {"p", gci->p}, {"gci_fine", gci->gci_fine},
                                  {"gci_fine_absolute", gci->gci_fine * std::abs(f[m - 1])},
                                  {"gci_coarse", gci->gci_coarse}, {"asymptotic_ratio", gci->asymptotic_ratio}});
  }
  t << "\n";
  json.insert("parameter", c.parameter);
  json.insert("relative_slack", c.relative_slack);
  json.insert("rows", rows);
  if (finest) json.insert("finest", run_json(*finest));
  if (!orders.empty()) json.insert("observed_order", orders);
  if (!gcis.empty()) json.insert("gci", gcis);
  md = t.str();
  return gates;
}

}  // namespace

int validate(const ValidateOptions& o) {
  // 1. Read and build everything first: bad input stops here, before any file is written.
  Plan plan;
  std::vector<Run> runs;
  runs.push_back(prepare(o, {}, "base", "base", "base", &plan));
  if (plan.convergence) {
    const auto& c = *plan.convergence;
    const std::string key = c.parameter.substr(c.parameter.rfind('.') + 1);
    // The varied key and its linked keys take the same value, or a linked key its own (linked_values).
    auto overrides = [&c](const std::string& value, std::optional<std::size_t> step = std::nullopt) {
      std::vector<std::string> out{c.parameter + "=" + value};
      for (const auto& k : c.linked) {
        const auto it = c.linked_values.find(k);
        out.push_back(k + "=" + (step && it != c.linked_values.end() ? it->second[*step] : value));
      }
      return out;
    };
    for (std::size_t i = 0; i < c.values.size(); ++i)
      runs.push_back(prepare(o, overrides(c.values[i], i), "convergence/" + c.labels[i], "convergence",
                             key + " = " + c.labels[i], nullptr));
    if (!c.finest.empty())
      runs.push_back(prepare(o, overrides(c.finest, c.values.size()), "convergence/finest " + c.finest_label,
                             "convergence_reference", key + " = " + c.finest_label + " (finest)", nullptr));
  }
  for (const auto& v : plan.variants) runs.push_back(prepare(o, v.overrides, v.name, v.name, v.name, nullptr));
  find_twins(runs);
  check_probe_names(plan, runs.front(), o.case_file);
  References refs(plan, o);
  refs.set_runs(&runs);
  refs.check(used_references(plan, false, true));
  const bool from = !o.from_dir.empty();
  if (from) load_all(runs, o.from_dir, o.any_revision);
  if (o.check_only && !o.plan_json.empty()) {
    toml::array list;
    for (const auto& r : runs) {
      const auto size = r.sim->size();
      if (!r.twin.empty()) {  // not run: its results are the twin's
        list.push_back(toml::table{{"name", r.name}, {"twin", r.twin}});
        continue;
      }
      list.push_back(toml::table{{"name", r.name},
                                 {"fluid_particles", size.fluid_particles},
                                 {"boundary_particles", size.boundary_particles},
                                 {"structure_dofs", size.structure_dofs},
                                 {"end_time_s", r.sim->end_time()},
                                 {"dt_ceiling_s", r.sim->dt_ceiling()},
                                 {"dt_fixed", r.sim->fixed_dt()},
                                 {"particle_spacing_m", size.particle_spacing}});
    }
    write_text(o.plan_json, to_json(toml::table{{"case", o.case_file.parent_path().filename().string()},
                                                {"tier", o.tier}, {"runs", list}}));
  }
  if (o.check_only) {
    std::string twins;
    for (const auto& r : runs)
      if (!r.twin.empty()) twins += (twins.empty() ? "" : ", ") + r.name + " = " + r.twin;
    std::cout << o.case_file.string() << " (tier " << o.tier << "): " << runs.size()
              << " run(s) built and every reference they need read: inputs OK"
              << (twins.empty() ? "" : " (run once, taken twice: " + twins + ")") << "\n";
    return 0;
  }

  const bool child = !o.only_run.empty();  // one run of a --jobs validate
  if (child && std::none_of(runs.begin(), runs.end(), [&](const Run& r) { return r.name == o.only_run; }))
    throw InputError(o.case_file.string(), "--only-run", "no run named '" + o.only_run + "' in this validate");
  if (!from) {
    std::vector<std::pair<Run*, fs::path>> folders;
    for (auto& r : runs)
      if (r.twin.empty() && (!child || r.name == o.only_run)) folders.emplace_back(&r, o.out_dir / r.name);
    check_run_folders(o, folders);
  }
  if (!child)
    std::cerr << "resolved parameters of the base run (SI; also in <out>/base/parameters.toml):\n"
              << runs.front().file->resolved_toml();

  // 2. Run (or, with --from, take the runs loaded above): here one after another, or with --jobs
  // several at a time, each in its own process.
  io::prepare_output_directory(o.out_dir);
  const auto start = std::chrono::steady_clock::now();
  if (!from && !child && o.jobs > 1) {
    std::vector<ProcessRun> list;
    for (auto& r : runs) {
      if (r.twin.empty()) list.push_back({&r, r.name});
      else announce_twin(r);
    }
    run_as_processes(list, o, {"validate", o.case_file.string()});
  } else {
    for (auto& r : runs) {
      if (from || (child && r.name != o.only_run)) continue;
      if (!r.twin.empty()) {
        announce_twin(r);
        continue;
      }
      std::cerr << "== run " << r.name << ": ";
      for (const auto& s : r.sim->active_stages()) std::cerr << s << "; ";
      std::cerr << "\n";
      execute(r, o, o.out_dir / r.name);
      if (child) return r.failed ? 1 : 0;
    }
  }
  double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (from) {  // the cost of the runs re-evaluated, where known (a twin was not run)
    wall = 0.0;
    for (const auto& r : runs)
      if (r.twin.empty()) wall += r.summary_known ? r.result.wall_time_s : std::nan("");
  }
  take_twins(runs);

  // 3. Metrics and gates.
  std::vector<MetricResult> results;
  for (const auto& m : plan.metrics)
    for (const auto& r : runs)
      if (r.name == m.run) results.push_back(evaluate_run(m, r, refs, runs));
  toml::table convergence_json;
  std::string convergence_table;
  if (plan.convergence) {
    const auto gates = convergence_study(*plan.convergence, runs, plan, refs, convergence_json, convergence_table);
    results.insert(results.end(), gates.begin(), gates.end());
  }

  // The model's uncertainty: every gated base metric on the runs of the other readings.
  std::vector<std::string> readings;
  for (const auto& v : plan.variants)
    if (v.model_uncertainty) readings.push_back(v.name);
  std::map<std::string, std::map<std::string, MetricResult>> spread;  // metric -> variant -> result
  for (const auto& m : plan.metrics) {
    if (m.run != "base" || (!m.limit && !m.range)) continue;
    for (const auto& name : readings)
      for (const auto& r : runs)
        if (r.name == name) spread[m.name][name] = evaluate_run(m, r, refs, runs);
  }

  bool all_pass = !results.empty();
  for (const auto& m : results) all_pass = all_pass && m.pass;
  for (const auto& r : runs) all_pass = all_pass && !r.failed;

  // 4. metrics.json
  toml::table metrics;
  for (const auto& m : results) {
    auto t = metric_json(m);
    if (spread.count(m.name) && m.run == "base") {
      toml::table v;
      for (const auto& [name, e] : spread.at(m.name)) v.insert(name, metric_json(e));
      t.insert("model_uncertainty", v);
    }
    metrics.insert(m.name, t);
  }
  toml::table runs_json;
  for (const auto& r : runs) runs_json.insert(r.name, run_json(r));
  const Run& base = runs.front();
  toml::table doc;
  doc.insert("case", o.case_file.parent_path().filename().string());
  doc.insert("tier", o.tier);
  if (from) doc.insert("from", o.from_dir.string());
  doc.insert("parameters", base.file->resolved());
  doc.insert("revision", scene::code_revision());
  if (std::isfinite(wall)) doc.insert("wall_time_s", wall);
  else doc.insert("wall_time_s", "n/a");
  doc.insert("steps", base.result.steps);
  doc.insert("metrics", metrics);
  doc.insert("runs", runs_json);
  if (!convergence_json.empty()) doc.insert("convergence", convergence_json);
  doc.insert("pass", all_pass);
  write_text(o.out_dir / "metrics.json", to_json(doc));

  // 5. Plots.
  toml::array figures;
  for (const auto& f : plan.figures) figures.push_back(figure_json(f, runs, plan, refs, o.out_dir));
  toml::array snapshots;
  for (const auto& sn : plan.snapshots) {
    toml::table t{{"name", sn.name}, {"title", sn.title}, {"stress", sn.stress},
                  {"results", snapshot_results(from ? o.from_dir : o.out_dir, sn.run, from).string()},
                  {"out", fs::absolute(o.out_dir / (sn.name + ".png")).string()},
                  {"times", to_array(sn.times)}};
    if (!sn.xlim.empty()) t.insert("xlim", to_array(sn.xlim));
    if (!sn.ylim.empty()) t.insert("ylim", to_array(sn.ylim));
    snapshots.push_back(t);
  }
  write_text(o.out_dir / "plot_data.json", to_json(toml::table{{"case", doc["case"].value_or(std::string())},
                                                               {"figures", figures}, {"snapshots", snapshots}}));
  run_plots(o, o.out_dir / "plot_data.json");

  // 6. Summary.
  std::ostringstream table;
  table << "# " << o.case_file.parent_path().filename().string() << " (tier " << o.tier << ")\n";
  if (from) table << "\nre-evaluated from " << o.from_dir.string() << " (no run)\n";
  print_table(results, table);
  if (!readings.empty()) {
    table << "\n### Model uncertainty: the gated metrics under the other readings (reported, not gated)\n\n| metric | base |";
    for (const auto& n : readings) table << " " << n << " |";
    table << " spread (max - min) |\n|---|---|";
    for (std::size_t k = 0; k <= readings.size(); ++k) table << "---|";
    table << "\n";
    for (const auto& m : results) {
      if (!spread.count(m.name) || m.run != "base") continue;
      double lo = m.value, hi = m.value;
      table << "| " << m.name << " | " << fmt(m.value) << " " << signed_error_text(m) << " |";
      for (const auto& n : readings) {
        const auto& e = spread.at(m.name).at(n);
        table << " " << fmt(e.value) << " " << signed_error_text(e) << (e.missing.empty() || e.missing.rfind("run failed", 0) == 0 ? "" : " (" + e.missing + ")") << " |";
        lo = std::min(lo, e.value), hi = std::max(hi, e.value);
      }
      table << " " << fmt(hi - lo) << " |\n";
    }
  }
  table << convergence_table;
  table << "\n| run | steps | nodes | particles | wall time [s] |\n|---|---|---|---|---|\n";
  for (const auto& r : runs) {
    std::string note = r.failed ? " (stopped: " + r.failure + ")" : "";
    if (!r.unavailable.empty()) note = " (" + r.unavailable + ")";
    table << "| " << r.name << " | " << count_text(r.result.steps, r) << " | " << count_text(r.result.size.structure_nodes, r) << " | "
          << count_text(r.result.size.fluid_particles, r) << " | " << fmt(r.result.wall_time_s) << note << " |\n";
  }
  if (plan.parameter_table) table << parameter_table(*plan.parameter_table, runs, o.out_dir);
  write_text(o.out_dir / "metrics.md", table.str());
  std::cout << table.str() << "\n";
  for (const auto& f : plan.figures) std::cout << "plot: " << (o.out_dir / (f.name + ".png")).string() << "\n";
  std::cout << "metrics: " << (o.out_dir / "metrics.json").string() << "\n"
            << "validation " << (all_pass ? "PASSED" : "FAILED") << "\n";
  return all_pass ? 0 : 1;
}

int sweep(const SweepOptions& so) {
  const auto& o = so.base;
  // The full product of the varied values.
  std::vector<std::vector<std::string>> combos{{}};
  for (const auto& [key, values] : so.vary) {
    std::vector<std::vector<std::string>> next;
    for (const auto& c : combos)
      for (const auto& v : values) {
        auto n = c;
        n.push_back(key + "=" + v);
        next.push_back(n);
      }
    combos = next;
  }
  const auto folder_of = [](std::size_t k) { return "variant_" + std::to_string(k); };
  // --only-run variant_K (what --jobs starts): build and run that variant only, into its folder.
  const bool child = !o.only_run.empty();
  std::size_t only = 0;
  if (child) {
    while (only < combos.size() && folder_of(only) != o.only_run) ++only;
    if (only == combos.size())
      throw InputError(o.case_file.string(), "--only-run", "no variant '" + o.only_run + "' in this sweep");
  }
  Plan plan;
  std::vector<Run> runs;
  for (std::size_t k = 0; k < combos.size(); ++k) {
    const auto& c = combos[k];
    std::string label;
    for (const auto& kv : c) {  // "a.b.key=value" -> "key=value" (a value may contain dots: "6.25 mm")
      const auto eq = kv.find('=');
      label += (label.empty() ? "" : ", ") + kv.substr(kv.rfind('.', eq) + 1);
    }
    if (!child || k == only) runs.push_back(prepare(o, c, label, "sweep", label, &plan));
  }
  References refs(plan, o);
  refs.check(used_references(plan, true, false));
  {
    std::vector<std::pair<Run*, fs::path>> folders;
    for (std::size_t k = 0; k < runs.size(); ++k) folders.emplace_back(&runs[k], o.out_dir / folder_of(child ? only : k));
    check_run_folders(o, folders);
  }
  io::prepare_output_directory(o.out_dir);
  if (child) {
    execute(runs.front(), o, o.out_dir / o.only_run);
    return runs.front().failed ? 1 : 0;
  }
  const bool in_processes = o.jobs > 1;  // then every variant is run first, each in its own process
  if (in_processes) {
    std::vector<ProcessRun> list;
    for (std::size_t k = 0; k < runs.size(); ++k) list.push_back({&runs[k], folder_of(k)});
    std::vector<std::string> command{"sweep", o.case_file.string()};
    for (const auto& [key, values] : so.vary) {
      std::string v = key + "=";
      for (std::size_t i = 0; i < values.size(); ++i) v += (i ? "," : "") + values[i];
      command.insert(command.end(), {"--vary", v});
    }
    run_as_processes(list, o, command);
  }
  std::vector<const MetricSpec*> metrics;
  for (const auto& m : plan.metrics)
    if (m.run == "base") metrics.push_back(&m);

  std::ofstream csv(o.out_dir / "sweep.csv");
  csv << "variant";
  for (const auto& [key, values] : so.vary) csv << "," << key;
  csv << ",structure_nodes,structure_dofs,fluid_particles,steps,wall_time_s,peak_memory_mib,failed";
  for (const auto* m : metrics) csv << "," << m->name << (is_relative_error(m->kind) ? "," + m->name + ".signed_error" : "");
  csv << "\n";
  std::ostringstream md;
  md << "| variant | nodes | particles | steps | wall time [s] |";
  std::size_t columns = 5;
  for (const auto* m : metrics) {
    md << " " << m->name << " |" << (is_relative_error(m->kind) ? " signed error |" : "");
    columns += is_relative_error(m->kind) ? 2 : 1;
  }
  md << "\n|";
  for (std::size_t i = 0; i < columns; ++i) md << "---|";
  md << "\n";

  toml::array points, envelope_points;
  std::ostringstream env_md, env_csv;
  if (so.stability) {
    env_md << "| variant | class | why | steps | fluid solves per step | wall time [s] |\n|---|---|---|---|---|---|\n";
    env_csv << "variant";
    for (const auto& [key, values] : so.vary) env_csv << "," << key;
    env_csv << ",class,why,steps,fluid_solves_per_step,wall_time_s\n";
  }
  int failures = 0;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    auto& r = runs[k];
    if (!in_processes) {
      std::cerr << "== sweep " << (k + 1) << "/" << runs.size() << ": " << r.label << "\n";
      execute(r, o, o.out_dir / folder_of(k));
    }
    failures += r.failed;
    csv << "\"" << r.label << "\"";
    for (const auto& kv : combos[k]) csv << ",\"" << kv.substr(kv.find('=') + 1) << "\"";
    csv << "," << r.result.size.structure_nodes << "," << r.result.size.structure_dofs << ","
        << r.result.size.fluid_particles << "," << r.result.steps << "," << r.result.wall_time_s << ","
        << r.result.peak_memory_mib << "," << (r.failed ? 1 : 0);
    md << "| " << r.label << " | " << r.result.size.structure_nodes << " | " << r.result.size.fluid_particles << " | "
       << r.result.steps << " | " << fmt(r.result.wall_time_s) << " |";
    toml::table pt{{"label", r.label}, {"wall_time_s", r.result.wall_time_s}};
    // of a finished run (--stability): accuracy gates failing, stability criteria failing, and the
    // accuracy gates whose window lies beyond the run's end (not measured: they do not make it wrong)
    std::string failing_gates, failing_criteria, not_measured;
    for (const auto* m : metrics) {
      const auto e = evaluate_one(*m, r, refs);
      if ((m->limit || m->range) && !e.pass) {
        auto& list = m->stability ? failing_criteria : e.window_not_reached ? not_measured : failing_gates;
        list += (list.empty() ? "" : ", ") + m->name + (e.window_not_reached ? "" : " = " + fmt(e.value));
      }
      csv << "," << std::setprecision(10) << e.value;
      md << " " << fmt(e.value) << " |";
      if (is_relative_error(m->kind)) {
        csv << "," << signed_error(e).value_or(std::nan(""));
        md << " " << signed_error_text(e) << " |";
      }
      if (std::isfinite(e.value)) pt.insert(m->name, e.value);
    }
    csv << "\n";
    md << "\n";
    points.push_back(pt);
    csv.flush();
    if (so.stability) {
      // unstable: it stopped on a numerical failure, or finished failing a stability criterion
      // (energy created at the interface); wrong: it finished and an accuracy gate fails.
      const bool unstable = r.failed || !failing_criteria.empty();
      const std::string cls = unstable ? "unstable" : failing_gates.empty() ? "stable" : "wrong";
      std::string why = r.failed ? r.result.failure : unstable ? failing_criteria : failing_gates;
      if (!unstable && !not_measured.empty()) {
        if (!why.empty()) why += "; ";
        why += "not measured (the run ends before their window): " + not_measured;
      }
      if (why.size() > 400) why = why.substr(0, 400) + " ...";
      const double solves = r.result.steps > 0 ? static_cast<double>(r.result.fluid_solves) / r.result.steps : std::nan("");
      std::string cell = why;  // a Markdown cell: no pipes, no newlines
      for (char& ch : cell)
        if (ch == '|' || ch == '\n') ch = ' ';
      env_md << "| " << r.label << " | " << cls << " | " << cell << " | " << r.result.steps << " | " << fmt(solves)
             << " | " << fmt(r.result.wall_time_s) << " |\n";
      std::string quoted = why;
      for (char& ch : quoted)
        if (ch == '"' || ch == '\n') ch = '\'';
      env_csv << "\"" << r.label << "\"";
      toml::array values;
      for (const auto& kv : combos[k]) {
        env_csv << ",\"" << kv.substr(kv.find('=') + 1) << "\"";
        values.push_back(kv.substr(kv.find('=') + 1));
      }
      env_csv << "," << cls << ",\"" << quoted << "\"," << r.result.steps << "," << solves << "," << r.result.wall_time_s << "\n";
      envelope_points.push_back(toml::table{{"label", r.label}, {"values", values}, {"class", cls},
                                            {"solves_per_step", std::isfinite(solves) ? solves : 0.0}});
      std::cerr << "== sweep " << (k + 1) << "/" << runs.size() << ": " << r.label << ": " << cls
                << (why.empty() ? "" : " (" + why.substr(0, 200) + ")") << "\n";
    }
  }
  write_text(o.out_dir / "sweep.md", md.str());
  toml::array names;
  for (const auto* m : metrics) names.push_back(m->name);
  toml::table plot{{"case", o.case_file.parent_path().filename().string()},
                   {"sweep", toml::table{{"points", points}, {"metrics", names},
                                         {"file", (o.out_dir / "sweep_cost.png").string()}}}};
  if (so.stability) {
    write_text(o.out_dir / "envelope.md", env_md.str());
    write_text(o.out_dir / "envelope.csv", env_csv.str());
    toml::array keys;
    for (const auto& [key, values] : so.vary) keys.push_back(key);
    plot.insert("envelope", toml::table{{"keys", keys}, {"points", envelope_points},
                                        {"file", (o.out_dir / "envelope.png").string()}});
  }
  write_text(o.out_dir / "plot_data.json", to_json(plot));
  run_plots(o, o.out_dir / "plot_data.json");
  std::cout << md.str() << "\nsweep table: " << (o.out_dir / "sweep.csv").string() << ", "
            << (o.out_dir / "sweep.md").string() << "\nplot: " << (o.out_dir / "sweep_cost.png").string() << "\n";
  if (so.stability)
    std::cout << "\nstability envelope:\n" << env_md.str() << "\n" << (o.out_dir / "envelope.md").string() << ", "
              << (o.out_dir / "envelope.csv").string() << ", " << (o.out_dir / "envelope.png").string() << "\n";
  return failures && !so.stability ? 1 : 0;
}

}  // namespace mpsfem::validation
