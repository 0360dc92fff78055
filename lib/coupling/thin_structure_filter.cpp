#include "coupling/thin_structure_filter.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

#include <omp.h>

#include "core/error.hpp"
#include "fem/reference_element.hpp"

namespace mpsfem::coupling {

namespace {

// Corner-node faces of the gmsh element types, in gmsh's node numbering.
const std::vector<std::vector<int>>& element_faces(int gmsh_type, int corners, int dim, const std::string& source) {
  static const std::vector<std::vector<int>> tri = {{0, 1}, {1, 2}, {2, 0}};
  static const std::vector<std::vector<int>> quad = {{0, 1}, {1, 2}, {2, 3}, {3, 0}};
  static const std::vector<std::vector<int>> tet = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  static const std::vector<std::vector<int>> hex = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4},
                                                    {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}};
  if (dim == 2 && corners == 3) return tri;
  if (dim == 2 && corners == 4) return quad;
  if (dim == 3 && corners == 4) return tet;
  if (dim == 3 && corners == 8) return hex;
  throw InputError(source, "thin_structure_filter",
                   "element type " + std::to_string(gmsh_type) + " is not supported by the thin-structure filter");
}

template <int dim> double cross2(const Vec<dim>& a, const Vec<dim>& b) { return a[0] * b[1] - a[1] * b[0]; }

}  // namespace

