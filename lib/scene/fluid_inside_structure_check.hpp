#pragma once
// Invariant: no fluid particle inside a deformed structure. The structure's boundary (2D: its
// outline, 3D: its surface triangles) is moved to its current configuration and every fluid
// particle in its bounding box is tested against it.
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include "mps/particles.hpp"
#include "scene/structure_outline.hpp"
#include "scene/structure_surface.hpp"

namespace mpsfem::scene {

template <int dim> class FluidInsideStructureCheck {
public:
  using Boundary = std::conditional_t<dim == 2, StructureOutline, StructureSurface>;
  /// tolerance [m]: depth below the surface a particle centre may reach before it counts as inside.
  FluidInsideStructureCheck(const fem::Structure<dim>& structure, std::string structure_name, double tolerance);

  /// The first fluid particle deeper than the tolerance inside the structure, described, or nothing.
  std::optional<std::string> violation(const std::vector<Vec<dim>>& position, const std::vector<mps::ParticleType>& type);

private:
  Boundary boundary_;
  std::string name_;
  double tolerance_;
};

}  // namespace mpsfem::scene
