#pragma once
// A probe: one scalar sampled from the running scene, with its unit.
#include <functional>
#include <string>
#include <vector>

#include "core/case_file.hpp"

namespace mpsfem::scene {

struct Probe {
  std::string name;
  std::string unit;
  std::function<double()> sample;
};

/// The `component` key of a probe ("x", "y" and in 3D "z") as an axis index.
inline int component_index(Section& p, int dim) {
  const std::string c = p.text("component", {}, dim == 2 ? std::vector<std::string>{"x", "y"}
                                                        : std::vector<std::string>{"x", "y", "z"});
  return c == "x" ? 0 : c == "y" ? 1 : 2;
}

}  // namespace mpsfem::scene
