// Symmetry (roller) supports: one displacement component held at zero on a plane face. A graded
// hex27 box on three rollers under a uniform end traction is in homogeneous uniaxial stress; with
// both y faces held it is in plane strain. Both have closed-form St. Venant-Kirchhoff answers.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "core/error.hpp"
#include "fem/structure.hpp"

using namespace mpsfem;
using namespace mpsfem::fem;

namespace {

const std::string box_geo = "lib/fem/tests/data/box.geo";
const double E = 2.0e6, nu = 0.3, a = 1.0, b = 0.5, c = 0.4;
const double lambda = E * nu / ((1 + nu) * (1 - 2 * nu)), mu = E / (2 * (1 + nu));

Structure<3> box(std::vector<SymmetryPlane> planes) {
  MeshOptions mo;
  mo.element_size = 0.25;
  mo.order = 2;
  mo.recombine = true;
  Mesh<3> mesh = mesh_from_geo<3>(box_geo, mo);
  EXPECT_EQ(mesh.element_types.front(), 12);  // hex27
  StructureOptions<3> so;
  so.residual_tolerance = 1e-12;
  so.symmetry_planes = std::move(planes);
  return Structure<3>(std::move(mesh), StVenantKirchhoff{E, nu, 1000.0}, so);
}

// Root of an increasing f on [lo, hi] by bisection (to round-off).
double solve(const std::function<double(double)>& f, double lo, double hi) {
  for (int i = 0; i < 200; ++i) (f(0.5 * (lo + hi)) < 0 ? lo : hi) = 0.5 * (lo + hi);
  return 0.5 * (lo + hi);
}

// Pulls face x1 with the dead nominal traction t and returns the static state.
void pull(Structure<3>& s, double t) {
  s.set_external_forces(s.nodal_forces_from_traction("x1", Vec3(t, 0, 0)));
  s.solve_static(2);
}

void expect_homogeneous(const Structure<3>& s, const Vec3& stretch) {
  for (int n = 0; n < s.num_nodes(); ++n) {
    const Vec3 X = s.reference_position(n);
    const Vec3 exact = (stretch - Vec3::Ones()).cwiseProduct(X);
    // Newton to 1e-12 of forces ~ E * strain: displacements exact to round-off
    EXPECT_NEAR((s.displacement(n) - exact).norm(), 0.0, 1e-11) << "node " << n;
  }
}

}  // namespace

// Rollers on x0 (x), y0 (y), z0 (z): the classical minimal support of a bar in tension. S11 = E E11,
// E22 = E33 = -nu E11 (Green strains), and the nominal traction t = lambda1 S11.
TEST(FemSymmetry, ThreeRollersGiveTheUniaxialAnswer) {
  Structure<3> s = box({{"x0", 0}, {"y0", 1}, {"z0", 2}});
  const double t = 4.0e4;  // 2 % strain: the stretch's nonlinearity is 100x the tolerance
  pull(s, t);
  const double E11 = solve([&](double e) { return std::sqrt(1 + 2 * e) * E * e - t; }, 0.0, 0.1);
  const double l1 = std::sqrt(1 + 2 * E11), l2 = std::sqrt(1 - 2 * nu * E11);
  expect_homogeneous(s, Vec3(l1, l2, l2));
  // the rollers hold only their component: the y0 face contracts in z, the x0 face in y
  EXPECT_LT(s.num_free_dofs(), 3 * s.num_nodes());
}

// Both y faces held as well: plane strain in x-z. E22 = 0, S33 = 0 gives E33 = -lambda E11 / (lambda
// + 2 mu) and S11 = E/(1 - nu^2) E11; the y faces carry S22 = nu S11 (reference area a c each).
TEST(FemSymmetry, HeldSidesGiveThePlaneStrainAnswer) {
  Structure<3> s = box({{"x0", 0}, {"y0", 1}, {"y1", 1}, {"z0", 2}});
  const double t = 4.0e4;
  pull(s, t);
  const double Ep = E / (1 - nu * nu);
  const double E11 = solve([&](double e) { return std::sqrt(1 + 2 * e) * Ep * e - t; }, 0.0, 0.1);
  const double E33 = -lambda * E11 / (lambda + 2 * mu);
  expect_homogeneous(s, Vec3(std::sqrt(1 + 2 * E11), 1.0, std::sqrt(1 + 2 * E33)));
  const double S22 = lambda * (E11 + E33);
  const Eigen::VectorXd reaction = s.internal_force() - s.external_force();
  double on_y1 = 0;
  for (int n : s.mesh().node_groups.at("y1")) on_y1 += reaction[3 * n + 1];
  EXPECT_NEAR(on_y1, S22 * a * c, 1e-9 * S22 * a * c);
}

TEST(FemSymmetry, RejectsWhatIsNoSymmetryPlane) {
  auto problem = [](const SymmetryPlane& p) {
    try {
      box({p});
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(problem({"nope", 1}).find("no physical group named 'nope'"), std::string::npos);
  EXPECT_NE(problem({"x0", 1}).find("a facet of 'x0' is not normal to y"), std::string::npos);
  EXPECT_NE(problem({"body", 0}).find("has no 2D boundary facets"), std::string::npos);
  EXPECT_NE(problem({"x0", 3}).find("does not exist in 3D"), std::string::npos);
  EXPECT_EQ(problem({"x0", 0}), "");
}
