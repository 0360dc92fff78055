#include "mps/fluid.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "core/error.hpp"
#include "mps/free_surface.hpp"
#include "mps/health_check.hpp"
#include "mps/operators.hpp"
#include "mps/probes.hpp"

namespace mpsfem::mps {

const char* stage_name(Stage s) {
  static const char* names[] = {"boundary motion", "explicit terms", "neighbour search", "pair filter", "collision",
                                "number density + free surface", "PPE assembly", "PPE solve",
                                "correction", "health check"};
  return names[static_cast<int>(s)];
}

template <int dim>
Fluid<dim>::Fluid(const Parameters<dim>& prm)
    : prm_(prm), lc_(LatticeConstants<dim>::compute(prm.dp, prm.re_density, prm.re_laplacian)),
      solver_(prm.solver, prm.amg) {
  if (!(prm.dp > 0)) throw InputError("", "dp", "particle spacing must be > 0");
  if (!(prm.re_density > 1 && prm.re_laplacian >= prm.re_density))
    throw InputError("", "re_laplacian", "need 1 < re_density <= re_laplacian (units of dp)");
  for (int s = 0; s < stage_count; ++s) stage_id_[s] = timer_.stage(stage_name(static_cast<Stage>(s)));
}

template <int dim> std::size_t Fluid<dim>::add_fluid(const std::vector<Vec<dim>>& x, const Vec<dim>& v) {
  p_.reserve(p_.size() + x.size());
  for (const auto& xi : x) p_.insert(p_.size(), xi, v, ParticleType::fluid, -1);
  initialised_ = false;
  return x.size();
}

template <int dim> std::size_t Fluid<dim>::add_fluid_box(const Vec<dim>& lo, const Vec<dim>& hi) {
  return add_fluid(generate_fluid_box<dim>(prm_.dp, lo, hi));
}

template <int dim> int Fluid<dim>::add_boundary(const BoundaryBlock<dim>& b, const std::string& name) {
  const int g = static_cast<int>(groups_.size());
  BoundaryGroup<dim> grp;
  grp.name = name;
  grp.first = boundary_count_;
  grp.count = b.position.size();
  grp.reference = b.position;
  if (!b.source.empty()) {
    if (b.source.size() != b.position.size())
      throw InputError("", "boundary group " + name, "BoundaryBlock::source needs one entry per particle");
    for (std::size_t k = 0; k < b.source.size(); ++k) {
      const std::int32_t w = b.source[k];
      const bool ok = b.type[k] == ParticleType::ghost
                          ? w >= 0 && static_cast<std::size_t>(w) < b.position.size() && b.type[w] == ParticleType::wall
                          : w == -1;
      if (!ok)
        throw InputError("", "boundary group " + name,
                         "BoundaryBlock::source of particle " + std::to_string(k) +
                             " must name a wall particle of the block (ghost) or be -1 (wall)");
    }
    grp.ghost_source = b.source;
  }
  p_.reserve(p_.size() + b.position.size());
  for (std::size_t k = 0; k < b.position.size(); ++k)
    p_.insert(boundary_count_ + k, b.position[k], Vec<dim>::Zero(), b.type[k], g);
  boundary_count_ += b.position.size();
  groups_.push_back(std::move(grp));
  initialised_ = false;
  return g;
}

template <int dim> int Fluid<dim>::add_tank(const Vec<dim>& lo, const Vec<dim>& hi, const std::string& name) {
  return add_boundary(generate_tank<dim>(prm_.dp, lo, hi), name);
}

template <int dim>
int Fluid<dim>::add_solid_box(const Vec<dim>& lo, const Vec<dim>& hi, const std::string& name, unsigned wetted,
                              bool ghost_where_covered) {
  const int g = add_boundary(generate_solid_box<dim>(prm_.dp, lo, hi, wetted), name);
  if (ghost_where_covered) covered_faces_.push_back({g, lo, hi, wetted});
  return g;
}

// A wall particle of a ghost_where_covered box stays one if, across at least one of the wetted
// faces it lies within dp of, the lattice site one dp outward holds no boundary particle of
// another group (to dp/4); else it becomes a ghost (it copies its nearest wall particle, map_ghosts).
template <int dim> std::size_t Fluid<dim>::apply_covered_faces() {
  if (covered_applied_ || initialised_) return 0;
  covered_applied_ = true;
  if (covered_faces_.empty()) return 0;
  std::size_t retyped = 0;
  const double h = prm_.dp, tol2 = 0.0625 * h * h;
  // the boundary particles' neighbours within 1.25 dp: the site one dp across a face and dp/4 round it
  const std::vector<Vec<dim>> xb(p_.position.begin(), p_.position.begin() + static_cast<std::ptrdiff_t>(boundary_count_));
  NeighborSearch<dim> ns;
  ns.build(xb, 1.25 * h, 1.25 * h);
  const auto covered = [&](std::size_t i, const Vec<dim>& s, const BoundaryGroup<dim>& own) {
    const std::uint32_t* nb = ns.neighbors(i);
    for (int m = 0; m < ns.count_large(i); ++m)
      if (const auto j = nb[m]; (j < own.first || j >= own.first + own.count) && (xb[j] - s).squaredNorm() < tol2) return true;
    return false;
  };
  for (const auto& box : covered_faces_) {
    const auto& grp = groups_[box.group];
    for (std::size_t i = grp.first; i < grp.first + grp.count; ++i) {
      if (p_.type[i] != ParticleType::wall) continue;
      const Vec<dim>& x = p_.position[i];
      bool open = false;
      for (int a = 0; a < dim && !open; ++a)
        for (int side = 0; side < 2 && !open; ++side) {
          if (!((box.wetted >> (2 * a + side)) & 1u)) continue;
          if ((side == 0 ? x[a] - box.lo[a] : box.hi[a] - x[a]) >= h) continue;
          Vec<dim> s = x;
          s[a] += side == 0 ? -h : h;
          open = !covered(i, s, grp);
        }
      if (!open) p_.type[i] = ParticleType::ghost, ++retyped;
    }
  }
  return retyped;
}

template <int dim> void Fluid<dim>::add_pair_filter(std::shared_ptr<PairFilter<dim>> filter) {
  filters_.push_back(std::move(filter));
}

template <int dim> void Fluid<dim>::search() {
  {
    auto s = timer_.scope(stage_id_[static_cast<int>(Stage::neighbour_search)]);
    const double rs = prm_.re_density * prm_.dp, rl = prm_.re_laplacian * prm_.dp;
    const StepKey now{time_, 0, step_};
    if (!(prm_.search_skin > 0) || !(saved_at_ == now)) {
      nb_.build(p_.position, rs, rl);
    } else {
      const double skin = prm_.search_skin * prm_.dp;
      bool valid = super_at_ == now && super_x_.size() == p_.size();
      if (valid) {
        double moved2 = 0;
        const std::size_t n = p_.size();
#pragma omp parallel for schedule(static) reduction(max : moved2)
        for (std::size_t i = 0; i < n; ++i) moved2 = std::max(moved2, (p_.position[i] - super_x_[i]).squaredNorm());
        valid = moved2 < 0.25 * skin * skin;
      }
      if (!valid) {
        super_.build(p_.position, rs, rl + skin);
        super_x_ = p_.position;
        super_at_ = now;
      }
      nb_.build_from(super_, p_.position, rs, rl);
    }
  }
  if (filters_.empty()) return;
  auto s = timer_.scope(stage_id_[static_cast<int>(Stage::pair_filter)]);
  for (const auto& f : filters_) f->apply(p_, nb_);
}

template <int dim> void Fluid<dim>::set_motion(int g, std::shared_ptr<const Motion<dim>> m) {
  groups_.at(g).motion = std::move(m);
}

template <int dim>
void Fluid<dim>::set_boundary_state(int g, std::span<const Vec<dim>> x, std::span<const Vec<dim>> v) {
  const auto& grp = groups_.at(g);
  if (x.size() != grp.count || v.size() != grp.count)
    throw InputError("", "boundary group " + grp.name, "set_boundary_state needs one position and velocity per particle");
  std::copy(x.begin(), x.end(), p_.position.begin() + grp.first);
  std::copy(v.begin(), v.end(), p_.velocity.begin() + grp.first);
}

template <int dim> std::span<const double> Fluid<dim>::pressures(int g) const {
  const auto& grp = groups_.at(g);
  return {p_.pressure.data() + grp.first, grp.count};
}

template <int dim> std::span<const double> Fluid<dim>::solved_pressures(int g) const {
  const auto& grp = groups_.at(g);
  if (solved_boundary_pressure_.size() < grp.first + grp.count)
    throw std::logic_error("Fluid::solved_pressures: no step has been taken yet");
  return {solved_boundary_pressure_.data() + grp.first, grp.count};
}

template <int dim> OperatorContext<dim> Fluid<dim>::context() const {
  return {p_.position, nb_, Kernel{prm_.re_density * prm_.dp}, Kernel{prm_.re_laplacian * prm_.dp},
          lc_.n0_density, lc_.n0_laplacian, lc_.lambda};
}

// Ghost pressure: the source wall particle plus the hydrostatic increment, p_g = p_w + rho g.(x_g - x_w)
// (Zhang & Wan's multilayer boundary; Fig. 2). The source is the group's BoundaryBlock::source if
// given (interface particles: the wall particle of the ghost's own surface patch), else the
// nearest wall particle of the same group. Kept as an index map because a group moves rigidly
// (or, FEM-driven, deforms smoothly), so nearest-ness does not change.
template <int dim> void Fluid<dim>::map_ghosts() {
  ghost_source_.assign(boundary_count_, -1);
  rigid_wall_.assign(boundary_count_, 0);
  for (const auto& grp : groups_) {
    if (!grp.ghost_source.empty()) {  // a structure's interface particles
      for (std::size_t k = 0; k < grp.count; ++k)
        if (grp.ghost_source[k] >= 0) ghost_source_[grp.first + k] = static_cast<std::int32_t>(grp.first) + grp.ghost_source[k];
      continue;
    }
    std::fill(rigid_wall_.begin() + grp.first, rigid_wall_.begin() + grp.first + grp.count, 1);
    std::vector<Vec<dim>> x(p_.position.begin() + grp.first, p_.position.begin() + grp.first + grp.count);
    NeighborSearch<dim> ns;
    const double r = 4.0 * prm_.dp;  // covers 2 ghost layers behind a corner in 3D (2 sqrt 3 dp)
    ns.build(x, r, r);
    for (std::size_t k = 0; k < grp.count; ++k) {
      const std::size_t i = grp.first + k;
      if (p_.type[i] != ParticleType::ghost) continue;
      double best = INFINITY;
      auto consider = [&](std::size_t j) {
        if (p_.type[j] != ParticleType::wall) return;
        const double d = (p_.position[j] - p_.position[i]).squaredNorm();
        if (d < best) best = d, ghost_source_[i] = static_cast<std::int32_t>(j);
      };
      for (int m = 0; m < ns.count_large(k); ++m) consider(grp.first + ns.neighbors(k)[m]);
      if (ghost_source_[i] < 0)  // a ghost deeper than 4 dp: search the whole group
        for (std::size_t j = grp.first; j < grp.first + grp.count; ++j) consider(j);
    }
  }
}

template <int dim> void Fluid<dim>::initialise() {
  const std::size_t n = p_.size();
  apply_covered_faces();
  ppe_.set_unknowns(p_, prm_.wall_pressure == WallPressure::ppe);
  map_ghosts();
  work_.assign(n, Vec<dim>::Zero());
  x_solve_.assign(ppe_.system().n, 0.0);
  order_.resize(fluid_count());
  keys_.resize(fluid_count());
  if (prm_.domain_min[0] > prm_.domain_max[0]) {
    Vec<dim> lo = Vec<dim>::Constant(INFINITY), hi = Vec<dim>::Constant(-INFINITY);
    for (const auto& x : p_.position) lo = lo.cwiseMin(x), hi = hi.cwiseMax(x);
    const Vec<dim> margin = 0.5 * (hi - lo) + Vec<dim>::Constant(prm_.re_laplacian * prm_.dp);
    prm_.domain_min = lo - margin;
    prm_.domain_max = hi + margin;
  }
  nb_.invalidate();
  initialised_ = true;
}

template <int dim> void Fluid<dim>::save_state(State& s) {
  if (!initialised_) initialise();
  saved_at_ = {time_, 0, step_};  // this step may be taken again: its searches keep a superset
  s.particles = p_;  // copy-assignment: reuses s's buffers from the previous step
  s.neighbors = nb_;
  s.ppe_solution = x_solve_;
  s.time = time_;
  s.step = step_;
}

template <int dim> typename Fluid<dim>::State Fluid<dim>::state() {
  State s;
  save_state(s);
  return s;
}

template <int dim> void Fluid<dim>::restore_state(const State& s) {
  if (s.particles.size() != p_.size() || s.ppe_solution.size() != x_solve_.size())
    throw std::invalid_argument("MPS: restore_state: the state is not of this fluid");
  p_ = s.particles;
  nb_ = s.neighbors;
  x_solve_ = s.ppe_solution;
  time_ = s.time;
  step_ = s.step;
}

template <int dim> void Fluid<dim>::archive(StateArchive& a) {
  if (!initialised_) initialise();  // sizes the buffers (and, loading, maps the ghosts) as a first step would
  const std::size_t n = p_.size(), unknowns = x_solve_.size();
  {
    StateArchive::Scope particles(a, "particles");
    a.vecs<dim>("position", p_.position);
    a.expect_size("position", p_.position.size(), n);
    a.vecs<dim>("velocity", p_.velocity);
    a.expect_size("velocity", p_.velocity.size(), n);
    a.doubles("pressure", p_.pressure);
    a.expect_size("pressure", p_.pressure.size(), n);
    a.doubles("number_density", p_.number_density);
    a.expect_size("number_density", p_.number_density.size(), n);
    std::vector<ParticleType> type = p_.type;
    a.enums("type", type);
    a.expect_size("type", type.size(), n);
    // the boundary block's layout is the case's: a checkpoint of another scene must not slip in
    for (std::size_t i = 0; a.loading() && i < boundary_count_; ++i)
      if (type[i] != p_.type[i])
        throw InputError(a.file(), "fluid/particles/type", "boundary particle " + std::to_string(i) +
                                                               " has another type than the case builds (another scene?)");
    p_.type = type;
    a.bytes("surface", p_.surface);
    a.expect_size("surface", p_.surface.size(), n);
    a.integers("group", p_.group);
    a.expect_size("group", p_.group.size(), n);
    a.int64s("id", p_.id);
    a.expect_size("id", p_.id.size(), n);
  }
  a.doubles("ppe_solution", x_solve_);
  a.expect_size("ppe_solution", x_solve_.size(), unknowns);
  {
    StateArchive::Scope neighbours(a, "neighbors");
    nb_.archive(a);
  }
  a.value<dim>("domain_min", prm_.domain_min);
  a.value<dim>("domain_max", prm_.domain_max);
  {
    StateArchive::Scope solver(a, "ppe_solver");
    solver_.archive(a);
  }
  a.value("time", time_);
  a.value("step", step_);
  if (a.loading()) saved_at_ = super_at_ = last_solution_key_ = StepKey{};  // no retry of a step before the restart
}

template <int dim> double Fluid<dim>::stable_dt() const {
  if (prm_.dt_fixed > 0) return prm_.dt_fixed;
  double u2 = 0;
  const std::size_t n = p_.size();
#pragma omp parallel for schedule(static) reduction(max : u2)
  for (std::size_t i = boundary_count_; i < n; ++i) u2 = std::max(u2, p_.velocity[i].squaredNorm());
  const double u = std::sqrt(u2);
  return u > 0 ? std::min(prm_.dt_max, prm_.courant * prm_.dp / u) : prm_.dt_max;
}

template <int dim> StepReport Fluid<dim>::step() { return step(stable_dt()); }

// Sorts the fluid block by cell so that neighbours are close in memory (the boundary block keeps
// its order: groups are index ranges).
template <int dim> void Fluid<dim>::reorder_fluid() {
  const std::size_t nf = fluid_count(), b = boundary_count_;
  for (std::size_t k = 0; k < nf; ++k) {
    order_[k] = static_cast<std::uint32_t>(k);
    keys_[k] = nb_.cell_key(p_.position[b + k]);
  }
  std::sort(order_.begin(), order_.end(), [&](std::uint32_t a, std::uint32_t c) { return keys_[a] < keys_[c]; });
  p_.permute(b, order_, scratch_);
  nb_.invalidate();
}

template <int dim> void Fluid<dim>::set_frame(std::shared_ptr<const RotatingFrame<dim>> frame) {
  frame_ = std::move(frame);
}

template <int dim> void Fluid<dim>::update_body(double t) {
  const std::size_t n = p_.size(), b = boundary_count_;
  body_.resize(n);
  const RollState s = frame_->roll(t);
  const Vec<dim> zero = Vec<dim>::Zero();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i)
    body_[i] = frame_->body_acceleration(s, p_.position[i], i < b ? zero : p_.velocity[i]);
}

