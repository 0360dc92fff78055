#include "scene/structure_component.hpp"

#include <algorithm>
#include <sstream>

#include "core/error.hpp"
#include "scene/initial_velocity.hpp"

namespace mpsfem::scene {
namespace {

std::string xdmf_topology_of(int gmsh_type, Section& s) {
  switch (gmsh_type) {
    case 2: return "Triangle";
    case 3: return "Quadrilateral";
    case 9: return "Triangle_6";
    case 10: return "Quadrilateral_9";
    case 16: return "Quadrilateral_8";
    case 4: return "Tetrahedron";
    case 11: return "Tetrahedron_10";
    case 5: return "Hexahedron";
    case 17: return "Hexahedron_20";
    case 12: return "Hexahedron_27";
    default: s.fail("element_shape", "gmsh element type " + std::to_string(gmsh_type) + " cannot be written to XDMF");
  }
}

}  // namespace

template <int dim>
StructureComponent<dim> read_structure(Section s, const std::string& name, const Vec<dim>& gravity) {
  StructureComponent<dim> c;
  c.name = name;
  const auto geo = s.existing_file("geometry");

  fem::MeshOptions mo;
  mo.element_size = s.quantity("element_size", "m", {}, Range::positive());
  mo.order = static_cast<int>(s.integer("element_order", 2, Range::closed(1, 2)));
  const std::string shape = s.text("element_shape", std::string("quad"), {"quad", "simplex"});
  mo.recombine = shape == "quad";
  mo.serendipity = s.flag("serendipity", false);
  c.element_order = mo.order;
  if (auto g = s.optional_section("geometry_parameters")) {
    // Every geometry parameter is a length, handed to the .geo as ONELAB number Parameters/<key>.
    for (const auto& key : g->value_keys()) mo.parameters["Parameters/" + key] = g->quantity(key, "m");
  }
  auto mesh = fem::mesh_from_geo<dim>(geo.string(), mo);

  // A mesh coarser than the body is no discretisation of it.
  Vec<dim> lo = mesh.nodes.front(), hi = mesh.nodes.front();
  for (const auto& x : mesh.nodes) lo = lo.cwiseMin(x), hi = hi.cwiseMax(x);
  const double smallest = (hi - lo).minCoeff();
  if (mo.element_size > smallest)
  {
    std::ostringstream os;
    os << "element size " << mo.element_size << " m is larger than the body (its smallest extent is " << smallest << " m)";
    s.fail("element_size", os.str());
  }
  const int type = mesh.element_types.front();
  if (std::any_of(mesh.element_types.begin(), mesh.element_types.end(), [&](int t) { return t != type; }))
    s.fail("element_shape", "the mesh of " + geo.string() + " mixes element types; use one per structure");
  c.xdmf_topology = xdmf_topology_of(type, s);

  fem::StVenantKirchhoff material;
  material.density = s.quantity("density", "kg/m^3", {}, Range::positive());
  material.young = s.quantity("youngs_modulus", "Pa", {}, Range::positive());
  material.poisson = s.quantity("poisson_ratio", "1", {}, Range::open(-1.0, 0.5));

  fem::StructureOptions<dim> o;
  if constexpr (dim == 2) {
    const std::string plane = s.text("plane_model", std::string("plane_strain"), {"plane_strain", "plane_stress"});
    o.plane_model = plane == "plane_strain" ? fem::PlaneModel::plane_strain : fem::PlaneModel::plane_stress;
    o.thickness = s.quantity("depth", "m", 1.0, Range::positive());
  }
  o.rayleigh_alpha = s.quantity("rayleigh_alpha", "1/s", 0.0, Range::non_negative());
  o.rayleigh_beta = s.quantity("rayleigh_beta", "s", 0.0, Range::non_negative());
  o.kelvin_voigt_time = s.quantity("kelvin_voigt_time", "s", 0.0, Range::non_negative());
  c.self_weight = s.flag("self_weight", false);
  o.gravity = c.self_weight ? gravity : Vec<dim>::Zero();
  o.newmark_beta = s.quantity("newmark_beta", "1", 0.25, Range{0.0, 0.5, false, true});
  o.newmark_gamma = s.quantity("newmark_gamma", "1", 0.5, Range{0.0, 1.0, false, false});
  o.residual_tolerance = s.quantity("newton_residual_tolerance", "1", 1e-8, Range::positive());
  o.max_newton_iterations = static_cast<int>(s.integer("newton_max_iterations", 20, Range::closed(1, 1000)));
  o.lumped_mass = s.flag("lumped_mass", false);
  o.clamps = s.text_list("clamp", std::vector<std::string>{});
  for (const auto& g : o.clamps)
    if (!mesh.node_groups.count(g)) s.fail("clamp", "no physical group '" + g + "' in " + geo.string());
  // symmetry = { y = ["sides"] }: the y displacement held at zero on the group's nodes (a roller on
  // a plane normal to y; the other components free).
  if (auto sym = s.optional_section("symmetry")) {
    const std::string axes = dim == 2 ? "x, y" : "x, y, z";
    for (const auto& key : sym->value_keys()) {
      const auto at = std::string("xyz").substr(0, dim).find(key);
      if (key.size() != 1 || at == std::string::npos)
        sym->fail(key, "a symmetry plane is named by the component it holds: one of " + axes);
      for (const auto& g : sym->text_list(key)) {
        const fem::SymmetryPlane plane{g, static_cast<int>(at)};
        if (const std::string problem = fem::symmetry_plane_problem(mesh, plane); !problem.empty())
          sym->fail(key, problem + " in " + geo.string());
        o.symmetry_planes.push_back(plane);
      }
    }
    if (!sym->table_keys().empty()) sym->fail(sym->table_keys().front(), "expected a list of physical groups");
  }

  c.model = std::make_unique<fem::Structure<dim>>(std::move(mesh), material, o);
  if (auto iv = s.optional_section("initial_velocity")) c.model->set_initial_velocity(read_initial_velocity<dim>(*iv, s));
  return c;
}

template StructureComponent<2> read_structure<2>(Section, const std::string&, const Vec<2>&);
template StructureComponent<3> read_structure<3>(Section, const std::string&, const Vec<3>&);

}  // namespace mpsfem::scene
