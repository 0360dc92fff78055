#include "scene/scene_checks.hpp"

#include <memory>

#include "scene/fluid_inside_structure_check.hpp"
#include "scene/underpass_check.hpp"

namespace mpsfem::scene {

template <int dim>
std::vector<SceneCheck> read_checks(std::optional<Section> checks, const std::vector<StructureComponent<dim>>& structures,
                                    const mps::Fluid<dim>* fluid) {
  std::vector<SceneCheck> out;
  if (!checks) return out;
  for (const auto& name : checks->table_keys()) {
    auto c = checks->section(name);
    const std::string kind = c.text("kind", {}, {"fluid_inside_structure", "no_underpass"});
    if (!fluid) c.fail("kind", "a " + kind + " check needs a [fluid]");
    const std::string sname = c.text("structure");
    const fem::Structure<dim>* s = nullptr;
    for (const auto& sc : structures)
      if (sc.name == sname) s = sc.model.get();
    if (!s) c.fail("structure", "no structure named '" + sname + "'");
    const double dp = fluid->parameters().dp;
    if (kind == "fluid_inside_structure") {
      const double tolerance = dp * c.quantity("tolerance", "1", 0.25, Range::non_negative());
      auto check = std::make_shared<FluidInsideStructureCheck<dim>>(*s, sname, tolerance);
      out.push_back({name, [check, fluid] { return check->violation(fluid->positions(), fluid->types()); }});
    } else {
      const double floor = c.quantity("floor", "m", 0.0);
      const double opening_gap = dp * c.quantity("opening_gap", "1", 1.0, Range::positive());
      auto check = std::make_shared<UnderpassCheck<dim>>(*s, sname, floor, opening_gap);
      out.push_back({name, [check, fluid] { return check->violation(fluid->positions(), fluid->types()); }});
    }
  }
  return out;
}

template std::vector<SceneCheck> read_checks<2>(std::optional<Section>, const std::vector<StructureComponent<2>>&,
                                                const mps::Fluid<2>*);
template std::vector<SceneCheck> read_checks<3>(std::optional<Section>, const std::vector<StructureComponent<3>>&,
                                                const mps::Fluid<3>*);

}  // namespace mpsfem::scene
