#include <cmath>
#include <iostream>

#include "core/curve_file.hpp"
#include "core/error.hpp"
#include "core/rotating_frame.hpp"
#include "scene/fluid_component.hpp"
#include "scene/scene_checks.hpp"
#include "scene/scene_simulation.hpp"
#include "scene/simulation.hpp"

#include "revision.hpp"  // generated at build time: lib/scene/CMakeLists.txt
#ifndef MPSFEM_REVISION
#define MPSFEM_REVISION "unknown"
#endif

namespace mpsfem::scene {
namespace {

// A fixed `dt`, or, with a fluid, a Courant-limited step capped by `dt_max`.
TimeControl read_time(Section t, bool has_fluid) {
  TimeControl c;
  c.end = t.quantity("end", "s", {}, Range::positive());
  if (t.has("dt") || !has_fluid) {
    c.dt = t.quantity("dt", "s", {}, Range::positive());
    if (c.dt > c.end) t.fail("dt", "time step larger than the run");
    c.dt_max = c.dt;
    // a tier that fixes the step of a case with a Courant-limited one leaves its ceiling unused
    if (has_fluid && t.has("dt_max")) t.skip("dt_max");
  } else {
    c.dt_max = t.quantity("dt_max", "s", {}, Range::positive());
  }
  c.output_interval = t.quantity("output_interval", "s", c.end / 50.0, Range::positive());
  c.probe_interval = t.quantity("probe_interval", "s", c.dt > 0 ? c.dt : c.dt_max, Range::positive());
  // wall-clock time between checkpoints (a restart continues from the last; 0: only when interrupted)
  c.checkpoint_wall_interval = t.quantity("checkpoint_wall_interval", "s", 1800.0, Range::non_negative());
  return c;
}

// [frame]: the scene is solved in the frame of a tank that rolls about `centre` (paper §4.4, eq. 38):
// walls and clamps stay at rest in it, and every fluid particle and structure gets the frame's
// apparent body force (core/rotating_frame.hpp). kind = "sine": theta = amplitude sin(2 pi frequency t);
// kind = "raised_cosine": theta = amplitude (1 - cos(2 pi frequency t)) / 2, from rest;
// kind = "table": a measured roll history (t [s], theta [deg]) from the reference data.
template <int dim>
std::shared_ptr<const RotatingFrame<dim>> read_frame(Section root, const Vec<dim>& gravity) {
  auto f = root.optional_section("frame");
  if (!f) return nullptr;
  if (!f->flag("enabled", true)) {  // kept in the case file, off (e.g. the same tank at rest)
    root.skip("frame");
    return nullptr;
  }
  const std::string kind = f->text("kind", {}, {"sine", "raised_cosine", "table"});
  const Vec<dim> centre = vec_of<dim>(*f, "centre", "m");
  std::shared_ptr<const RollLaw> law;
  if (kind == "sine" || kind == "raised_cosine") {
    const double theta0 = f->quantity("amplitude", "rad", {}, Range::any());
    const double w = 2.0 * M_PI * f->quantity("frequency", "Hz", {}, Range::positive());
    if (kind == "sine") law = std::make_shared<SineRoll>(theta0, w);
    else law = std::make_shared<RaisedCosineRoll>(theta0, w);
  } else {
    // A case whose variant swaps its sine for the measured roll keeps the sine's keys: unused here.
    if (f->has("amplitude")) f->skip("amplitude");
    if (f->has("frequency")) f->skip("frequency");
    const auto path = f->reference_file("file");
    TimeSeries th = read_curve(path.string(), 0, 1, 1.0, 1.0, "roll table");
    if (th.size() < 3) f->fail("file", path.string() + ": a roll table needs at least 3 rows");
    for (auto& y : th.y) y *= M_PI / 180.0;  // the file's angles are in degrees (PROVENANCE.md)
    f->derived("t_end", th.t.back(), "s");
    law = std::make_shared<TabulatedRoll>(th);
  }
  return std::make_shared<RotatingFrame<dim>>(law, centre, gravity);
}

template <int dim>
std::vector<Probe> read_probes(Section root, std::vector<StructureComponent<dim>>& structures,
                               const mps::Fluid<dim>* fluid, const std::vector<CouplingComponent<dim>>& couplings,
                               const Vec<dim>& gravity, std::shared_ptr<const RotatingFrame<dim>> frame) {
  auto probes = root.optional_section("probes");
  std::vector<Probe> out;
  if (!probes) return out;
  for (const auto& name : probes->table_keys()) {
    auto p = probes->section(name);
    // enabled = false keeps a probe in the case file for a variant whose scene lacks its target.
    if (!p.flag("enabled", true)) {
      probes->skip(name);
      continue;
    }
    const std::string kind = p.text("kind", {}, {"structure_displacement", "water_level", "pressure",
                                                 "fluid_kinetic_energy", "fluid_max_speed", "surface_particles_below",
                                                 "interface_force", "interface_force_ratio", "coupling_iterations",
                                                 "coupling_residual", "coupling_unconverged_steps",
                                                 "coupling_halved_steps", "coupling_energy_error", "structure_energy", "wall_displacement", "fluid_centroid",
                                                 "interface_pressure_force", "frame_angle", "surface_slope",
                                                 "mechanical_energy"});
    if (kind == "mechanical_energy") {
      // The scene's mechanical energy [J, per unit depth in 2D]: part "total" is the fluid's kinetic
      // and gravitational energy plus every structure's strain, kinetic and self-weight energy;
      // "dynamic" leaves out the two gravitational terms. With walls at rest nothing feeds the
      // scene: what the total gains is numerical (the energy_created metric, issue #19).
      if (frame) p.fail("kind", "a mechanical_energy probe needs an inertial scene: with a [frame] the walls do work");
      const std::string part = p.text("part", std::string("total"), {"total", "dynamic"});
      const bool with_gravity = part == "total";
      std::vector<const fem::Structure<dim>*> parts;
      for (const auto& c : structures) parts.push_back(c.model.get());
      const mps::Fluid<dim>* f = fluid;
      out.push_back({name, dim == 2 ? "J/m" : "J", [f, parts, with_gravity] {
                       double e = f ? f->kinetic_energy() + (with_gravity ? f->potential_energy() : 0.0) : 0.0;
                       for (const auto* s : parts)
                         e += s->strain_energy() + s->kinetic_energy() + (with_gravity ? s->gravity_potential_energy() : 0.0);
                       return e;
                     }});
      continue;
    }
    if (kind == "frame_angle") {  // the tank's roll angle theta(t) [deg]
      if (!frame) p.fail("kind", "a frame_angle probe needs a [frame]");
      const mps::Fluid<dim>* f = fluid;
      const auto* s0 = structures.empty() ? nullptr : structures.front().model.get();
      if (!f && !s0) p.fail("kind", "a frame_angle probe needs a fluid or a structure to take the time from");
      out.push_back({name, "deg", [frame, f, s0] { return frame->roll(f ? f->time() : s0->time()).angle * 180.0 / M_PI; }});
      continue;
    }
    if (kind == "surface_slope") {
      // The free surface's slope angle [deg] between two water-level gauges on the floor (left, right):
      // atan((h_right - h_left) / (x_right - x_left)) in the tank; frame = "world" adds the roll angle,
      // so a surface that stays level in the world reads 0 (positive: rising to the right).
      if (!fluid) p.fail("kind", "a surface_slope probe needs a [fluid]");
      const Vec<dim> left = vec_of<dim>(p, "left", "m"), right = vec_of<dim>(p, "right", "m");
      if (!(right[0] > left[0])) p.fail("right", "must lie to the right of `left` (larger x)");
      const bool world = p.text("frame", std::string("tank"), {"tank", "world"}) == "world";
      if (world && !frame) p.fail("frame", "\"world\" needs a [frame] (without one the tank is the world)");
      out.push_back({name, "deg", [fluid, left, right, world, frame] {
                       const double a = std::atan2(fluid->water_level_at(right) - fluid->water_level_at(left),
                                                   right[0] - left[0]);
                       return (a + (world ? frame->roll(fluid->time()).angle : 0.0)) * 180.0 / M_PI;
                     }});
      continue;
    }
    if (kind == "interface_force" || kind == "interface_force_ratio" || kind == "interface_pressure_force" || kind == "coupling_iterations" ||
        kind == "coupling_residual" || kind == "coupling_unconverged_steps" || kind == "coupling_halved_steps" ||
        kind == "coupling_energy_error") {
      // The total nodal force of an interface (force audit), or its magnitude over a reference load (FIE).
      const std::string cname = p.text("coupling");
      const CouplingComponent<dim>* c = nullptr;
      for (const auto& cc : couplings)
        if (cc.name == cname) c = &cc;
      if (!c) p.fail("coupling", "no coupling named '" + cname + "'");
      if (kind == "coupling_iterations") {  // sub-iterations of the last step (staggered: 1)
        out.push_back({name, "1", [c] { return static_cast<double>(c->subiterations); }});
      } else if (kind == "coupling_residual") {  // its final |r| / |d - d_n| (staggered: 0)
        out.push_back({name, "1", [c] { return c->subiteration_residual; }});
      } else if (kind == "coupling_unconverged_steps") {  // steps so far taken under accept_residual
        out.push_back({name, "1", [c] { return static_cast<double>(c->unconverged_steps); }});
      } else if (kind == "coupling_halved_steps") {  // failed steps so far taken again as halves
        out.push_back({name, "1", [c] { return static_cast<double>(c->halved_steps); }});
      } else if (kind == "coupling_energy_error") {  // energy the partitioned step created at the interface so far
        out.push_back({name, dim == 2 ? "J/m" : "J", [c] { return c->interface_energy_error; }});
      } else if (kind == "interface_force") {
        const int comp = component_index(p, dim);
        out.push_back({name, dim == 2 ? "N/m" : "N", [c, comp] { return c->audit.nodal_total[comp]; }});
      } else if (kind == "interface_pressure_force") {
        // The force the interface particles' pressures exert, sum_j p_j l0_j d_j: what the nodal
        // forces must add up to (the force audit of a moving load).
        const int comp = component_index(p, dim);
        out.push_back({name, dim == 2 ? "N/m" : "N", [c, comp] { return c->audit.pressure_integral[comp]; }});
      } else {
        // The reference load: a stated value, or the weight of a fluid block (rho |g| times its
        // area in 2D, per unit depth, or its volume in 3D), which the interface must carry when
        // the block rests on it between free-slip walls.
        const std::string unit = dim == 2 ? "N/m" : "N";
        double ref = 0.0;
        if (p.has("reference_load") == p.has("reference_block"))
          p.fail("reference_load", "give exactly one of reference_load and reference_block");
        if (p.has("reference_load")) {
          ref = p.quantity("reference_load", unit, {}, Range::positive());
        } else {
          const std::string bname = p.text("reference_block");
          auto fl = root.section("fluid");
          auto blocks = fl.section("blocks");
          if (!blocks.has(bname)) p.fail("reference_block", "no fluid block named '" + bname + "'");
          auto b = blocks.section(bname);
          const auto lo = b.quantities("min", "m", dim), hi = b.quantities("max", "m", dim);
          ref = fl.quantity("density", "kg/m^3") * gravity.norm();
          for (int d = 0; d < dim; ++d) ref *= hi[d] - lo[d];
          p.derived("reference_load", ref, unit);
        }
        out.push_back({name, "1", [c, ref] { return c->audit.fie(ref); }});
      }
      continue;
    }
    if (auto fp = read_fluid_probe<dim>(p, name, kind, fluid)) {
      out.push_back(*fp);
      continue;
    }
    const std::string sname = p.text("structure");
    fem::Structure<dim>* s = nullptr;
    for (auto& c : structures)
      if (c.name == sname) s = c.model.get();
    if (!s) p.fail("structure", "no structure named '" + sname + "'");
    if (kind == "structure_energy") {  // strain, kinetic or their sum [J, per unit depth in 2D]
      const std::string part = p.text("part", {}, {"strain", "kinetic", "total"});
      const std::string unit = dim == 2 ? "J/m" : "J";
      if (part == "strain") out.push_back({name, unit, [s] { return s->strain_energy(); }});
      else if (part == "kinetic") out.push_back({name, unit, [s] { return s->kinetic_energy(); }});
      else out.push_back({name, unit, [s] { return s->strain_energy() + s->kinetic_energy(); }});
      continue;
    }
    const auto xs = p.quantities("point", "m", dim);
    Vec<dim> X;
    for (int d = 0; d < dim; ++d) X[d] = xs[d];
    const int comp = component_index(p, dim);
    const auto at = s->locate(X);
    if (at.element < 0) p.fail("point", "the point lies outside the mesh of structure '" + sname + "'");
    // Shape functions at the material point, evaluated once: sampling is then a short dot product.
    const Eigen::VectorXd N = s->shape_functions(at);
    const std::vector<int> nodes = s->mesh().element_nodes[at.element];
    out.push_back({name, "m", [s, N, nodes, comp] {
                     double v = 0.0;
                     for (std::size_t i = 0; i < nodes.size(); ++i) v += N[i] * s->displacement(nodes[i])[comp];
                     return v;
                   }});
  }
  return out;
}

template <int dim>
std::unique_ptr<Simulation> build_dim(CaseFile& file) {
  auto root = file.root();
  const TimeControl time = read_time(root.section("time"), root.has("fluid"));
  auto physics = root.section("physics");
  const auto g = physics.quantities("gravity", "m/s^2", dim);
  Vec<dim> gravity;
  for (int d = 0; d < dim; ++d) gravity[d] = g[d];

  const auto frame = read_frame<dim>(root, gravity);
  std::vector<StructureComponent<dim>> structures;
  if (auto ss = root.optional_section("structure"))
    for (const auto& name : ss->table_keys())
      structures.push_back(read_structure<dim>(ss->section(name), name, frame ? Vec<dim>::Zero() : gravity));
  auto fluid = read_fluid<dim>(root, gravity, time.dt, time.dt_max);
  if (fluid && frame) fluid->set_frame(frame);
  if (structures.empty() && !fluid)
    root.fail("structure", "the scene has nothing to simulate: no [structure.<name>] and no [fluid] table");
  std::vector<CouplingComponent<dim>> couplings;
  if (auto cs = root.optional_section("coupling")) {
    if (!fluid) root.fail("coupling", "a coupling needs a [fluid]");
    for (const auto& name : cs->table_keys()) {
      couplings.push_back(read_coupling<dim>(cs->section(name), name, structures, *fluid));
      for (std::size_t k = 0; k + 1 < couplings.size(); ++k)
        if (couplings[k].structure == couplings.back().structure)
          cs->section(name).fail("structure", "one interface per structure: merge the wetted groups into one physical group");
      if (couplings.back().subiteration.scheme != coupling::CouplingScheme::staggered &&
          (structures.size() != 1 || cs->table_keys().size() != 1))
        cs->section(name).fail("scheme", "sub-iterations (aitken, iqn_ils) need a scene with one structure and one "
                                         "coupling: they iterate on that structure's state");
    }
  }
  // Every boundary group is in: the covered parts of ghost_where_covered boxes become ghosts now,
  // so that the first snapshot shows the types the steps use.
  if (fluid)
    if (const auto n = fluid->apply_covered_faces())
      std::cout << "  walls: " << n << " wall particles under or beside another solid made ghosts (ghost_where_covered)\n";
  // Probes keep pointers to the components: structures and fluid live on the heap, and moving the
  // couplings vector into the simulation keeps its elements where they are.
  auto probes = read_probes<dim>(root, structures, fluid.get(), couplings, gravity, frame);
  auto checks = read_checks<dim>(root.optional_section("checks"), structures, fluid.get());
  return std::make_unique<SceneSimulation<dim>>(time, std::move(fluid), std::move(structures), std::move(couplings),
                                                std::move(probes), std::move(checks), frame);
}

}  // namespace

std::unique_ptr<Simulation> build(CaseFile& file) {
  auto c = file.root().section("case");
  c.text("title", std::string());
  c.text("source", std::string());
  const long dim = c.integer("dimension", {}, Range::closed(2, 3));
  return dim == 2 ? build_dim<2>(file) : build_dim<3>(file);
}

std::string code_revision() { return MPSFEM_REVISION; }

}  // namespace mpsfem::scene
