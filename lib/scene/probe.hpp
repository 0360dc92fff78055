#pragma once
// A probe: one scalar sampled from the running scene, with its unit.
#include <functional>
#include <string>
#include <vector>

#include "core/case_file.hpp"
#include "core/vec.hpp"

namespace mpsfem::scene {

struct Probe {
  std::string name;
  std::string unit;
  std::function<double()> sample;
};

/// A fixed-length vector key of quantities ("point", "centre", "min"...) as a Vec, in SI.
template <int dim>
Vec<dim> vec_of(Section& s, const std::string& key, const std::string& unit) {
  const auto v = s.quantities(key, unit, dim);
  Vec<dim> out;
  for (int d = 0; d < dim; ++d) out[d] = v[d];
  return out;
}

/// The `component` key of a probe ("x", "y" and in 3D "z") as an axis index.
inline int component_index(Section& p, int dim) {
  const std::string c = p.text("component", {}, dim == 2 ? std::vector<std::string>{"x", "y"}
                                                        : std::vector<std::string>{"x", "y", "z"});
  return c == "x" ? 0 : c == "y" ? 1 : 2;
}

}  // namespace mpsfem::scene