template <int dim>
ThinStructureFilter<dim>::ThinStructureFilter(const fem::Structure<dim>& s, const InterfaceParticles<dim>& ip,
                                              std::size_t group_first, double r, bool clamp_extension)
    : ip_(&ip), first_(group_first), r_(r) {
  if (!(r > 0)) throw InputError(s.mesh().source, "radius_laplacian", "thin-structure filter needs r_e,lap > 0");
  // Exterior faces = faces of exactly one element (keyed by their sorted corner nodes).
  const auto& mesh = s.mesh();
  std::map<std::vector<int>, std::pair<int, std::vector<int>>> faces;  // key -> (element, ordered corners); element -1: interior
  for (int e = 0; e < mesh.num_elements(); ++e) {
    const auto& conn = mesh.element_nodes[e];
    const auto& ref = fem::ReferenceElement::get(mesh.element_types[e]);
    for (const auto& f : element_faces(mesh.element_types[e], ref.num_primary_nodes(), dim, mesh.source)) {
      std::vector<int> nodes;
      for (int c : f) nodes.push_back(conn[c]);
      std::vector<int> key = nodes;
      std::sort(key.begin(), key.end());
      auto [it, inserted] = faces.try_emplace(key, e, nodes);
      if (!inserted) it->second.first = -1;
    }
  }
  for (const auto& [key, face] : faces) {
    const auto& [e, nodes] = face;
    if (e < 0) continue;
    if constexpr (dim == 2) {
      // mid-side node of a quadratic edge (gmsh: edge k's mid node is node corners + k)
      const auto& conn = mesh.element_nodes[e];
      const int corners = fem::ReferenceElement::get(mesh.element_types[e]).num_primary_nodes();
      int mid = -1;
      if (static_cast<int>(conn.size()) > corners)
        for (int k = 0; k < corners; ++k)
          if (conn[k] == nodes[0] && conn[(k + 1) % corners] == nodes[1]) mid = conn[corners + k];
      if (mid >= 0) {
        facets_.push_back({{nodes[0], mid}, e});
        facets_.push_back({{mid, nodes[1]}, e});
      } else {
        facets_.push_back({{nodes[0], nodes[1]}, e});
      }
    } else {
      facets_.push_back({{nodes[0], nodes[1], nodes[2]}, e});
      if (nodes.size() == 4) facets_.push_back({{nodes[0], nodes[2], nodes[3]}, e});
    }
  }
  extension_begin_ = facets_.size();
  if (clamp_extension) {
    if constexpr (dim == 3) {
      throw InputError(mesh.source, "clamp_extension", "the clamp extension of the thin-structure filter is 2D only");
    } else {
      // chains of clamped exterior segments (both nodes clamped), by shared nodes
      std::map<int, std::vector<std::size_t>> at_node;
      std::vector<std::size_t> clamped;
      for (std::size_t f = 0; f < extension_begin_; ++f)
        if (s.node_clamped(facets_[f].node[0]) && s.node_clamped(facets_[f].node[1])) {
          clamped.push_back(f);
          for (int k = 0; k < 2; ++k) at_node[facets_[f].node[k]].push_back(f);
        }
      std::map<std::size_t, int> chain_of;
      int chains = 0;
      for (std::size_t f : clamped) {
        if (chain_of.count(f)) continue;
        std::vector<std::size_t> stack{f};
        chain_of[f] = chains;
        while (!stack.empty()) {
          const std::size_t g = stack.back();
          stack.pop_back();
          for (int k = 0; k < 2; ++k)
            for (std::size_t h : at_node[facets_[g].node[k]])
              if (!chain_of.count(h)) chain_of[h] = chains, stack.push_back(h);
        }
        ++chains;
      }
      for (int c = 0; c < chains; ++c) {
        // the chain's ends (nodes of one of its segments only), its mean outward normal
        std::map<int, int> degree;
        Vec<2> n = Vec<2>::Zero();
        for (const auto& [f, cc] : chain_of) {
          if (cc != c) continue;
          const Vec<2> a = mesh.nodes[facets_[f].node[0]], b = mesh.nodes[facets_[f].node[1]];
          Vec<2> nf(b[1] - a[1], a[0] - b[0]);
          Vec<2> centre = Vec<2>::Zero();
          for (int node : mesh.element_nodes[facets_[f].element]) centre += mesh.nodes[node];
          centre /= static_cast<double>(mesh.element_nodes[facets_[f].element].size());
          if (nf.dot(a - centre) < 0) nf = -nf;
          n += nf;  // length-weighted
          for (int k = 0; k < 2; ++k) ++degree[facets_[f].node[k]];
        }
        std::vector<int> ends;
        for (const auto& [node, deg] : degree)
          if (deg == 1) ends.push_back(node);
        if (ends.size() != 2 || !(n.norm() > 0)) continue;  // a closed clamp: nothing continues it
        const Vec<2> m = 0.5 * (mesh.nodes[ends[0]] + mesh.nodes[ends[1]]);
        extension_points_.push_back(m);
        extension_points_.push_back(m + r_ * n.normalized());
        const int i = static_cast<int>(mesh.nodes.size() + extension_points_.size()) - 2;
        facets_.push_back({{i, i + 1}, -1});
      }
    }
  }
  h_ = ip.dp();
  a_.resize(facets_.size());
  n_.resize(facets_.size());
  e_.resize(facets_.size());
  update(s);
}

template <int dim> std::array<long, 3> ThinStructureFilter<dim>::cell_index(const Vec<dim>& x) const {
  std::array<long, 3> c{0, 0, 0};
  for (int d = 0; d < dim; ++d) {
    const double v = std::floor((x[d] - origin_[d]) / h_);
    c[d] = v < 0 ? 0 : v >= ncell_[d] ? ncell_[d] - 1 : static_cast<long>(v);
  }
  return c;
}

template <int dim> long ThinStructureFilter<dim>::cell_of(const Vec<dim>& x) const {
  for (int d = 0; d < dim; ++d) {
    const double v = std::floor((x[d] - origin_[d]) / h_);
    if (!(v >= 0 && v < ncell_[d])) return -1;
  }
  const auto c = cell_index(x);
  return (c[2] * ncell_[1] + c[1]) * ncell_[0] + c[0];
}

