#pragma once
// The outer boundary of a 3D finite-element mesh in its current (deformed) configuration, as
// triangles: every element face that belongs to one element only, fanned from its centre (hex27:
// its centre node; otherwise the mean of its nodes) through the nodes round its edge (hex27/hex20:
// 8, so curved faces are followed to second order). The 3D counterpart of StructureOutline: is a
// point inside the deformed structure, and how deep.
#include <optional>
#include <vector>

#include "core/vec.hpp"
#include "fem/structure.hpp"

namespace mpsfem::scene {

class StructureSurface {
public:
  /// Finds the outer faces once, from the reference mesh (its topology does not change as it deforms).
  explicit StructureSurface(const fem::Structure<3>& structure);

  /// Moves the surface to the structure's current configuration x = X + u.
  void update();
  /// Depth [m] of x inside the deformed structure (distance to the surface), or nothing when x
  /// lies outside it (even-odd rule: crossings of a ray from x).
  std::optional<double> depth_inside(const Vec<3>& x) const;
  const Vec<3>& lo() const { return lo_; }
  const Vec<3>& hi() const { return hi_; }
  std::size_t face_count() const { return faces_.size(); }
  std::size_t triangle_count() const;

private:
  struct Face {
    std::vector<int> rim;  // nodes round the face's edge, in order
    int centre = -1;       // its centre node, or -1: the mean of the rim
  };
  const fem::Structure<3>& structure_;
  std::vector<Face> faces_;
  std::vector<Vec<3>> current_;  // current node positions, then one centre per face without a centre node
  std::vector<int> centre_index_;  // per face: its centre's index in current_
  Vec<3> lo_ = Vec<3>::Zero(), hi_ = Vec<3>::Zero();
};

}  // namespace mpsfem::scene
