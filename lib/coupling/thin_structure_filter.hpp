#pragma once
// Thin structures must not leak: where a structure is thinner than the Laplacian radius (the
// paper's gates and baffles: 4-5 mm at dp = 1 mm, r_e,lap = 4.01 dp), no particle may interact
// with fluid or boundary particles on its other side, through number density, PPE or gradient.
//
// ThinStructureFilter is an mps::PairFilter: right after every neighbour search it removes, from
// the lists of the particles near one structure, every pair that sees through it. The barrier is
// the structure's exterior boundary (every exterior facet of the mesh, not only the wetted group),
// in the current configuration (update() every step from the FE state): 2D facets as segments
// (quadratic edges as two segments through the mid-side node), 3D facets as triangles through
// their corner nodes (quadrilaterals as two; chordal: the mid-side and centre nodes are not used).
//
// Rules for a pair (a, b) within r_e,lap (symmetric, evaluated in the order min(a, b), max(a, b)
// so that both lists agree bit for bit; the PPE matrix stays symmetric):
//  - neither is an interface particle of this structure (fluid, tank walls, other structures'
//    particles): kept iff the segment x_a x_b crosses no barrier facet.
//  - b is one of this structure's interface particles, a is not: b lies inside the structure, so
//    the segment from x_a to x_b must enter it. Kept iff the facet it enters through first is not
//    on the opposite side of b's own patch (normals less than opposite_side_angle = 135 deg apart:
//    the same face, or an adjacent face across a convex corner, where the corner particles serve
//    both faces as on the generate_solid_box lattice). If x_a is itself inside the structure (the
//    first crossing is an exit: a penetrating particle), kept iff x_a is in front of b along n_b.
//  - both are this structure's interface particles: kept iff each is reached in that way from the
//    other's view point, the point 0.5 dp in front of its surface anchor (x + (depth + dp/2) n:
//    where its first fluid row sits). Opposite faces' walls and ghosts are then decoupled.
// Only pairs whose both particles are near the barrier (within r_e,lap of a facet, on a grid of
// cell dp over the facets) are tested, each against the facets in the cells its bounding box
// overlaps; the rest of the lists is untouched. Each pair is evaluated once and dropped from both
// lists. No heap allocation per step once the buffers have their size.
// Away from thin parts little changes: a pair through a thick structure is farther apart than
// r_e,lap, and the face rule keeps every pair of a wetted face and its corners; what is dropped
// there are pairs whose segment clips a convex corner of the structure (e.g. at a clamped end:
// fluid and the support's particles below the wetted face, ~11 pairs per corner in
// hydrostatic_plate, ci tier: fie 0.9987 -> 0.9981, steady deflection error 2.85 -> 2.82 %).
// Clamp extension (option, 2D): a structure clamped to a rigid wall (a plate on the floor, a gate
// under its support) is continued by that wall's particles, which the rules above let see both of
// its sides under the clamp: fluid on one side reaches the wall particles beyond the clamp and,
// through them, the other side (liao_2d: the floor particles under the plate took 50 kPa when
// water stood on both sides, and the first sub-iteration's load inverted the base element). With
// clamp_extension, every chain of clamped exterior facets adds a static barrier segment from the
// chain's midpoint outward along its mean outward normal, r_e,lap long: the support's particles
// then see the fluid of their own half only. It enters the first rule only (pairs of which
// neither particle is the structure's own).
// Cost (lib/coupling/bench/thin_filter_gate: 5 mm x 79 mm gate, 14 k fluid particles, dp = 1 mm,
// 1 thread, shared machine):
// 6.5-7 ms/step, vs 29-30 ms for the neighbour search and ~300-360 ms for the whole step.
#include <array>
#include <cstdint>
#include <utility>
#include <vector>

#include "core/vec.hpp"
#include "coupling/interface_particles.hpp"
#include "fem/structure.hpp"
#include "mps/pair_filter.hpp"

namespace mpsfem::coupling {

template <int dim>
class ThinStructureFilter : public mps::PairFilter<dim> {
public:
  /// ip: the structure's interface particles, which are the fluid's particles
  /// [group_first, group_first + ip.size()); r: the fluid's r_e,lap [m].
  ThinStructureFilter(const fem::Structure<dim>& s, const InterfaceParticles<dim>& ip, std::size_t group_first, double r,
                      bool clamp_extension = false);

  /// Barrier facets and patch normals from s's current state (call whenever s moved).
  void update(const fem::Structure<dim>& s);
  void apply(const mps::Particles<dim>& p, mps::NeighborSearch<dim>& nb) override;
  /// A sensor at x reads particle j iff a fluid particle at x would keep the pair (rules above).
  bool sees(const mps::Particles<dim>& p, const Vec<dim>& x, std::size_t j) const override;

  /// The rule above for one pair at positions p.position (not restricted to pairs near the barrier).
  bool visible(const mps::Particles<dim>& p, std::size_t a, std::size_t b) const;
  std::size_t barrier_facets() const { return facets_.size(); }
  std::size_t clamp_extensions() const { return facets_.size() - extension_begin_; }

private:
  struct Facet {
    std::array<int, dim> node;  // mesh nodes of the segment / triangle
    int element = -1;           // the element it bounds (outward orientation)
  };
  struct Crossing {
    int facet = -1;
    double t = 2;  // along the segment, [0, 1]
  };
  const InterfaceParticles<dim>* ip_;
  std::size_t first_ = 0;
  double r_ = 0;
  std::vector<Facet> facets_;
  std::vector<Vec<dim>> x_;                    // current node positions, then the extensions' fixed points
  std::size_t extension_begin_ = 0;            // facets from here on are clamp extensions (element -1)
  std::vector<Vec<dim>> extension_points_;     // their end points (x_ beyond the mesh nodes)
  std::vector<Vec<dim>> a_, n_;                // per facet: first vertex, outward unit normal
  std::vector<std::array<Vec<dim>, dim - 1>> e_;  // per facet: edges from the first vertex
  std::vector<Vec<dim>> patch_normal_;         // current n^S per patch
  // grid of cell h_: a facet is listed in every cell its bounding box overlaps; near_cell_: cells
  // within r_ (in cells, per axis) of a listed one
  double h_ = 0;
  Vec<dim> origin_;
  std::array<long, 3> ncell_{1, 1, 1};
  std::vector<std::uint32_t> cell_start_, cell_facets_, cursor_;
  std::vector<std::uint8_t> near_cell_, near_;
  std::vector<std::uint32_t> line_;  // dilation buffer
  using Pair = std::pair<std::uint32_t, std::uint32_t>;
  std::vector<std::vector<Pair>> found_;  // per thread: invisible pairs, both orders
  std::vector<Pair> dropped_;             // all of them, sorted

  long cell_of(const Vec<dim>& x) const;  // -1 outside the grid
  std::array<long, 3> cell_index(const Vec<dim>& x) const;  // clamped to the grid
  template <class F> void for_cells(const Vec<dim>& lo, const Vec<dim>& hi, F&& f) const;
  void dilate_near_cells();
  bool own(std::size_t i) const { return i >= first_ && i < first_ + ip_->size(); }
  Vec<dim> normal_of(std::size_t i) const { return patch_normal_[ip_->particles()[i - first_].patch]; }
  Crossing first_crossing(const Vec<dim>& p, const Vec<dim>& q, bool any, bool extensions = false) const;
  bool reaches_side(const Vec<dim>& v, const mps::Particles<dim>& p, std::size_t b) const;
};

}  // namespace mpsfem::coupling
