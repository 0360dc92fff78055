#pragma once
// Measurements on the particle state, for water-level gauges, pressure sensors and energy.
#include "core/vec.hpp"
#include "mps/kernel.hpp"
#include "mps/particles.hpp"

namespace mpsfem::mps {

/// Water level [m] at the vertical line through `base`, as a resistive wire gauge measures it:
/// the wetted length of the line. Fluid particles whose horizontal distance to the line is
/// < halfwidth are sorted by height; runs with vertical gaps <= max_gap are wet segments, each
/// from the bottom of its lowest particle to the top of its highest (centres -+ dp/2). A
/// column on the floor gives its depth; an overturning jet above an air pocket adds its own
/// thickness (the wire conducts through both), an isolated spray particle adds dp. Uses
/// positions only (not the number density of the last step), so it is also right before the
/// first step. 0 if the line is dry.
template <int dim>
double water_level_at(const Particles<dim>& p, const Vec<dim>& base, double halfwidth, double max_gap, double dp);

/// Kernel-weighted average sum_j p_j W(|x_j - x|) / sum_j W of fluid and wall particles around
/// the sensor point x [Pa] (ghosts excluded: their pressure is an extrapolation). 0 if no particle
/// is within w.re.
template <int dim> double pressure_at(const Particles<dim>& p, const Vec<dim>& x, const Kernel& w);
/// The same over the particles j with sees(j) true (e.g. not behind a thin structure).
template <int dim, class Sees>
double pressure_at(const Particles<dim>& p, const Vec<dim>& x, const Kernel& w, Sees sees) {
  double sw = 0, swp = 0;
  const std::size_t n = p.size();
#pragma omp parallel for schedule(static) reduction(+ : sw, swp)
  for (std::size_t i = 0; i < n; ++i) {
    if (p.type[i] == ParticleType::ghost) continue;
    const double wi = w((p.position[i] - x).norm());
    if (wi <= 0 || !sees(i)) continue;
    sw += wi;
    swp += wi * p.pressure[i];
  }
  return sw > 0 ? swp / sw : 0.0;
}

/// Kinetic energy of the fluid, 1/2 m sum |u|^2 with m = rho dp^dim per particle
/// [J] in 3D, [J/m] (per unit depth) in 2D.
template <int dim> double kinetic_energy(const Particles<dim>& p, double particle_mass);
/// Gravitational potential energy of the fluid, -m sum g . x (origin at x = 0), [J] or [J/m] as
/// kinetic_energy: with it and the structure's energies, a scene's mechanical energy.
template <int dim> double potential_energy(const Particles<dim>& p, double particle_mass, const Vec<dim>& gravity);

}  // namespace mpsfem::mps