// Calls f(cell) for every cell the box [lo, hi] overlaps (clamped to the grid).
template <int dim>
template <class F>
void ThinStructureFilter<dim>::for_cells(const Vec<dim>& lo, const Vec<dim>& hi, F&& f) const {
  const auto c0 = cell_index(lo), c1 = cell_index(hi);
  for (long z = c0[2]; z <= c1[2]; ++z)
    for (long y = c0[1]; y <= c1[1]; ++y)
      for (long x = c0[0]; x <= c1[0]; ++x) f((z * ncell_[1] + y) * ncell_[0] + x);
}

// near_cell_: 1 within k = ceil(r_ / h_) cells (per axis) of a cell that lists a facet, so every
// point within r_ of a facet is in a near cell; separable: a running window count along each axis.
// A pair can only cross a facet if both its particles are within r_ of it (|x_a - x_b| < r_), and
// an interface particle is always near: pairs with a particle outside the near cells are kept
// untested, and that is exact.
template <int dim> void ThinStructureFilter<dim>::dilate_near_cells() {
  const long k = static_cast<long>(std::ceil(r_ / h_));
  const long stride[3] = {1, ncell_[0], ncell_[0] * ncell_[1]};
  const long cells = ncell_[0] * ncell_[1] * ncell_[2];
  for (long c = 0; c < cells; ++c) near_cell_[c] = cell_start_[c + 1] > cell_start_[c];
  for (int d = 0; d < dim; ++d) {
    const long m = ncell_[d];
    line_.resize(m + 1);
    for (long c = 0; c < cells; ++c) {
      if ((c / stride[d]) % m != 0) continue;  // c starts a line along axis d
      line_[0] = 0;
      for (long i = 0; i < m; ++i) line_[i + 1] = line_[i] + near_cell_[c + i * stride[d]];
      for (long i = 0; i < m; ++i) {
        const long a = std::max(0L, i - k), b = std::min(m, i + k + 1);
        near_cell_[c + i * stride[d]] = line_[b] > line_[a];
      }
    }
  }
}

template <int dim> void ThinStructureFilter<dim>::update(const fem::Structure<dim>& s) {
  const auto& mesh = s.mesh();
  const Eigen::VectorXd& u = s.displacements();
  x_.resize(mesh.nodes.size() + extension_points_.size());
  for (std::size_t k = 0; k < mesh.nodes.size(); ++k) x_[k] = mesh.nodes[k] + u.template segment<dim>(dim * k);
  std::copy(extension_points_.begin(), extension_points_.end(), x_.begin() + static_cast<long>(mesh.nodes.size()));
  ip_->normals(s, patch_normal_);
  Vec<dim> lo = Vec<dim>::Constant(INFINITY), hi = Vec<dim>::Constant(-INFINITY);
  for (std::size_t f = 0; f < facets_.size(); ++f) {
    const auto& nd = facets_[f].node;
    a_[f] = x_[nd[0]];
    for (int k = 1; k < dim; ++k) e_[f][k - 1] = x_[nd[k]] - a_[f];
    Vec<dim> n;
    if constexpr (dim == 2) n = Vec<2>(e_[f][0][1], -e_[f][0][0]).normalized();
    else n = e_[f][0].cross(e_[f][1]).normalized();
    if (facets_[f].element < 0) {  // a clamp extension: no outside, its normal is not used
      n_[f] = n;
      for (int k = 0; k < dim; ++k) lo = lo.cwiseMin(x_[nd[k]]), hi = hi.cwiseMax(x_[nd[k]]);
      continue;
    }
    Vec<dim> c = Vec<dim>::Zero();  // outward: away from the element's centre
    const auto& conn = mesh.element_nodes[facets_[f].element];
    for (int node : conn) c += x_[node];
    c /= static_cast<double>(conn.size());
    n_[f] = n.dot(a_[f] - c) >= 0 ? n : Vec<dim>(-n);
    for (int k = 0; k < dim; ++k) lo = lo.cwiseMin(x_[nd[k]]), hi = hi.cwiseMax(x_[nd[k]]);
  }
  origin_ = lo - Vec<dim>::Constant(r_ + h_);
  long cells = 1;
  for (int d = 0; d < dim; ++d) {
    ncell_[d] = static_cast<long>((hi[d] - lo[d] + 2 * (r_ + h_)) / h_) + 1;
    cells *= ncell_[d];
  }
  auto facet_box = [&](std::size_t f, auto&& fn) {
    Vec<dim> flo = a_[f], fhi = a_[f];
    for (int k = 1; k < dim; ++k) flo = flo.cwiseMin(a_[f] + e_[f][k - 1]), fhi = fhi.cwiseMax(a_[f] + e_[f][k - 1]);
    for_cells(flo, fhi, fn);
  };
  // counting sort of (cell, facet) entries
  cell_start_.assign(cells + 1, 0);
  for (std::size_t f = 0; f < facets_.size(); ++f) facet_box(f, [&](long c) { ++cell_start_[c + 1]; });
  for (long c = 0; c < cells; ++c) cell_start_[c + 1] += cell_start_[c];
  cell_facets_.resize(cell_start_[cells]);
  cursor_.assign(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t f = 0; f < facets_.size(); ++f)
    facet_box(f, [&](long c) { cell_facets_[cursor_[c]++] = static_cast<std::uint32_t>(f); });
  near_cell_.resize(cells);
  dilate_near_cells();
}

