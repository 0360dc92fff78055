#pragma once
// One elastic structure of a scene: its FE model, how often it steps, and what it writes.
#include <memory>
#include <string>

#include "core/case_file.hpp"
#include "fem/structure.hpp"

namespace mpsfem::scene {

template <int dim>
struct StructureComponent {
  std::string name;
  std::unique_ptr<fem::Structure<dim>> model;
  std::string xdmf_topology;  // of its (single) element type
  int element_order = 2;
  bool self_weight = false;  // in a rolling frame the scene applies it, tilted, with the frame's forces
};

/// Reads [structure.<name>], meshes its .geo through gmsh with the given element size, and builds
/// the FE model with its clamps, loads and initial state. `gravity`: the self weight's (zero in a
/// rolling frame, whose body force the scene sets every step).
template <int dim>
StructureComponent<dim> read_structure(Section s, const std::string& name, const Vec<dim>& gravity);

}  // namespace mpsfem::scene