template <int dim> void Fluid<dim>::interpolate_ghost_pressure() {
  const double rho = prm_.density;
  if (prm_.wall_pressure == WallPressure::extrapolated) {
    // wall particle: kernel average over fluid neighbours of p_j + rho g.(x_w - x_j)
    const Kernel w{prm_.re_density * prm_.dp};
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < boundary_count_; ++i) {
      if (p_.type[i] != ParticleType::wall) continue;
      const std::uint32_t* nb = nb_.neighbors(i);
      double sw = 0, swp = 0;
      for (int k = 0; k < nb_.count_small(i); ++k) {
        const std::uint32_t j = nb[k];
        if (p_.type[j] != ParticleType::fluid) continue;
        const Vec<dim> d = p_.position[i] - p_.position[j];
        const double wj = w(d.norm());
        sw += wj;
        swp += wj * (p_.pressure[j] + rho * body(i).dot(d));
      }
      p_.pressure[i] = sw > 0 ? std::max(0.0, swp / sw) : 0.0;
    }
  }
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < boundary_count_; ++i) {
    if (p_.type[i] != ParticleType::ghost) continue;
    const std::int32_t w = ghost_source_[i];
    // A dry wall particle (p = 0, free surface) gives its ghosts 0: no hydrostatic push from air.
    if (w < 0 || p_.pressure[w] <= 0) {
      p_.pressure[i] = 0;
      continue;
    }
    p_.pressure[i] = std::max(0.0, p_.pressure[w] + rho * body(w).dot(p_.position[i] - p_.position[w]));
  }
}

