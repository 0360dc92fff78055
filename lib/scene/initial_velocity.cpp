#include "scene/initial_velocity.hpp"

#include <cmath>

#include "fem/cantilever_reference.hpp"

namespace mpsfem::scene {

template <int dim>
std::function<Vec<dim>(const Vec<dim>&)> read_initial_velocity(Section p, Section structure) {
  const std::string kind = p.text("profile", {}, {"cantilever_first_mode", "uniform"});
  if (kind == "uniform") {
    const auto v = p.quantities("value", "m/s", dim);
    Vec<dim> v0;
    for (int d = 0; d < dim; ++d) v0[d] = v[d];
    return [v0](const Vec<dim>&) { return v0; };
  }
  const double kL = p.quantity("kL", "1", 1.875, Range::positive());
  const double V0 = p.quantity("V0", "1", {}, Range::any());
  const double root_x = p.quantity("root_x", "m", 0.0);
  const std::string speed = p.text("sound_speed", std::string("eq36"), {"eq36", "bulk"});
  // The bending direction: the vertical axis (the last) by default, y in 2D, z in 3D.
  const int axis = static_cast<int>(p.integer("direction", dim - 1, Range::closed(0, dim - 1)));
  auto g = structure.section("geometry_parameters");
  const double L = g.quantity("length", "m", {}, Range::positive());
  const double H = g.quantity("thickness", "m", {}, Range::positive());
  fem::StVenantKirchhoff m;
  m.young = structure.quantity("youngs_modulus", "Pa", {}, Range::positive());
  m.poisson = structure.quantity("poisson_ratio", "1", {}, Range::open(-1.0, 0.5));
  m.density = structure.quantity("density", "kg/m^3", {}, Range::positive());
  const fem::CantileverReference mode(m, L, H, V0,
                                      speed == "eq36" ? fem::CantileverReference::SoundSpeed::paper_eq36
                                                      : fem::CantileverReference::SoundSpeed::gray_bulk,
                                      kL);
  p.derived("sound_speed_value", mode.sound_speed(), "m/s");
  return [=](const Vec<dim>& X) {
    Vec<dim> v = Vec<dim>::Zero();
    v[axis] = mode.initial_velocity(X[0] - root_x);
    return v;
  };
}

template std::function<Vec<2>(const Vec<2>&)> read_initial_velocity<2>(Section, Section);
template std::function<Vec<3>(const Vec<3>&)> read_initial_velocity<3>(Section, Section);

}  // namespace mpsfem::scene