// The barrier facet the segment p -> q crosses first (smallest t; ties: lowest facet index), or
// with `any` the first one found: the facets listed in the cells of the segment's bounding box.
// A facet listed in several of them is tested again, with the same result. Facet parameters get
// a relative slack of 1e-9 so that a segment through a shared edge or vertex (the diagonal of a
// split quadrilateral, a corner node) hits at least one of the facets there.
template <int dim>
typename ThinStructureFilter<dim>::Crossing ThinStructureFilter<dim>::first_crossing(const Vec<dim>& p, const Vec<dim>& q,
                                                                                    bool any, bool extensions) const {
  constexpr double slack = 1e-9;
  Crossing best;
  const Vec<dim> d = q - p;
  bool done = false;
  for_cells(p.cwiseMin(q), p.cwiseMax(q), [&](long c) {
    for (std::uint32_t k = cell_start_[c]; k < cell_start_[c + 1] && !done; ++k) {
      const std::uint32_t f = cell_facets_[k];
      if (!extensions && f >= extension_begin_) continue;
      double t;
      if constexpr (dim == 2) {
        const Vec<2>& e = e_[f][0];
        const double den = cross2<2>(d, e);
        if (std::abs(den) <= 1e-14 * d.norm() * e.norm()) continue;  // parallel (or degenerate)
        const Vec<2> w = a_[f] - p;
        t = cross2<2>(w, e) / den;
        const double s = cross2<2>(w, d) / den;
        if (!(t >= 0 && t <= 1 && s >= -slack && s <= 1 + slack)) continue;
      } else {  // Moller-Trumbore
        const Vec<3>& e1 = e_[f][0];
        const Vec<3>& e2 = e_[f][1];
        const Vec<3> pv = d.cross(e2);
        const double det = e1.dot(pv);
        if (std::abs(det) <= 1e-14 * d.norm() * e1.norm() * e2.norm()) continue;
        const Vec<3> tv = p - a_[f];
        const double s = tv.dot(pv) / det;
        if (!(s >= -slack && s <= 1 + slack)) continue;
        const Vec<3> qv = tv.cross(e1);
        const double v = d.dot(qv) / det;
        if (!(v >= -slack && s + v <= 1 + slack)) continue;
        t = e2.dot(qv) / det;
        if (!(t >= 0 && t <= 1)) continue;
      }
      if (t < best.t || (t == best.t && static_cast<int>(f) < best.facet)) best = {static_cast<int>(f), t};
      done = any;
    }
  });
  return best;
}

