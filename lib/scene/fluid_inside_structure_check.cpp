#include "scene/fluid_inside_structure_check.hpp"

#include <sstream>

namespace mpsfem::scene {

template <int dim>
FluidInsideStructureCheck<dim>::FluidInsideStructureCheck(const fem::Structure<dim>& structure,
                                                          std::string structure_name, double tolerance)
    : boundary_(structure), name_(std::move(structure_name)), tolerance_(tolerance) {}

template <int dim>
std::optional<std::string> FluidInsideStructureCheck<dim>::violation(const std::vector<Vec<dim>>& position,
                                                                     const std::vector<mps::ParticleType>& type) {
  boundary_.update();
  for (std::size_t i = 0; i < position.size(); ++i) {
    if (type[i] != mps::ParticleType::fluid) continue;
    const auto depth = boundary_.depth_inside(position[i]);
    if (!depth || *depth <= tolerance_) continue;
    std::ostringstream os;
    os << "fluid particle index " << i << " at (";
    for (int d = 0; d < dim; ++d) os << (d ? ", " : "") << position[i][d];
    os << ") m is " << *depth << " m inside the deformed structure '" << name_ << "' (tolerance " << tolerance_ << " m)";
    return os.str();
  }
  return std::nullopt;
}

template class FluidInsideStructureCheck<2>;
template class FluidInsideStructureCheck<3>;

}  // namespace mpsfem::scene