// Lee et al. (2011) collision model: a pair closer than collision_distance and approaching has
// its normal relative velocity reversed with restitution e (wall/ghost: infinite mass); with
// collision_fluid_pairs off, only pairs with a wall or ghost particle.
template <int dim> void Fluid<dim>::collide(double dt) {
  const double dmin = prm_.collision_distance * prm_.dp, e = prm_.collision_restitution;
  const bool fluid_pairs = prm_.collision_fluid_pairs;
  const std::size_t n = p_.size();
#pragma omp parallel for schedule(static)
  for (std::size_t i = boundary_count_; i < n; ++i) {
    Vec<dim> du = Vec<dim>::Zero();
    const std::uint32_t* nb = nb_.neighbors(i);
    for (int k = 0; k < nb_.count_small(i); ++k) {
      const std::uint32_t j = nb[k];
      const bool fluid_j = p_.type[j] == ParticleType::fluid;
      if (fluid_j && !fluid_pairs) continue;
      const Vec<dim> r = p_.position[j] - p_.position[i];
      const double d = r.norm();
      if (d >= dmin || d == 0) continue;
      const Vec<dim> nrm = r / d;
      const double vn = (p_.velocity[i] - p_.velocity[j]).dot(nrm);  // > 0: approaching
      if (vn <= 0) continue;
      const double share = fluid_j ? 0.5 : 1.0;
      du -= share * (1.0 + e) * vn * nrm;
    }
    work_[i] = du;
  }
#pragma omp parallel for schedule(static)
  for (std::size_t i = boundary_count_; i < n; ++i) {
    p_.velocity[i] += work_[i];
    p_.position[i] += dt * work_[i];
  }
}