template <int dim>
bool ThinStructureFilter<dim>::reaches_side(const Vec<dim>& v, const mps::Particles<dim>& p, std::size_t b) const {
  const Vec<dim>& xb = p.position[b];
  const Crossing c = first_crossing(v, xb, false);
  const Vec<dim> nb = normal_of(b);
  if (c.facet < 0) return true;                                       // v inside the structure too
  if ((xb - v).dot(n_[c.facet]) > 0) return (v - xb).dot(nb) >= 0;    // first crossing is an exit: v inside
  return !opposite_sides(n_[c.facet].dot(nb));
}

template <int dim>
bool ThinStructureFilter<dim>::visible(const mps::Particles<dim>& p, std::size_t a, std::size_t b) const {
  if (a > b) std::swap(a, b);
  const bool oa = own(a), ob = own(b);
  if (!oa && !ob) return first_crossing(p.position[a], p.position[b], true, true).facet < 0;
  auto view = [&](std::size_t i) {
    const auto& q = ip_->particles()[i - first_];
    return Vec<dim>(p.position[i] + (q.depth + 0.5 * ip_->dp()) * normal_of(i));
  };
  if (oa && ob) return reaches_side(view(a), p, b) && reaches_side(view(b), p, a);
  return ob ? reaches_side(p.position[a], p, b) : reaches_side(p.position[b], p, a);
}

template <int dim>
bool ThinStructureFilter<dim>::sees(const mps::Particles<dim>& p, const Vec<dim>& x, std::size_t j) const {
  if (own(j)) return reaches_side(x, p, j);
  const long cx = cell_of(x), cj = cell_of(p.position[j]);
  if (cx < 0 || cj < 0 || !near_cell_[cx] || !near_cell_[cj]) return true;  // as in apply: exact for |x - x_j| < r
  return first_crossing(x, p.position[j], true, true).facet < 0;
}

// Each unordered pair near the barrier is evaluated once (from its lower index, in parallel), the
// invisible ones collected per thread; then they leave both lists (few: only pairs through the
// structure).
template <int dim> void ThinStructureFilter<dim>::apply(const mps::Particles<dim>& p, mps::NeighborSearch<dim>& nb) {
  const std::size_t n = p.size();
  near_.resize(n);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    const long c = cell_of(p.position[i]);
    near_[i] = own(i) || (c >= 0 && near_cell_[c]);
  }
  const int threads = omp_get_max_threads();
  if (static_cast<int>(found_.size()) < threads) found_.resize(threads);
#pragma omp parallel
  {
    auto& found = found_[omp_get_thread_num()];
    found.clear();
#pragma omp for schedule(dynamic, 256)
    for (std::size_t i = 0; i < n; ++i) {
      if (!near_[i]) continue;
      const std::uint32_t* list = nb.neighbors(i);
      for (int k = 0; k < nb.count_large(i); ++k) {
        const std::uint32_t j = list[k];
        if (j > i && near_[j] && !visible(p, i, j))
          found.push_back({static_cast<std::uint32_t>(i), j}), found.push_back({j, static_cast<std::uint32_t>(i)});
      }
    }
  }
  dropped_.clear();
  for (const auto& f : found_) dropped_.insert(dropped_.end(), f.begin(), f.end());
  std::sort(dropped_.begin(), dropped_.end());
  for (std::size_t a = 0; a < dropped_.size();) {
    std::size_t b = a;
    while (b < dropped_.size() && dropped_[b].first == dropped_[a].first) ++b;
    const auto lo = dropped_.begin() + a, hi = dropped_.begin() + b;
    nb.drop_if(dropped_[a].first,
               [&](std::uint32_t j) { return std::binary_search(lo, hi, std::make_pair(dropped_[a].first, j)); });
    a = b;
  }
}

template class ThinStructureFilter<2>;
template class ThinStructureFilter<3>;

}  // namespace mpsfem::coupling
