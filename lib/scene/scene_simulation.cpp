#include "scene/scene_simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <iterator>
#include <limits>
#include <set>
#include <sstream>
#include <stdexcept>

#include "core/error.hpp"
#include "core/interrupt.hpp"
#include "core/peak_memory.hpp"
#include "core/progress.hpp"
#include "io/checkpoint_file.hpp"
#include "io/killed_file_recovery.hpp"
#include "io/results_file.hpp"

namespace mpsfem::scene {

namespace {
std::string coupling_scheme_text(const coupling::SubiterationOptions& o) {
  std::ostringstream os;
  switch (o.scheme) {
    case coupling::CouplingScheme::staggered: return "serial staggered";
    case coupling::CouplingScheme::aitken: os << "sub-iterated, Aitken (omega0 = " << o.omega0; break;
    case coupling::CouplingScheme::iqn_ils:
      os << "sub-iterated, IQN-ILS (reuse " << o.reuse_steps << " steps, filter " << o.filter_tolerance
         << ", omega0 = " << o.omega0;
      break;
  }
  os << ", " << o.describe_convergence();
  os << ", at most " << o.max_subiterations << " sub-iterations";
  if (o.accept_residual > 0) os << ", then accepted if |r|/|d - d_n| <= " << o.accept_residual;
  if (o.step_halvings > 0) os << ", a failed step retried as halves up to " << o.step_halvings << " times";
  os << ", trial velocity "
     << (o.trial_velocity == coupling::SubiterationOptions::TrialVelocity::mean ? "(x~ - x_n)/dt" : "Newmark") << ")";
  return os.str();
}
// The resolved parameters as lines, without the ones that do not change the solution: the
// checkpoint interval, and [validation] (read by the runner after the run: a gate, a figure or a
// reference added or reworded while a long run is under checkpoints must not strand it).
// A value written over several lines (an array) continues on indented lines and its closing "]":
// they belong to the key above them.
std::vector<std::string> physics_lines(const std::string& toml) {
  std::vector<std::string> out;
  std::istringstream in(toml);
  bool skipping = false;
  for (std::string line; std::getline(in, line);) {
    const bool continuation = !line.empty() && (line[0] == ' ' || line[0] == '\t' || line[0] == ']');
    if (!continuation)
      skipping = line.rfind(checkpoint_interval_key, 0) == 0 || line.rfind("validation.", 0) == 0;
    if (!skipping) out.push_back(line);
  }
  return out;
}

// A checkpoint continues only the run that wrote it: same case, tier, parameters and (unless the
// user says otherwise) code. Checked before anything is loaded or written.
void check_identity(const io::CheckpointReader& ck, const RunOptions& o) {
  const std::string f = ck.file();
  if (const auto c = ck.attribute("case"); c != o.case_name)
    throw InputError(f, "case", "written by case '" + c + "', not by '" + o.case_name + "'");
  if (const auto t = ck.attribute("tier"); t != o.tier)
    throw InputError(f, "tier", "written at tier '" + t + "', this run is tier '" + o.tier + "'");
  const auto then = physics_lines(ck.attribute("parameters_toml")), now = physics_lines(o.parameters_toml);
  const bool other_revision = ck.attribute("revision") != code_revision();
  // A key that the checkpoint's revision did not know: every line of the checkpoint is still here,
  // and some are new. Taken with --any-revision, and said: a new key's default keeps the code's
  // earlier behaviour (how keys are added here), and mixing two revisions is what the user asked.
  std::vector<std::string> added;
  if (then != now && o.any_revision && other_revision) {
    const std::set<std::string> had(then.begin(), then.end()), has(now.begin(), now.end());
    if (std::includes(has.begin(), has.end(), had.begin(), had.end()))
      std::set_difference(has.begin(), has.end(), had.begin(), had.end(), std::back_inserter(added));
  }
  if (!added.empty()) {
    std::cerr << "warning: " << f << ": written by revision " << ck.attribute("revision") << ", which did not have "
              << added.size() << " of this revision's parameters; the run continues with them as resolved now:";
    for (const auto& line : added) std::cerr << "\n  " << line;
    std::cerr << "\n";
  } else if (then != now) {
    std::ostringstream os;
    os << "written with other resolved parameters than the case gives now (same case file, --tier and --set?):";
    int shown = 0;
    for (std::size_t k = 0; k < std::max(then.size(), now.size()) && shown < 3; ++k) {
      const std::string a = k < then.size() ? then[k] : "(end)", b = k < now.size() ? now[k] : "(end)";
      if (a != b) os << (shown++ ? ";" : "") << " '" << a << "' there, '" << b << "' now";
    }
    throw InputError(f, "parameters_toml", os.str());
  }
  if (const auto r = ck.attribute("revision"); r != code_revision() && !o.any_revision)
    throw InputError(f, "revision", "written by code revision " + r + ", this binary is " + code_revision() +
                                        ": rebuild that revision, or continue anyway with --any-revision (the run "
                                        "then mixes two versions of the code)");
}

}  // namespace

void check_checkpoint(const std::filesystem::path& checkpoint, const RunOptions& o) {
  check_identity(io::CheckpointReader(checkpoint), o);
}

template <int dim>
SceneSimulation<dim>::SceneSimulation(TimeControl time, std::unique_ptr<mps::Fluid<dim>> fluid,
                                      std::vector<StructureComponent<dim>> structures,
                                      std::vector<CouplingComponent<dim>> couplings, std::vector<Probe> probes,
                                      std::vector<SceneCheck> checks,
                                      std::shared_ptr<const RotatingFrame<dim>> frame)
    : time_(time), fluid_(std::move(fluid)), structures_(std::move(structures)), couplings_(std::move(couplings)),
      probes_(std::move(probes)), checks_(std::move(checks)), frame_(std::move(frame)) {
  coupling_of_.assign(structures_.size(), -1);
  structure_window_dt_.assign(structures_.size(), 0.0);
  for (std::size_t c = 0; c < couplings_.size(); ++c) coupling_of_[couplings_[c].structure] = static_cast<int>(c);
  for (const auto& c : couplings_) {
    if (c.subiteration.scheme == coupling::CouplingScheme::staggered) continue;
    if (couplings_.size() != 1 || structures_.size() != 1)
      throw std::invalid_argument("coupling '" + c.name + "': sub-iterations need one structure and one coupling");
    accelerator_ = coupling::make_accelerator(c.subiteration);
  }
  // Only the stages this scene has get a row in the time breakdown.
  if (!couplings_.empty()) {
    stage_interface_motion_ = timer_.stage("interface motion (FE -> particles)");
    stage_interface_loads_ = timer_.stage("interface loads (pressures -> nodal forces)");
  }
  if (!structures_.empty()) stage_structure_ = timer_.stage("structure (Newmark + Newton)");
  if (accelerator_) stage_subiteration_ = timer_.stage("sub-iterations: state save/restore, accelerator");
  if (!checks_.empty()) stage_checks_ = timer_.stage("invariant checks");
  stage_probes_ = timer_.stage("probes");
  stage_output_ = timer_.stage("output");
}

template <int dim>
void SceneSimulation<dim>::advance(double dt) {
  if (accelerator_) return advance_subiterated(dt, couplings_.front().subiteration.step_halvings);
  // 1. The interface particles take the structures' state at step n (position and velocity).
  if (!couplings_.empty()) {
    auto scope = timer_.scope(stage_interface_motion_);
    for (auto& c : couplings_) c.interface->move_particles(*structures_[c.structure].model, *fluid_);
  }
  // 2. The fluid steps (its own stages are timed inside).
  if (fluid_) ppe_iterations_ += fluid_->step(dt).ppe_iterations, ++fluid_solves_;
  // 3. The wall particles' pressures become nodal loads, averaged over each structure's window.
  if (!couplings_.empty()) {
    auto scope = timer_.scope(stage_interface_loads_);
    for (auto& c : couplings_) c.audit = c.interface->collect_loads(*structures_[c.structure].model, *fluid_, c.moment_centre);
  }
  // 4. Each structure steps under those loads: every fluid step, or every k steps with k dt.
  if (!structures_.empty()) {
    auto scope = timer_.scope(stage_structure_);
    for (std::size_t k = 0; k < structures_.size(); ++k) {
      structure_window_dt_[k] += dt;
      auto& model = *structures_[k].model;
      const int c = coupling_of_[k];
      if (c >= 0) {
        if (!couplings_[c].interface->loads_ready()) continue;
        load_before_ = model.applied_nodal_forces();
        couplings_[c].interface->apply_loads(model);
        u_before_ = model.displacements();  // where the fluid's steps of this window saw the interface
      }
      apply_frame_load(k, model.time() + structure_window_dt_[k]);
      newton_iterations_ += model.step(structure_window_dt_[k]).newton_iterations;
      structure_window_dt_[k] = 0.0;
      if (c >= 0)
        couplings_[c].account_interface_energy(load_before_, model.applied_nodal_forces(), u_before_, model.displacements(), u_before_);
    }
  }
}

template <int dim>
void SceneSimulation<dim>::advance_subiterated(double dt, int halvings) {
  auto& c = couplings_.front();
  try {
    subiterated_step(dt);
  } catch (const NumericalError& e) {
    if (halvings == 0) throw;
    restore_step_start();  // saved by subiterated_step; then the step as two halves
    accelerator_->abandon_step();
    ++c.halved_steps;
    // What failed, for the first few halvings and then every 100th (a rising count is a failure
    // of the scheme, not normal: the reason belongs in the log).
    if (c.halved_steps <= 5 || c.halved_steps % 100 == 0)
      std::cerr << "\nhalved step #" << c.halved_steps << " (dt = " << dt << " s): " << e.what() << "\n";
    const bool top = halvings == c.subiteration.step_halvings;
    try {
      advance_subiterated(0.5 * dt, halvings - 1);
      advance_subiterated(0.5 * dt, halvings - 1);
    } catch (const NumericalError& inner) {
      if (!top) throw;
      throw NumericalError(std::string(inner.what()) + " [in a step halved from dt = " + std::to_string(dt) +
                           " s, up to " + std::to_string(c.subiteration.step_halvings) + " times; at dt it had failed: " +
                           e.what() + "]");
    }
  }
}

template <int dim>
void SceneSimulation<dim>::restore_step_start() {
  auto scope = timer_.scope(stage_subiteration_);
  fluid_->restore_state(fluid_state_n_);
  structures_[couplings_.front().structure].model->restore_state(structure_state_n_);
}

template <int dim>
void SceneSimulation<dim>::subiterated_step(double dt) {
  auto& c = couplings_.front();
  auto& s = *structures_[c.structure].model;
  const auto& o = c.subiteration;
  auto& fluid_n = fluid_state_n_;  // kept between steps: their buffers are reused
  auto& structure_n = structure_state_n_;
  Eigen::VectorXd trial, trial_velocity, last_output;
  {
    auto scope = timer_.scope(stage_subiteration_);
    fluid_->save_state(fluid_n);
    s.save_state(structure_n);
    // Predictor: linear extrapolation of the displacement (not the FE's constant-acceleration
    // predictor, which carries any step-to-step oscillation of a_n into the trial).
    trial = s.displacements() + dt * s.velocities();
    accelerator_->start_step();
    apply_frame_load(c.structure, s.time() + dt);  // from the state at n: the same in every sub-iteration
  }
  std::vector<double> history;  // |r| / |d - d_n| per sub-iteration
  // The step is taken after k sub-iterations: their count and residual, and the interface's energy
  // account (the fluid saw the last trial).
  const auto take = [&](int k, double residual) {
    c.subiterations = k;
    c.subiteration_residual = residual;
    c.account_interface_energy(structure_n.nodal_external, s.applied_nodal_forces(), structure_n.u, s.displacements(), trial);
  };
  for (int k = 1;; ++k) {
    if (k > 1) restore_step_start();
    try {
      // 1. The interface particles take the trial state at n+1, with the velocity that carries them
      //    there over the step (default) or the Newmark end-of-step velocity.
      {
        auto scope = timer_.scope(stage_interface_motion_);
        trial_velocity = o.trial_velocity == coupling::SubiterationOptions::TrialVelocity::mean
                             ? Eigen::VectorXd((trial - structure_n.u) / dt)
                             : s.newmark_velocity(trial, dt);
        c.interface->move_particles_to(s, trial, trial_velocity, *fluid_);
      }
      // 2. The fluid steps. 3. Its loads (traction directions of the structure at n, as in CSS).
      ppe_iterations_ += fluid_->step(dt).ppe_iterations, ++fluid_solves_;
      {
        auto scope = timer_.scope(stage_interface_loads_);
        c.audit = c.interface->collect_loads(s, *fluid_, c.moment_centre);
        c.interface->apply_loads(s);
      }
      // 4. The structure steps under them; its displacement is the fixed-point map's output.
      {
        auto scope = timer_.scope(stage_structure_);
        newton_iterations_ += (k == 1 ? s.step(dt) : s.step(dt, last_output)).newton_iterations;
      }
    } catch (const NumericalError& e) {
      std::ostringstream os;
      os << e.what() << " [coupling '" << c.name << "': sub-iteration " << k << " of step " << fluid_n.step + 1
         << "; |r|/|d - d_n| before it:";
      for (double h : history) os << " " << h;
      if (dynamic_cast<const fem::InvertedElement*>(&e)) {
        // where the load that folded it sat: the largest external nodal force of the step
        const Eigen::VectorXd f = s.external_force();
        int worst = 0;
        double fmax = 0;
        for (int n = 0; n < s.num_nodes(); ++n)
          if (const double a = f.template segment<dim>(dim * n).norm(); a > fmax) fmax = a, worst = n;
        os << "; largest nodal load " << fmax << (dim == 2 ? " N/m" : " N") << " at node " << worst << " (X = "
           << s.reference_position(worst).transpose() << " m), total " << c.audit.nodal_total.transpose();
      }
      os << "]";
      throw NumericalError(os.str());
    }
    // A dry interface (every interface particle's pressure exactly zero, e.g. a plate before the
    // water reaches it) loads the structure with zero whatever the trial, so the structure's step
    // is the fixed point: converged in one sub-iteration (the relative test below would spend 3 on
    // the increment of a free vibration). The interface particles sit at the trial, within one
    // step's motion of the structure, with no fluid near them; the next step moves them.
    if (k == 1 && c.audit.pressure_magnitude == 0.0 && c.audit.nodal_total.norm() == 0.0) return take(1, 0.0);
    // |r| relative to the step's displacement increment, not to |d|: on the gate |d| grows to
    // ~300 increments, and |r| <= 1e-3 |d| was met by the predictor alone (1 sub-iteration from
    // t = 0.03 s on) while the interface force alternated between 0 and 200 N/m (README).
    const Eigen::VectorXd& d = s.displacements();
    const double increment = (d - structure_n.u).norm();
    const double residual = (d - trial).norm() / std::max(increment, std::numeric_limits<double>::min());
    history.push_back(residual);
    const double rms = (d - trial).norm() / std::sqrt(static_cast<double>(s.num_nodes()));
    if (o.converged(residual, rms, dt)) return take(k, residual);
    if (k < o.max_subiterations) {
      auto scope = timer_.scope(stage_subiteration_);
      last_output = d;  // the next sub-iteration's Newton starts here
      trial = accelerator_->next(trial, d);
      continue;
    }
    // Not converged in max_subiterations: accepted within accept_residual (counted, and the first
    // few and then every 100th said in the log, as halved steps are), else the step fails.
    const bool accepted = residual <= o.accept_residual;
    std::ostringstream os;
    os << "coupling '" << c.name << "' (" << coupling::to_string(o.scheme) << "): step " << fluid_n.step + 1
       << " (t = " << fluid_n.time << " s -> " << fluid_n.time + dt << " s) did not converge in " << k
       << " sub-iterations to " << o.describe_convergence();
    if (o.accept_residual > 0) os << (accepted ? "; accepted within" : " (nor to") << " the accept_residual " << o.accept_residual << (accepted ? "" : ")");
    os << "; |r|/|d - d_n| per sub-iteration:";
    for (double h : history) os << " " << h;
    os << "; last |d - d_n| = " << increment << " m, RMS |r| per node " << rms << " m";
    if (!accepted) throw NumericalError(os.str());
    ++c.unconverged_steps;
    if (c.unconverged_steps <= 5 || c.unconverged_steps % 100 == 0)
      std::cerr << "\naccepted-unconverged step #" << c.unconverged_steps << ": " << os.str() << "\n";
    return take(k, residual);
  }
}

template <int dim>
void SceneSimulation<dim>::check_invariants(long step, double t) {
  // the staggered scheme's added-mass alarm (coupling/alternation_monitor.hpp), then the scene's checks
  for (auto& c : couplings_)
    if (auto what = c.alternation.add(c.audit.nodal_total, c.audit.pressure_magnitude, c.interface_energy_error, c.interface_work))
      throw NumericalError("coupling '" + c.name + "' at step " + std::to_string(step) + " (t = " + std::to_string(t) +
                           " s): " + *what);
  if (checks_.empty()) return;
  auto scope = timer_.scope(stage_checks_);
  for (const auto& c : checks_) {
    if (auto what = c.violation()) {
      std::ostringstream os;
      os << "check '" << c.name << "' at step " << step << " (t = " << t << " s): " << *what;
      throw NumericalError(os.str());
    }
  }
}

template <int dim>
void SceneSimulation<dim>::apply_frame_load(std::size_t k, double t_next) {
  if (!frame_) return;
  const RollState r = frame_->roll(t_next);
  const bool weight = structures_[k].self_weight;
  structures_[k].model->set_body_acceleration(
      [this, &r, weight](const Vec<dim>& x, const Vec<dim>& v) { return frame_->body_acceleration(r, x, v, weight); });
}

template <int dim>
double SceneSimulation<dim>::next_dt(double t) const {
  const double dt = time_.dt > 0 ? time_.dt : std::min(time_.dt_max, fluid_->stable_dt());
  // Land on the end time exactly, without a sliver of a last step, and without a jump in dt: the
  // last steps share what is left equally. This MPS step is sensitive to a change of dt, not only
  // to its size: the PPE's source has the velocity divergence the last correction left, over the
  // new dt, and the density error over dt^2. Measured on still water (dp = 10 mm, 1 ms steps): a
  // 1e-7 s last step gave p = 0 everywhere and 9 m/s, and splitting the remaining 1.0001 ms into
  // two halves put the bottom pressure 70 % low (SceneSimulation.EndsWithoutASliver). Within the
  // last lookahead steps, dt = remaining / n with n = ceil(remaining / (slack dt)): one change of
  // at most 1 / lookahead (1 %) when it starts, equal steps after it. The slack lets that step
  // exceed the Courant-limited dt by 2 % (Courant 0.2 -> 0.204), so that a stable dt shrinking a
  // little between steps keeps n, instead of jumping dt by 1 / n in the last few steps. A fixed dt
  // (time.dt) is never exceeded: its run keeps its steps when the end is a multiple of it.
  constexpr double lookahead = 100;
  const double slack = time_.dt > 0 ? 1.0 : 1.02;
  const double remaining = time_.end - t;
  if (remaining >= lookahead * dt) return dt;
  return remaining / std::max(1.0, std::ceil(remaining / (slack * dt) - 1e-9));
}

template <int dim>
RunSize SceneSimulation<dim>::size() const {
  RunSize r;
  if (fluid_) {
    r.fluid_particles = static_cast<long>(fluid_->fluid_count());
    r.boundary_particles = static_cast<long>(fluid_->boundary_count());
    r.particle_spacing = fluid_->parameters().dp;
  }
  for (const auto& s : structures_) {
    r.structure_nodes += s.model->num_nodes();
    r.structure_elements += s.model->num_elements();
    r.structure_dofs += s.model->num_dofs();
  }
  return r;
}

template <int dim>
std::vector<std::string> SceneSimulation<dim>::active_stages() const {
  std::vector<std::string> out;
  if (frame_) {
    std::ostringstream os;
    os << "rolling frame: solved in the tank's frame, rolling about (" << frame_->centre().transpose()
       << ") m; apparent body force R^T g + Euler + centrifugal + Coriolis on the fluid and the structures";
    for (const auto& s : structures_)
      if (!s.self_weight) os << " ('" << s.name << "': without its self weight)";
    out.push_back(os.str());
  }
  for (const auto& s : structures_)
    out.push_back("structure '" + s.name + "': " + std::to_string(s.model->num_elements()) + " " + s.xdmf_topology +
                  " elements, " + std::to_string(s.model->num_nodes()) + " nodes, TL St. Venant-Kirchhoff, Newmark + Newton");
  if (fluid_) {
    const auto& p = fluid_->parameters();
    std::ostringstream os;
    os << "fluid (MPS): " << fluid_->fluid_count() << " fluid + " << fluid_->boundary_count()
       << " wall/ghost particles, dp = " << p.dp << " m, r_e = " << p.re_density << "/" << p.re_laplacian
       << " dp, stages: explicit terms (" << (frame_ ? "the frame's body force" : "gravity") << (p.viscosity > 0 ? " + viscosity" : "") << ")"
       << ", neighbour search, number density + free surface, PPE, correction";
    for (int g = 0; g < fluid_->group_count(); ++g)
      if (fluid_->group(g).motion) os << ", wall motion '" << fluid_->group(g).name << "'";
    if (p.collision) os << ", collision model" << (p.collision_fluid_pairs ? "" : " (pairs with a wall only)");
    if (p.wall_function) os << ", log-law wall shear (wall function)";
    out.push_back(os.str());
  } else {
    out.push_back("fluid: none (no [fluid] table)");
  }
  if (structures_.empty()) out.push_back("structure: none (no [structure.<name>] table)");
  for (const auto& c : couplings_) {
    const auto& o = c.interface->options();
    out.push_back("coupling '" + c.name + "': structure '" + structures_[c.structure].name + "', " +
                  std::to_string(c.interface->particles().wall_count()) + " wall + " +
                  std::to_string(c.interface->particles().ghost_count()) + " ghost interface particles, " +
                  coupling::to_string(o.interpolation) +
                  (c.interface->filter() ? ", thin-structure filter" +
                                               (c.interface->filter()->clamp_extensions() > 0
                                                    ? " + " + std::to_string(c.interface->filter()->clamp_extensions()) +
                                                          " clamp extension(s)"
                                                    : std::string())
                                         : std::string(", no thin-structure filter")) +
                  ", structure step every " + std::to_string(o.load_window) +
                  " fluid step(s), " + coupling_scheme_text(c.subiteration));
  }
  if (couplings_.empty() && fluid_ && !structures_.empty()) out.push_back("coupling: none (no [coupling.<name>] table)");
  out.push_back(std::to_string(probes_.size()) + " probes");
  for (const auto& c : checks_) out.push_back("invariant check '" + c.name + "' every step");
  return out;
}

template <int dim>
void SceneSimulation<dim>::archive(StateArchive& a, LoopState& loop) {
  {
    StateArchive::Scope s(a, "run");
    a.value("t", loop.t);
    a.value("step", loop.step);
    a.value("next_probe", loop.next_probe);
    a.value("next_output", loop.next_output);
    a.value("wall_time_s", loop.wall_time_s);
    a.value("newton_iterations", newton_iterations_);
    a.value("ppe_iterations", ppe_iterations_);
    a.value("fluid_solves", fluid_solves_);
    const std::size_t n = structure_window_dt_.size();
    a.doubles("structure_window_dt", structure_window_dt_);
    a.expect_size("structure_window_dt", structure_window_dt_.size(), n);
  }
  if (fluid_) {
    StateArchive::Scope s(a, "fluid");
    fluid_->archive(a);
  }
  for (auto& s : structures_) {
    StateArchive::Scope scope(a, "structure/" + s.name);
    s.model->archive(a);
  }
  for (auto& c : couplings_) {
    StateArchive::Scope scope(a, "coupling/" + c.name);
    c.interface->archive(a);
    a.value("halved_steps", c.halved_steps);
    a.value("unconverged_steps", c.unconverged_steps);
    a.value("subiterations", c.subiterations);
    a.value("subiteration_residual", c.subiteration_residual);
    a.value("interface_energy_error", c.interface_energy_error);
    a.value("interface_work", c.interface_work);
    a.vector("seen_displacement", c.seen_displacement);
    c.alternation.archive(a);
  }
  if (accelerator_) {
    StateArchive::Scope s(a, "accelerator");
    accelerator_->archive(a);
  }
}

template <int dim>
void SceneSimulation<dim>::write_checkpoint(const RunOptions& o, io::ResultsFile& out, LoopState loop) {
  auto scope = timer_.scope(stage_output_);
  out.flush();  // every record up to loop.t is on disk before the checkpoint says so
  io::CheckpointWriter w(o.out_dir / "checkpoint.h5");
  w.set_attribute("case", o.case_name);
  w.set_attribute("tier", o.tier);
  w.set_attribute("parameters_toml", o.parameters_toml);
  w.set_attribute("revision", code_revision());
  archive(w, loop);
  w.commit();
}

template <int dim>
std::uintmax_t SceneSimulation<dim>::output_bytes_estimate() const {
  const double snapshots = 1.0 + time_.end / time_.output_interval, rows = 1.0 + time_.end / time_.probe_interval;
  double per_snapshot = 0, per_checkpoint = 0;
  if (fluid_) {  // positions (3) + velocity + pressure, type, surface, number density; ~1.2 kB a particle checkpointed
    const double n = static_cast<double>(fluid_->particles().size());
    per_snapshot += 8.0 * n * (3 + dim + 4);
    per_checkpoint += 1200.0 * n;
  }
  for (const auto& s : structures_) {  // displacement, velocity, stress (6), von Mises, positions (3)
    const double n = s.model->num_nodes();
    per_snapshot += 8.0 * n * (2 * dim + 6 + 1 + 3);
    per_checkpoint += 8.0 * 5 * s.model->num_dofs();
  }
  const double bytes = snapshots * per_snapshot + rows * 8.0 * (1 + probes_.size()) * 2 /* h5 + csv */ + 2 * per_checkpoint;
  return static_cast<std::uintmax_t>(std::min(bytes, 1e18));
}

template <int dim>
void SceneSimulation<dim>::declare_output(io::ResultsFile& out) const {
  std::vector<std::string> names, units;
  for (const auto& p : probes_) names.push_back(p.name), units.push_back(p.unit);
  out.declare_probes(names, units);
  if (fluid_)
    out.declare_particles("fluid", static_cast<long long>(fluid_->particles().size()), dim,
                          {{"velocity", dim, "m/s"}, {"pressure", 1, "Pa"}, {"type", 1, "0 fluid, 1 wall, 2 ghost"},
                           {"free_surface", 1, "1"}, {"number_density", 1, "1"}});
  for (const auto& s : structures_) {
    const auto& mesh = s.model->mesh();
    Eigen::MatrixXd nodes(mesh.num_nodes(), dim);
    for (int i = 0; i < mesh.num_nodes(); ++i) nodes.row(i) = mesh.nodes[i].transpose();
    std::vector<int> cells;
    for (const auto& e : mesh.element_nodes) cells.insert(cells.end(), e.begin(), e.end());
    out.declare_mesh(s.name, nodes, cells, s.xdmf_topology,
                     {{"displacement", dim, "m"}, {"velocity", dim, "m/s"}, {"cauchy_stress", 6, "Pa"},
                      {"von_mises", 1, "Pa"}});
  }
}

template <int dim>
void SceneSimulation<dim>::write_snapshot(io::ResultsFile& out, double t) const {
  if (fluid_) {
    const auto& p = fluid_->particles();
    const Eigen::Index n = static_cast<Eigen::Index>(p.size());
    Eigen::MatrixXd x(n, dim), v(n, dim), pr(n, 1), ty(n, 1), su(n, 1), nd(n, 1);
    for (Eigen::Index i = 0; i < n; ++i) {
      x.row(i) = p.position[i].transpose();
      v.row(i) = p.velocity[i].transpose();
      pr(i, 0) = p.pressure[i];
      ty(i, 0) = static_cast<double>(p.type[i]);
      su(i, 0) = p.surface[i];
      nd(i, 0) = p.number_density[i];
    }
    out.append_particles("fluid", t, x, {v, pr, ty, su, nd});
  }
  for (const auto& s : structures_) {
    const int n = s.model->num_nodes();
    Eigen::MatrixXd u(n, dim), v(n, dim), sigma(n, 6), vm(n, 1);
    const auto stress = s.model->nodal_stress();
    for (int i = 0; i < n; ++i) {
      u.row(i) = s.model->displacement(i).transpose();
      v.row(i) = s.model->velocity(i).transpose();
      const auto& c = stress.cauchy[i];
      sigma.row(i) << c(0, 0), c(1, 1), c(2, 2), c(0, 1), c(1, 2), c(0, 2);  // Voigt: xx yy zz xy yz xz
      vm(i, 0) = stress.von_mises[i];
    }
    out.append_mesh_snapshot(s.name, t, {u, v, sigma, vm});
  }
}

template <int dim>
RunResult SceneSimulation<dim>::run(const RunOptions& o) {
  namespace fs = std::filesystem;
  // Again here: set-up may replace the handlers (Open MPI's, started with the AMG solver, turns
  // SIGTERM back into an immediate exit, which would lose the checkpoint).
  install_interrupt_handler();
  const fs::path checkpoint = o.out_dir / "checkpoint.h5", results = o.out_dir / "results.h5",
                 before_restart = o.out_dir / "results.before_restart.h5";
  LoopState loop;
  loop.next_probe = time_.probe_interval, loop.next_output = time_.output_interval;
  io::prepare_output_directory(o.out_dir, output_bytes_estimate());  // nothing written yet
  if (o.restart) {
    // Everything is checked and loaded before a file is touched.
    io::CheckpointReader ck(checkpoint);
    check_identity(ck, o);
    archive(ck, loop);
    // The results so far move aside, and the new file takes their records up to the checkpoint (a
    // restart that dies while copying finds them there again).
    if (!fs::exists(before_restart)) {
      if (!fs::exists(results)) throw InputError(results.string(), "", "missing: the run to continue has no results");
      fs::rename(results, before_restart);
    }
    io::recover_killed_file(before_restart);
  } else if (fs::exists(checkpoint)) {
    throw InputError(checkpoint.string(), "", "the checkpoint of an unfinished run: continue it with --restart " +
                                                  o.out_dir.string() + ", or delete it (or choose another --out) to start afresh");
  }
  std::ofstream(o.out_dir / "parameters.toml") << "# resolved parameters (SI) of " << o.case_name << ", tier "
                                                << o.tier << "\n" << o.parameters_toml;
  io::ResultsFile out(results);
  out.set_attribute("case", o.case_name);
  out.set_attribute("tier", o.tier);
  out.set_attribute("parameters_toml", o.parameters_toml);
  out.set_attribute("parameters_json", o.parameters_json);
  out.set_attribute("revision", code_revision());
  declare_output(out);
  out.start();

  RunResult result;
  result.out_dir = o.out_dir.string();
  result.revision = code_revision();
  result.active_stages = active_stages();
  result.size = size();
  for (const auto& p : probes_) result.probe_names.push_back(p.name);
  auto sample = [&](double t) {
    auto scope = timer_.scope(stage_probes_);
    std::vector<double> values;
    for (const auto& p : probes_) {
      values.push_back(p.sample());
      auto& series = result.probes[p.name];
      series.t.push_back(t);
      series.y.push_back(values.back());
    }
    out.append_probes(t, values);
  };

  auto start = std::chrono::steady_clock::now();
  std::vector<StageTimer::Row> fluid_warmup;  // the fluid's stage times at the end of the warm-up
  Progress progress(time_.end, o.label);
  if (o.restart) {
    const auto rows = out.copy_records_until(before_restart, loop.t);
    for (std::size_t r = 0; r < rows.t.size(); ++r)
      for (std::size_t k = 0; k < probes_.size(); ++k) {
        auto& series = result.probes[probes_[k].name];
        series.t.push_back(rows.t[r]);
        series.y.push_back(rows.values[r][k]);
      }
    out.flush();
    fs::remove(before_restart);
    result.restarted_at_step = loop.step;
    progress.resume_from(loop.t, loop.step);
    std::cerr << "restarted from " << checkpoint.string() << ": step " << loop.step << ", t = " << loop.t << " s ("
              << rows.t.size() << " probe rows kept)\n";
  } else {
    sample(0.0);
    write_snapshot(out, 0.0);
    out.flush();
  }
  long& step = loop.step;
  double& t = loop.t;
  // Probes and snapshots fall due by time, so that an adaptive step keeps their spacing.
  double& next_probe = loop.next_probe;
  double& next_output = loop.next_output;
  const double eps = 1e-9 * time_.end;
  const double wall_before = loop.wall_time_s;
  const double checkpoint_every = o.checkpoint_interval_s >= 0 ? o.checkpoint_interval_s : time_.checkpoint_wall_interval;
  auto last_checkpoint = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  auto checkpoint_now = [&] {
    LoopState s = loop;
    s.wall_time_s = wall_before + elapsed();
    try {
      write_checkpoint(o, out, s);
    } catch (const std::runtime_error& e) {
      // A full or failing disk must not end hours of work: the run goes on, the previous
      // checkpoint (if any) stays the one a restart would use.
      std::error_code ec;
      fs::remove(o.out_dir / "checkpoint.h5.tmp", ec);
      std::cerr << "\nwarning: checkpoint at step " << s.step << " not written (" << e.what()
                << "); the run continues\n";
    }
    last_checkpoint = std::chrono::steady_clock::now();
  };
  try {
    while (t < time_.end - eps && (o.max_steps == 0 || step < o.max_steps)) {
      const double dt = next_dt(t);
      advance(dt);
      ++step;
      if (step == o.warmup_steps && o.warmup_steps > 0) {
        timer_.reset();
        if (fluid_) fluid_warmup = fluid_->timer().rows();
        ppe_iterations_ = newton_iterations_ = fluid_solves_ = 0;
        start = std::chrono::steady_clock::now();
      }
      t += dt;
      check_invariants(step, t);
      const bool last = t >= time_.end - eps;
      if (t >= next_probe - eps || last) {
        sample(t);
        while (next_probe <= t + eps) next_probe += time_.probe_interval;
      }
      if (t >= next_output - eps || last) {
        auto scope = timer_.scope(stage_output_);
        write_snapshot(out, t);
        out.flush();
        while (next_output <= t + eps) next_output += time_.output_interval;
      }
      if (o.progress) progress.update(t, step);
      const bool interrupted = interrupt_requested();
      if (interrupted || (checkpoint_every > 0 && std::chrono::duration<double>(std::chrono::steady_clock::now() -
                                                                               last_checkpoint).count() >= checkpoint_every))
        checkpoint_now();
      if (interrupted)
        throw Interrupted("interrupted at step " + std::to_string(step) + ", t = " + std::to_string(t) +
                          " s; checkpoint written: " + (o.out_dir / "checkpoint.h5").string());
    }
    if (t >= time_.end - eps) {
      fs::remove(checkpoint);  // finished: nothing to continue
    } else if (o.max_steps > 0 && step >= o.max_steps && o.checkpoint_at_max_steps) {
      checkpoint_now();
    }
  } catch (const NumericalError& e) {
    result.failed = true;
    result.failure = e.what();
  } catch (const Interrupted& e) {
    result.failed = result.interrupted = true;
    result.failure = e.what();
  }
  out.close();
  if (o.progress) progress.finish(t, step);
  result.steps = step - (o.warmup_steps > 0 && step >= o.warmup_steps ? o.warmup_steps : 0);
  result.simulated_time_s = t;
  result.wall_time_s = wall_before + elapsed();
  result.stages.clear();
  if (fluid_) {
    const auto& rows = fluid_->timer().rows();
    for (std::size_t k = 0; k < rows.size(); ++k) {
      auto r = rows[k];
      if (k < fluid_warmup.size()) r.seconds -= fluid_warmup[k].seconds, r.calls -= fluid_warmup[k].calls;
      if (r.calls > 0) result.stages.push_back({"fluid: " + r.name, r.seconds, r.calls});
    }
  }
  for (const auto& r : timer_.rows()) result.stages.push_back(r);
  result.ppe_iterations = ppe_iterations_;
  result.fluid_solves = fluid_solves_;
  if (fluid_) result.ppe_rows = fluid_->ppe_system().n, result.ppe_nonzeros = fluid_->ppe_system().nonzeros();
  result.newton_iterations = newton_iterations_;
  result.peak_memory_mib = peak_memory_mib();
  return result;
}

template class SceneSimulation<2>;
template class SceneSimulation<3>;

}  // namespace mpsfem::scene
