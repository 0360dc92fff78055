#include "scene/structure_surface.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "fem/reference_element.hpp"

namespace mpsfem::scene {
namespace {

// The faces of a 3D reference element as lists of its local nodes: the planes n . xi = c with n an
// axis or (1, 1, 1) (the tetrahedron's slanted face), at the smallest or largest c over the nodes,
// that hold at least three nodes. For each: the rim in order round it and its centre node, if any.
struct LocalFace {
  std::vector<int> rim;
  int centre = -1;
};

std::vector<LocalFace> local_faces(const fem::ReferenceElement& ref) {
  const Eigen::Vector3d normals[4] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}};
  std::vector<LocalFace> out;
  for (const auto& n : normals) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (int i = 0; i < ref.num_nodes(); ++i) lo = std::min(lo, n.dot(ref.node_local(i))), hi = std::max(hi, n.dot(ref.node_local(i)));
    for (const double c : {lo, hi}) {
      std::vector<int> on;
      for (int i = 0; i < ref.num_nodes(); ++i)
        if (std::abs(n.dot(ref.node_local(i)) - c) < 1e-9) on.push_back(i);
      if (on.size() < 3) continue;
      // order round the face's centroid in two tangent directions of the plane
      Eigen::Vector3d mid = Eigen::Vector3d::Zero();
      for (int i : on) mid += ref.node_local(i);
      mid /= static_cast<double>(on.size());
      const Eigen::Vector3d t1 = n.unitOrthogonal(), t2 = n.normalized().cross(t1);
      LocalFace f;
      std::vector<std::pair<double, int>> around;
      for (int i : on) {
        const Eigen::Vector3d d = ref.node_local(i) - mid;
        if (d.norm() < 1e-9) f.centre = i;
        else around.emplace_back(std::atan2(d.dot(t2), d.dot(t1)), i);
      }
      std::sort(around.begin(), around.end());
      for (const auto& a : around) f.rim.push_back(a.second);
      out.push_back(std::move(f));
    }
  }
  return out;
}

// Distance from p to the triangle abc (closest point: Ericson, Real-Time Collision Detection §5.1.5).
double distance_to_triangle(const Vec<3>& p, const Vec<3>& a, const Vec<3>& b, const Vec<3>& c) {
  const Vec<3> ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return ap.norm();
  const Vec<3> bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return bp.norm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return (p - (a + d1 / (d1 - d3) * ab)).norm();
  const Vec<3> cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return cp.norm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return (p - (a + d2 / (d2 - d6) * ac)).norm();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return (p - (b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b))).norm();
  const double den = 1.0 / (va + vb + vc);
  return (p - (a + ab * (vb * den) + ac * (vc * den))).norm();
}

// Does the ray p + s dir (s > 0) cross the triangle abc (Moller & Trumbore 1997)?
bool ray_crosses(const Vec<3>& p, const Vec<3>& dir, const Vec<3>& a, const Vec<3>& b, const Vec<3>& c) {
  const Vec<3> e1 = b - a, e2 = c - a, h = dir.cross(e2);
  const double det = e1.dot(h);
  if (std::abs(det) < 1e-300) return false;  // parallel
  const double inv = 1.0 / det;
  const Vec<3> s = p - a;
  const double u = inv * s.dot(h);
  if (u < 0 || u > 1) return false;
  const Vec<3> q = s.cross(e1);
  const double v = inv * dir.dot(q);
  if (v < 0 || u + v > 1) return false;
  return inv * e2.dot(q) > 0;
}

}  // namespace

StructureSurface::StructureSurface(const fem::Structure<3>& structure) : structure_(structure) {
  const auto& mesh = structure.mesh();
  std::map<std::vector<int>, std::pair<int, Face>> uses;  // sorted face nodes -> (elements using it, face)
  for (int e = 0; e < mesh.num_elements(); ++e) {
    const auto& conn = mesh.element_nodes[e];
    for (const auto& lf : local_faces(fem::ReferenceElement::get(mesh.element_types[e]))) {
      Face f;
      for (int i : lf.rim) f.rim.push_back(conn[i]);
      if (lf.centre >= 0) f.centre = conn[lf.centre];
      std::vector<int> key = f.rim;
      if (f.centre >= 0) key.push_back(f.centre);
      std::sort(key.begin(), key.end());
      auto& u = uses[key];
      ++u.first;
      u.second = std::move(f);
    }
  }
  for (auto& [key, u] : uses)
    if (u.first == 1) faces_.push_back(std::move(u.second));
  update();
}

std::size_t StructureSurface::triangle_count() const {
  std::size_t n = 0;
  for (const auto& f : faces_) n += f.rim.size();
  return n;
}

void StructureSurface::update() {
  const int n = structure_.num_nodes();
  current_.resize(n);
  for (int i = 0; i < n; ++i) current_[i] = structure_.reference_position(i) + structure_.displacement(i);
  lo_ = hi_ = current_.front();
  for (const auto& x : current_) lo_ = lo_.cwiseMin(x), hi_ = hi_.cwiseMax(x);
  centre_index_.resize(faces_.size());
  for (std::size_t k = 0; k < faces_.size(); ++k) {
    const auto& f = faces_[k];
    if (f.centre >= 0) {
      centre_index_[k] = f.centre;
      continue;
    }
    Vec<3> m = Vec<3>::Zero();
    for (int i : f.rim) m += current_[i];
    centre_index_[k] = static_cast<int>(current_.size());
    current_.push_back(m / static_cast<double>(f.rim.size()));
  }
}

std::optional<double> StructureSurface::depth_inside(const Vec<3>& x) const {
  if ((x.array() < lo_.array()).any() || (x.array() > hi_.array()).any()) return std::nullopt;
  // a direction no lattice or mesh line follows, so the ray does not run along an edge
  static const Vec<3> dir = Vec<3>(0.2630, 0.1687, 0.9500).normalized();
  bool inside = false;
  double depth = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < faces_.size(); ++k) {
    const auto& rim = faces_[k].rim;
    const Vec<3>& c = current_[centre_index_[k]];
    for (std::size_t j = 0; j < rim.size(); ++j) {
      const Vec<3>& a = current_[rim[j]];
      const Vec<3>& b = current_[rim[(j + 1) % rim.size()]];
      if (ray_crosses(x, dir, c, a, b)) inside = !inside;
      depth = std::min(depth, distance_to_triangle(x, c, a, b));
    }
  }
  if (!inside) return std::nullopt;
  return depth;
}

}  // namespace mpsfem::scene
