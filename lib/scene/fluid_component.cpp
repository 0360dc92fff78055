#include "scene/fluid_component.hpp"

#include <cmath>
#include <iostream>

#include "core/curve_file.hpp"
#include "mps/amg_solver.hpp"
#include "mps/wall_motion.hpp"

namespace mpsfem::scene {
namespace {

template <int dim>
void read_box(Section& s, Vec<dim>& lo, Vec<dim>& hi) {
  lo = vec_of<dim>(s, "min", "m");
  hi = vec_of<dim>(s, "max", "m");
  for (int d = 0; d < dim; ++d)
    if (!(hi[d] > lo[d])) s.fail("max", "the box is empty along axis " + std::to_string(d) + " (max <= min)");
}

unsigned wetted_face_bits(Section& s, int dim) {
  const auto faces = s.text_list("wetted_faces", std::vector<std::string>{});
  if (faces.empty()) return ~0u;
  static const char* names[6] = {"x-", "x+", "y-", "y+", "z-", "z+"};
  unsigned bits = 0;
  for (const auto& f : faces) {
    bool ok = false;
    for (int k = 0; k < 2 * dim; ++k)
      if (f == names[k]) bits |= 1u << k, ok = true;
    if (!ok) s.fail("wetted_faces", "'" + f + "' is not a face (x-, x+, y-, y+" + (dim == 3 ? ", z-, z+)" : ")"));
  }
  return bits;
}

template <int dim>
std::shared_ptr<const mps::Motion<dim>> read_motion(Section m) {
  const std::string kind = m.text("kind", {}, {"translation", "uniform_acceleration", "table", "rotation"});
  // the unit vector of a translation's `direction`
  auto direction = [&m] {
    const Vec<dim> d = vec_of<dim>(m, "direction", "1");
    if (d.norm() == 0) m.fail("direction", "must not be the zero vector");
    return Vec<dim>(d.normalized());
  };
  if (kind == "uniform_acceleration") {
    // d(t) = a t^2 / 2 along `direction` from rest at t = 0 until d = travel, then held: a gate
    // pulled by a constant force (one number to sweep, unlike the coefficients of a translation).
    const double a = m.quantity("acceleration", "m/s^2", {}, Range::positive());
    const double travel = m.quantity("travel", "m", {}, Range::positive());
    const double t1 = std::sqrt(2.0 * travel / a);
    m.derived("t_end", t1, "s");
    return std::make_shared<mps::PolynomialTranslation<dim>>(std::vector<double>{0.0, 0.0, 0.5 * a},
                                                             direction(), 0.0, t1);
  }
  if (kind == "table") {
    // d(t) piecewise linear through the rows (t [s], d [m]) of a file in the reference data (a
    // measured motion: never copied into the repository), held at its ends.
    const auto path = m.reference_file("file");
    const TimeSeries d = read_curve(path.string(), 0, 1, 1.0, 1.0, "motion table");
    m.derived("t_end", d.t.back(), "s");
    return std::make_shared<mps::TabulatedTranslation<dim>>(d, direction());
  }
  if (kind == "translation") {
    // d(t) = max(0, sum_k c_k t^k) along `direction` for t in [t_start, t_end] (e.g. eq. 39).
    const auto c = m.quantity_list("coefficients", "1");
    const Vec<dim> dir = direction();
    const double t0 = m.quantity("t_start", "s", 0.0, Range::non_negative());
    const double t1 = m.quantity("t_end", "s", {}, Range::positive());
    if (t1 <= t0) m.fail("t_end", "must be later than t_start");
    return std::make_shared<mps::PolynomialTranslation<dim>>(c, dir, t0, t1);
  }
  // theta(t) = theta0 sin(2 pi f t) about `centre` (eq. 38).
  const double theta0 = m.quantity("amplitude", "rad", {}, Range::any());
  const double f = m.quantity("frequency", "Hz", {}, Range::positive());
  const Vec<dim> centre = vec_of<dim>(m, "centre", "m");
  return std::make_shared<mps::SinusoidalRotation<dim>>(theta0, 2.0 * M_PI * f, centre);
}

mps::PpeSolver solver_of(const std::string& s) {
  if (s == "cg_jacobi") return mps::PpeSolver::cg_jacobi;
  if (s == "eigen_cg_jacobi") return mps::PpeSolver::eigen_cg_jacobi;
  if (s == "eigen_cg_ic") return mps::PpeSolver::eigen_cg_ic;
  if (s == "amg") return mps::PpeSolver::amg;
  return mps::PpeSolver::cholmod;
}

// [fluid] amg_* keys: BoomerAMG settings of ppe_solver = "amg".
void read_amg(Section& f, mps::AmgOptions& a) {
  using A = mps::AmgOptions;
  a.setup_interval = static_cast<int>(f.integer("amg_setup_interval", a.setup_interval, Range::closed(1, 1e6)));
  a.strong_threshold = f.quantity("amg_strong_threshold", "1", a.strong_threshold, Range::open(0.0, 1.0));
  const std::string c = f.text("amg_coarsening", std::string("hmis"), {"hmis", "pmis", "falgout"});
  a.coarsening = c == "hmis" ? A::Coarsening::hmis : c == "pmis" ? A::Coarsening::pmis : A::Coarsening::falgout;
  a.interpolation = f.text("amg_interpolation", std::string("ext+i"), {"ext+i", "classical"}) == "ext+i"
                        ? A::Interpolation::ext_i
                        : A::Interpolation::classical;
  const std::string m = f.text("amg_smoother", std::string("gauss_seidel"),
                               {"gauss_seidel", "symmetric_gauss_seidel", "l1_gauss_seidel"});
  a.smoother = m == "gauss_seidel"   ? A::Smoother::gauss_seidel
               : m == "l1_gauss_seidel" ? A::Smoother::l1_gauss_seidel
                                        : A::Smoother::symmetric_gauss_seidel;
  if (a.setup_interval > 1 && a.smoother == A::Smoother::l1_gauss_seidel) f.fail("amg_smoother", mps::reused_hierarchy_needs);
}

}  // namespace

template <int dim>
std::unique_ptr<mps::Fluid<dim>> read_fluid(Section root, const Vec<dim>& gravity, double dt_fixed, double dt_max) {
  auto fs = root.optional_section("fluid");
  if (!fs) {
    if (root.has("walls")) root.fail("walls", "walls need a [fluid] table: walls are boundary particles of the fluid");
    return nullptr;
  }
  auto& f = *fs;
  mps::Parameters<dim> p;
  p.dp = f.quantity("particle_spacing", "m", {}, Range::positive());
  p.density = f.quantity("density", "kg/m^3", {}, Range::positive());
  p.viscosity = f.quantity("kinematic_viscosity", "m^2/s", {}, Range::non_negative());
  p.gravity = gravity;
  p.dt_fixed = dt_fixed;
  p.dt_max = dt_max;
  p.re_density = f.quantity("radius_density", "1", p.re_density, Range{1.0, 10.0, false, true});
  p.re_laplacian = f.quantity("radius_laplacian", "1", p.re_laplacian, Range{1.0, 10.0, false, true});
  p.gamma = f.quantity("gamma", "1", p.gamma, Range::closed(0.0, 1.0));
  p.compressibility = f.quantity("compressibility", "1/Pa", p.compressibility, Range::non_negative());
  p.surface_beta = f.quantity("surface_beta", "1", p.surface_beta, Range::open(0.0, 1.0));
  p.surface_beta_low = f.quantity("surface_beta_low", "1", p.surface_beta_low, Range::open(0.0, 1.0));
  p.surface_alpha = f.quantity("surface_alpha", "1", p.surface_alpha, Range::open(0.0, 10.0));
  p.gradient = f.text("gradient_model", std::string("minimum_pressure"), {"minimum_pressure", "paper_sum"}) == "paper_sum"
                   ? mps::GradientForm::paper_sum
                   : mps::GradientForm::minimum_pressure;
  p.clamp_negative_pressure = f.flag("clamp_negative_pressure", p.clamp_negative_pressure);
  p.consistent_gradient = f.flag("consistent_gradient", p.consistent_gradient);
  p.dry_walls_in_gradient = f.flag("dry_walls_in_gradient", p.dry_walls_in_gradient);
  p.ds_distance = f.quantity("ds_distance", "1", p.ds_distance, Range::closed(0.0, 2.0));
  p.ppe_air_neighbours = f.flag("ppe_air_neighbours", p.ppe_air_neighbours);
  p.wall_slip_divergence = f.flag("wall_slip_divergence", p.wall_slip_divergence);
  p.wall_function = f.flag("wall_function", p.wall_function);
  if (p.wall_function && !(p.viscosity > 0)) f.fail("wall_function", "needs kinematic_viscosity > 0 (the log law's nu)");
  p.wall_pressure = f.text("wall_pressure", std::string("ppe"), {"ppe", "extrapolated"}) == "ppe" ? mps::WallPressure::ppe
                                                                                                : mps::WallPressure::extrapolated;
  p.ghost_neumann = f.flag("ghost_mirror", p.ghost_neumann);
  p.solver = solver_of(f.text("ppe_solver", std::string("amg"), {"cg_jacobi", "eigen_cg_jacobi", "eigen_cg_ic", "cholmod", "amg"}));
  read_amg(f, p.amg);
  p.ppe_tolerance = f.quantity("ppe_tolerance", "1", p.ppe_tolerance, Range::open(0.0, 1.0));
  p.ppe_max_iterations = static_cast<int>(f.integer("ppe_max_iterations", p.ppe_max_iterations, Range::closed(1, 1e7)));
  p.ppe_warm_start = f.flag("ppe_warm_start", p.ppe_warm_start);
  p.ppe_retry_guess = f.flag("ppe_retry_guess", p.ppe_retry_guess);
  p.search_skin = f.quantity("search_skin", "1", p.search_skin, Range::closed(0.0, 1.0));
  p.courant = f.quantity("courant", "1", p.courant, Range{0.0, 1.0, false, true});
  p.collision = f.flag("collision", p.collision);
  p.collision_distance = f.quantity("collision_distance", "1", p.collision_distance, Range::open(0.0, 1.0));
  p.collision_restitution = f.quantity("collision_restitution", "1", p.collision_restitution, Range::closed(0.0, 1.0));
  p.collision_fluid_pairs = f.text("collision_pairs", std::string("all"), {"all", "walls"}) == "all";
  p.penetration_distance = f.quantity("penetration_distance", "1", p.penetration_distance, Range::open(0.0, 1.0));
  p.reorder_interval = static_cast<int>(f.integer("reorder_interval", p.reorder_interval, Range::closed(0, 1e6)));
  if (f.has("domain_min") || f.has("domain_max")) {
    p.domain_min = vec_of<dim>(f, "domain_min", "m");
    p.domain_max = vec_of<dim>(f, "domain_max", "m");
  }
  if (p.surface_beta_low >= p.surface_beta) f.fail("surface_beta_low", "must be below surface_beta");

  auto fluid = std::make_unique<mps::Fluid<dim>>(p);
  // Boundaries first: Fluid keeps boundary particles ahead of the fluid ones.
  if (auto walls = root.optional_section("walls")) {
    for (const auto& name : walls->table_keys()) {
      auto w = walls->section(name);
      // enabled = false keeps a wall in the case file for a study without building it.
      if (!w.flag("enabled", true)) {
        walls->skip(name);
        continue;
      }
      const std::string kind = w.text("kind", {}, {"tank", "box"});
      Vec<dim> lo, hi;
      read_box<dim>(w, lo, hi);
      // ghost_where_covered (boxes): the parts of the wetted faces that another solid covers are
      // ghosts, not wall particles, as a tank's (mps::Fluid::add_solid_box). Decided once, at the
      // start: a box that moves uncovers them (liao_2d's gate, lifted off the floor).
      const bool covered = kind == "box" && w.flag("ghost_where_covered", false);
      if (covered && w.has("motion"))
        w.fail("ghost_where_covered", "is decided once, at the start, and a moving box uncovers its faces: static boxes only");
      const int g = kind == "tank" ? fluid->add_tank(lo, hi, name)
                                   : fluid->add_solid_box(lo, hi, name, wetted_face_bits(w, dim), covered);
      if (auto m = w.optional_section("motion")) fluid->set_motion(g, read_motion<dim>(*m));
    }
  }
  auto blocks = f.section("blocks");
  for (const auto& name : blocks.table_keys()) {
    auto b = blocks.section(name);
    Vec<dim> lo, hi;
    read_box<dim>(b, lo, hi);
    // The lattice fills the box from its min corner with round(side / dp) particles: a horizontal
    // side that is no whole number of dp leaves its last particles more or less than dp/2 from the
    // max face. Against a wall that is a gap or an overlap, and the first steps' pressure throws
    // particles about (sloshing_baffle at dp = 2 mm: one through the tank's wall in 18 ms). Said,
    // not refused (the top, usually a free surface, is not checked).
    for (int d = 0; d + 1 < dim; ++d) {
      const double n = (hi[d] - lo[d]) / p.dp, gap = n - (std::round(n) - 0.5);
      if (std::abs(gap - 0.5) > 0.01)
        std::cerr << "warning: [" << b.path() << "]: the block is " << n << " dp along axis " << d
                  << ": its last particles lie " << gap << " dp (not 0.5) from its max face; a wall there sees a "
                  << (gap > 0.5 ? "gap" : "particle too close") << "\n";
    }
    if (b.has("surface_amplitude") || b.has("surface_wavelength")) {
      // An initial standing wave on the block's top: y = max_y + a cos(2 pi (x - min_x) / lambda),
      // particles kept where their centre lies below it (lambda = twice the tank's length: the first
      // sloshing mode). Zero velocity: the wave starts at its largest elevation.
      const double a = b.quantity("surface_amplitude", "m", {}, Range::any());
      const double lambda = b.quantity("surface_wavelength", "m", {}, Range::positive());
      if (std::abs(a) >= hi[dim - 1] - lo[dim - 1]) b.fail("surface_amplitude", "must be smaller than the block's height");
      Vec<dim> top = hi;
      top[dim - 1] += std::abs(a);
      std::vector<Vec<dim>> x;
      for (const auto& q : mps::generate_fluid_box<dim>(p.dp, lo, top))
        if (q[dim - 1] < hi[dim - 1] + a * std::cos(2.0 * M_PI * (q[0] - lo[0]) / lambda)) x.push_back(q);
      if (fluid->add_fluid(x) == 0) b.fail("max", "the block is smaller than one particle spacing");
    } else if (fluid->add_fluid_box(lo, hi) == 0) {
      b.fail("max", "the block is smaller than one particle spacing");
    }
  }
  if (fluid->fluid_count() == 0) f.fail("blocks", "no fluid particles: add a [fluid.blocks.<name>] box");
  return fluid;
}

template <int dim>
std::optional<Probe> read_fluid_probe(Section p, const std::string& name, const std::string& kind,
                                      const mps::Fluid<dim>* fluid) {
  if (kind != "water_level" && kind != "pressure" && kind != "fluid_kinetic_energy" && kind != "fluid_max_speed" &&
      kind != "surface_particles_below" && kind != "wall_displacement" && kind != "fluid_centroid")
    return std::nullopt;
  if (!fluid) p.fail("kind", "a " + kind + " probe needs a [fluid]");
  if (kind == "wall_displacement") {
    // A moving wall's displacement from rest (its prescribed motion at the fluid's time), e.g. a
    // lifted gate's height (paper Fig. 24).
    const std::string wall = p.text("wall");
    int group = -1;
    for (int k = 0; k < fluid->group_count(); ++k)
      if (fluid->group(k).name == wall) group = k;
    if (group < 0) p.fail("wall", "no enabled wall named '" + wall + "'");
    if (!fluid->group(group).motion) p.fail("wall", "wall '" + wall + "' has no [walls." + wall + ".motion]");
    const int comp = component_index(p, dim);
    return Probe{name, "m", [fluid, group, comp] {
                   const auto& g = fluid->group(group);
                   Vec<dim> x, v;
                   g.motion->state(fluid->time(), g.reference.front(), x, v);
                   return x[comp] - g.reference.front()[comp];
                 }};
  }
  if (kind == "fluid_centroid") {
    // The fluid's centre of mass along one axis [m]: an integral measure of a sloshing mode, free of
    // the particle-scale noise of a wave gauge.
    const int comp = component_index(p, dim);
    return Probe{name, "m", [fluid, comp] {
                   double sum = 0.0;
                   long n = 0;
                   const auto& t = fluid->types();
                   const auto& x = fluid->positions();
                   for (std::size_t i = 0; i < x.size(); ++i)
                     if (t[i] == mps::ParticleType::fluid) sum += x[i][comp], ++n;
                   return n ? sum / static_cast<double>(n) : 0.0;
                 }};
  }
  if (kind == "water_level") {
    const Vec<dim> base = vec_of<dim>(p, "point", "m");  // on the floor, below the gauge
    return Probe{name, "m", [fluid, base] { return fluid->water_level_at(base); }};
  }
  if (kind == "pressure") {
    const Vec<dim> x = vec_of<dim>(p, "point", "m");
    return Probe{name, "Pa", [fluid, x] { return fluid->pressure_at(x); }};
  }
  if (kind == "surface_particles_below") {
    // Fluid particles flagged as free surface below `height`: in still water, none should be.
    const double h = p.quantity("height", "m");
    return Probe{name, "1", [fluid, h] {
                   double count = 0;
                   const auto& t = fluid->types();
                   const auto& x = fluid->positions();
                   const auto& s = fluid->surface();
                   for (std::size_t i = 0; i < x.size(); ++i)
                     if (t[i] == mps::ParticleType::fluid && s[i] && x[i][dim - 1] < h) count += 1;
                   return count;
                 }};
  }
  if (kind == "fluid_kinetic_energy") return Probe{name, dim == 2 ? "J/m" : "J", [fluid] { return fluid->kinetic_energy(); }};
  return Probe{name, "m/s", [fluid] {
                 double vmax = 0.0;
                 const auto& t = fluid->types();
                 const auto& v = fluid->velocities();
                 for (std::size_t i = 0; i < v.size(); ++i)
                   if (t[i] == mps::ParticleType::fluid) vmax = std::max(vmax, v[i].norm());
                 return vmax;
               }};
}

template std::unique_ptr<mps::Fluid<2>> read_fluid<2>(Section, const Vec<2>&, double, double);
template std::unique_ptr<mps::Fluid<3>> read_fluid<3>(Section, const Vec<3>&, double, double);
template std::optional<Probe> read_fluid_probe<2>(Section, const std::string&, const std::string&, const mps::Fluid<2>*);
template std::optional<Probe> read_fluid_probe<3>(Section, const std::string&, const std::string&, const mps::Fluid<3>*);

}  // namespace mpsfem::scene
