#pragma once
// Named initial-velocity profiles a case can ask for in [structure.<name>.initial_velocity].
#include <functional>

#include "core/case_file.hpp"
#include "core/vec.hpp"

namespace mpsfem::scene {

/// Reads the profile's table and returns v0(X). Known profiles:
///  - cantilever_first_mode: v(x) = V0 c0 f(x)/f(L), paper eq. (35), x from the root face
///    x = root_x, L = geometry_parameters.length, c0 by `sound_speed`: "eq36" = sqrt(E/(2(1-2nu)rho))
///    (the paper) or "bulk" = sqrt(K/rho), K = E/(3(1-2nu)) (Gray et al. 2001). Along the axis
///    `direction` (0 x, 1 y, 2 z; default the vertical, the last: y in 2D, z in 3D).
///  - uniform: v0 = value (a vector).
template <int dim>
std::function<Vec<dim>(const Vec<dim>&)> read_initial_velocity(Section profile, Section structure);

}  // namespace mpsfem::scene
