#include "scene/coupling_component.hpp"

namespace mpsfem::scene {

namespace {

// The coupling scheme of the step: staggered (the paper's CSS, default), or sub-iterations to the
// interface fixed point with Aitken or IQN-ILS (issue #5: the added-mass instability, README of
// cases/antoci_gate). All keys are read for every scheme, so that a case can switch the scheme
// with one --set.
void read_subiteration(Section& c, const coupling::CouplingOptions& o, double dp, coupling::SubiterationOptions& out) {
  out.scheme = coupling::parse_coupling_scheme(c.text("scheme", std::string("staggered"), {"staggered", "aitken", "iqn_ils"}));
  if (out.scheme != coupling::CouplingScheme::staggered && o.load_window != 1)
    c.fail("scheme", "sub-iterations need structure_step_every = 1 (the loads of one fluid step per structure step)");
  // 1e-3 of the step's displacement increment: the interface state is then fixed to 0.1 % of
  // what one step changes, far below the discretization error (epsilon ~ 20 % at ci), and above
  // the noise floor of the PPE (1e-8) and Newton (1e-8) tolerances.
  out.tolerance = c.quantity("subiteration_tolerance", "1", 1e-3, Range::open(0.0, 1.0));
  // The floor on the RMS interface residual per node, in metres or in particle spacings ("1e-4
  // dp"): in dp it keeps its share of the resolution at every level of a convergence study, where
  // a fixed floor grows looser against the shrinking steps (antoci_gate README "The absolute floor").
  out.absolute_tolerance = c.length_or_dp("subiteration_absolute_tolerance", dp, 0.0, Range::non_negative());
  // The same floor as a residual velocity, RMS |r| <= v dt: it keeps its share of the step's
  // increment at every dt (a dt study, or tiers with different steps; SubiterationOptions).
  out.absolute_rate_tolerance = c.quantity("subiteration_rate_tolerance", "m/s", 0.0, Range::non_negative());
  out.max_subiterations = static_cast<int>(c.integer("max_subiterations", 50, Range::closed(1, 1000)));
  // 0.5: Kuttler & Wall 2008's choice for strong added mass (the first step's update).
  out.omega0 = c.quantity("relaxation_omega0", "1", 0.5, Range::open(0.0, 1.0 + 1e-12));
  out.reuse_steps = static_cast<int>(c.integer("iqn_ils_reuse_steps", 0, Range::closed(0, 100)));
  out.filter_tolerance = c.quantity("iqn_ils_filter_tolerance", "1", 1e-10, Range::open(0.0, 1.0));
  out.accept_residual = c.quantity("accept_residual", "1", 0.0, Range{0.0, 1.0, true, false});
  out.step_halvings = static_cast<int>(c.integer("step_halvings", 0, Range::closed(0, 6)));
  out.trial_velocity = c.text("trial_velocity", std::string("mean"), {"mean", "newmark"}) == "mean"
                           ? coupling::SubiterationOptions::TrialVelocity::mean
                           : coupling::SubiterationOptions::TrialVelocity::newmark;
}

}  // namespace

template <int dim>
CouplingComponent<dim> read_coupling(Section c, const std::string& name, std::vector<StructureComponent<dim>>& structures,
                                     mps::Fluid<dim>& fluid) {
  CouplingComponent<dim> out;
  out.name = name;
  const std::string sname = c.text("structure");
  for (std::size_t k = 0; k < structures.size(); ++k)
    if (structures[k].name == sname) out.structure = static_cast<int>(k);
  if (out.structure < 0) c.fail("structure", "no structure named '" + sname + "'");
  const auto& s = *structures[out.structure].model;
  const std::string group = c.text("wetted_surface");
  if (!s.mesh().facet_groups.count(group))
    c.fail("wetted_surface", "structure '" + sname + "' has no boundary physical group '" + group + "'");

  const double dp = fluid.parameters().dp;
  coupling::CouplingOptions o;
  o.particles.dp = dp;
  o.particles.ghost_layers = static_cast<int>(c.integer("ghost_layers", 2, Range::closed(0, 5)));
  o.interpolation = coupling::parse_interpolation(c.text("interpolation", std::string("SFBI"), {"SFBI", "KFBI", "sfbi", "kfbi"}),
                                                  "", "interpolation");
  // KFBI radius in units of dp (Table 2: 1, 2, 4).
  o.re = dp * c.quantity("kfbi_radius", "1", 1.0, Range::positive());
  o.load_window = static_cast<int>(c.integer("structure_step_every", 1, Range::closed(1, 10000)));
  o.fluid_normals = c.flag("fluid_normals", false);
  o.unclamped_load = c.flag("unclamped_load", false);
  // Pairs that see through the structure are dropped (coupling/thin_structure_filter.hpp).
  o.thin_structure_filter = c.flag("thin_structure_filter", true);
  o.clamp_extension = c.flag("clamp_extension", false);
  if (o.clamp_extension && !o.thin_structure_filter)
    c.fail("clamp_extension", "extends the thin-structure filter: needs thin_structure_filter = true");
  if (c.has("moment_centre")) {
    const auto m = c.quantities("moment_centre", "m", dim);
    for (int d = 0; d < dim; ++d) out.moment_centre[d] = m[d];
  }
  read_subiteration(c, o, dp, out.subiteration);
  // The added-mass alarm of the staggered scheme (coupling/alternation_monitor.hpp): over 20 steps
  // (ten periods of the 2 dt oscillation), half of them with a second difference above 20 % of
  // the mean load. 20 %: twice what a sinusoid resolved by 10 steps per period reaches at 100 %
  // amplitude (9.5 %), and below the unstable staggered hydrostatic_plate's 53-97 % (its README).
  // Off for the sub-iterated schemes: their step converges to the interface fixed point or stops
  // (max_subiterations), which is their stability test; and their converged force is rough at a
  // first contact (liao_2d at the impact, 0.25 s: a few particles touching, 10 of 20 steps above
  // 20 % of a small mean), which is not an instability. 0 switches it off. And (alternation_energy_limit,
  // 0.5) the window's steps must have created more than half the load's work on the structure as
  // energy: a structure that takes part in the oscillation; the impact's rough force on a plate
  // whose response stays smooth creates <= 0.29 of it (the monitor's header).
  const bool staggered = out.subiteration.scheme == coupling::CouplingScheme::staggered;
  out.alternation = coupling::AlternationMonitor<dim>(
      static_cast<int>(c.integer("alternation_window", 20, Range::closed(2, 100000))),
      c.quantity("alternation_limit", "1", staggered ? 0.2 : 0.0, Range::non_negative()),
      c.quantity("alternation_energy_limit", "1", staggered ? 0.5 : 0.0, Range::non_negative()));
  out.interface = std::make_unique<coupling::FluidStructureInterface<dim>>(s, group, o);
  out.interface->attach(fluid, name);
  return out;
}

template CouplingComponent<2> read_coupling<2>(Section, const std::string&, std::vector<StructureComponent<2>>&, mps::Fluid<2>&);
template CouplingComponent<3> read_coupling<3>(Section, const std::string&, std::vector<StructureComponent<3>>&, mps::Fluid<3>&);

}  // namespace mpsfem::scene