template <int dim> void Fluid<dim>::fail(std::size_t i, const std::string& what) const {
  std::ostringstream s;
  s << "MPS step " << step_ + 1 << " (t = " << time_ << " s): particle index " << i;
  if (i < p_.size()) {
    const char* t = p_.type[i] == ParticleType::fluid ? "fluid" : p_.type[i] == ParticleType::wall ? "wall" : "ghost";
    s << " (" << t << ", id " << p_.id[i];
    if (p_.group[i] >= 0) s << ", group '" << groups_[p_.group[i]].name << "'";
    s << ")";
  }
  s << ": " << what;
  throw NumericalError(s.str());
}

template <int dim> StepReport Fluid<dim>::step(double dt) {
  if (!initialised_) initialise();
  if (!(dt > 0) || !std::isfinite(dt)) {
    std::ostringstream s;
    s << "MPS step " << step_ + 1 << " (t = " << time_ << " s): time step dt = " << dt << " is not > 0";
    throw NumericalError(s.str());
  }
  std::array<double, stage_count> before{};
  for (int s = 0; s < stage_count; ++s) before[s] = timer_.rows()[stage_id_[s]].seconds;
  auto scope = [&](Stage s) { return timer_.scope(stage_id_[static_cast<int>(s)]); };
  const std::size_t n = p_.size(), b = boundary_count_;
  const double t_new = time_ + dt, rho = prm_.density;
  StepReport rep;

  {  // input state (possibly edited by a driver) must be sane: a NaN or a far-away particle would
     // otherwise surface as a broken or huge neighbour grid instead of a message naming it
    auto s = scope(Stage::health_check);
    if (auto v = check_finite(p_)) fail(v->index, v->quantity);
    if (auto v = check_domain(p_, prm_.domain_min, prm_.domain_max)) fail(v->index, v->quantity);
  }
  {
    auto s = scope(Stage::boundary_motion);
    for (const auto& grp : groups_) {
      if (!grp.motion) continue;
      for (std::size_t k = 0; k < grp.count; ++k)
        grp.motion->state(t_new, grp.reference[k], p_.position[grp.first + k], p_.velocity[grp.first + k]);
    }
  }
  const double nu = prm_.viscosity;
  if (nu > 0 && (!nb_.built() || nb_.size() != n)) {
    // The viscous term reuses the lists of the previous step's search: since then particles moved
    // only by the pressure correction (<< dp), and pairs that crossed r_e have W ~ 0 there.
    // A fresh search only on the first step and after a reorder.
    search();
  }
  {
    auto s = scope(Stage::explicit_terms);
    if (frame_) update_body(t_new);
    if (nu > 0) {
      const auto c = context();
      const auto is_wall = [this](std::uint32_t j) { return p_.type[j] == ParticleType::wall; };
#pragma omp parallel for schedule(static)
      for (std::size_t i = b; i < n; ++i) {
        work_[i] = nu * laplacian(c, i, p_.velocity);
        if (prm_.wall_function) work_[i] += wall_shear_velocity_change(c, i, p_.velocity, is_wall, prm_.dp, nu, dt) / dt;
      }
#pragma omp parallel for schedule(static)
      for (std::size_t i = b; i < n; ++i) {
        p_.velocity[i] += dt * (body(i) + work_[i]);
        p_.position[i] += dt * p_.velocity[i];
      }
    } else {
#pragma omp parallel for schedule(static)
      for (std::size_t i = b; i < n; ++i) {
        p_.velocity[i] += dt * body(i);
        p_.position[i] += dt * p_.velocity[i];
      }
    }
  }
  {
    if (prm_.reorder_interval > 0 && step_ % prm_.reorder_interval == 0 && nb_.built()) {
      auto s = scope(Stage::neighbour_search);
      reorder_fluid();
    }
    search();
    if (frame_) update_body(t_new);  // the reorder permuted the fluid block: the mirror's b at x*
  }
  if (prm_.collision) {
    auto s = scope(Stage::collision);
    collide(dt);
  }
  const auto c = context();
  {
    auto s = scope(Stage::density_surface);
    const FreeSurfaceCriterion crit{prm_.surface_beta, prm_.surface_beta_low, prm_.surface_alpha,
                                    lc_.n0_density, lc_.surface_F0};
    number_density_and_surface(c, p_, crit);
    int ns = 0;
#pragma omp parallel for schedule(static) reduction(+ : ns)
    for (std::size_t i = 0; i < n; ++i) ns += p_.surface[i];
    rep.surface_particles = ns;
  }
  {
    auto s = scope(Stage::ppe_assembly);
    ppe_.assemble(c, p_, prm_, dt, lc_.n0_density, frame_ ? &body_ : nullptr);
    const StepKey key{time_, dt, step_};
    if (prm_.ppe_warm_start && prm_.ppe_retry_guess && key == last_solution_key_)
      ppe_.guess_from_solution(p_, last_solution_, x_solve_);
    else if (prm_.ppe_warm_start)
      ppe_.guess_from(p_, x_solve_);
    else
      std::fill(x_solve_.begin(), x_solve_.end(), 0.0);
  }
  {
    auto s = scope(Stage::ppe_solve);
    const SolveResult r = solver_.solve(ppe_.system(), x_solve_, prm_.ppe_tolerance, prm_.ppe_max_iterations);
    rep.ppe_iterations = r.iterations;
    rep.ppe_residual = r.residual;
    rep.ppe_unknowns = ppe_.system().n;
    if (!r.converged) {
      std::ostringstream m;
      m << "MPS step " << step_ + 1 << " (t = " << time_ << " s): PPE did not converge: " << r.iterations
        << " iterations, relative residual " << r.residual << " > tolerance " << prm_.ppe_tolerance;
      throw NumericalError(m.str());
    }
    ppe_.scatter(x_solve_, p_);
    if (prm_.ppe_retry_guess) last_solution_ = x_solve_, last_solution_key_ = {time_, dt, step_};
    solved_boundary_pressure_.assign(p_.pressure.begin(), p_.pressure.begin() + static_cast<std::ptrdiff_t>(b));
  }
  {
    auto s = scope(Stage::correction);
    if (prm_.clamp_negative_pressure)
      for (std::size_t i = 0; i < n; ++i) p_.pressure[i] = std::max(0.0, p_.pressure[i]);
    interpolate_ghost_pressure();
    const double ds_min = prm_.ds_distance * prm_.dp;
    // gradient from the provisional positions (the neighbour lists'), then move; the samples it
    // takes: the fluid, the structures' interface particles and the wetted rigid walls, not the
    // dry rigid walls (Parameters::dry_walls_in_gradient)
    const bool all = prm_.dry_walls_in_gradient;
    const auto sample = [this, all](std::uint32_t j) {
      if (all || p_.type[j] == ParticleType::fluid || !rigid_wall_[j]) return true;
      switch (p_.type[j]) {
        case ParticleType::wall: return !p_.surface[j];
        case ParticleType::ghost: return ghost_source_[j] < 0 || !p_.surface[ghost_source_[j]];
        default: return true;
      }
    };
#pragma omp parallel for schedule(static)
    for (std::size_t i = b; i < n; ++i) {
      Vec<dim> g;
      Mat<dim> C;
      if (prm_.consistent_gradient && gradient_correction_matrix(c, i, C, sample))
        g = C * gradient_difference(c, i, p_.pressure, sample);
      else
        g = gradient(c, i, p_.pressure, prm_.gradient);
      if (ds_min > 0) g += dynamic_stabilisation(c, i, rho, ds_min, dt);
      work_[i] = (-dt / rho) * g;
    }
#pragma omp parallel for schedule(static)
    for (std::size_t i = b; i < n; ++i) {
      p_.velocity[i] += work_[i];
      p_.position[i] += dt * work_[i];
    }
  }
  {
    auto s = scope(Stage::health_check);
    if (auto v = check_finite(p_)) fail(v->index, v->quantity);
    if (auto v = check_domain(p_, prm_.domain_min, prm_.domain_max)) fail(v->index, v->quantity);
    if (auto v = check_penetration(p_, nb_, prm_.penetration_distance * prm_.dp)) fail(v->index, v->quantity);
  }
  time_ = t_new;
  ++step_;
  rep.step = step_;
  rep.time = time_;
  rep.dt = dt;
  for (int s = 0; s < stage_count; ++s) rep.stage_seconds[s] = timer_.rows()[stage_id_[s]].seconds - before[s];
  return rep;
}

template <int dim> double Fluid<dim>::water_level_at(const Vec<dim>& base) const {
  return mps::water_level_at(p_, base, prm_.level_strip_halfwidth * prm_.dp, prm_.level_max_gap * prm_.dp,
                             prm_.dp);
}
template <int dim> double Fluid<dim>::pressure_at(const Vec<dim>& x) const {
  const Kernel w{prm_.re_density * prm_.dp};
  if (filters_.empty()) return mps::pressure_at(p_, x, w);
  return mps::pressure_at(p_, x, w, [&](std::size_t j) {
    for (const auto& f : filters_)
      if (!f->sees(p_, x, j)) return false;
    return true;
  });
}
template <int dim> double Fluid<dim>::kinetic_energy() const {
  return mps::kinetic_energy(p_, prm_.density * std::pow(prm_.dp, dim));
}

template <int dim> double Fluid<dim>::potential_energy() const {
  return mps::potential_energy(p_, prm_.density * std::pow(prm_.dp, dim), prm_.gravity);
}

template class Fluid<2>;
template class Fluid<3>;

}  // namespace mpsfem::mps
