// The scene's invariant checks on small hand-built states: each is shown to fire on a state that
// breaks its invariant and to stay silent on one that keeps it. Run from the repository root.
#include <gtest/gtest.h>

#include "scene/fluid_inside_structure_check.hpp"
#include "scene/structure_outline.hpp"
#include "scene/structure_surface.hpp"
#include "scene/underpass_check.hpp"

using namespace mpsfem;
using namespace mpsfem::scene;

namespace {

constexpr double width = 0.01, height = 0.04, lc = 0.005;
using Type = mps::ParticleType;

// quad9 block [0, width] x [0, height]: 2 x 8 elements.
fem::Structure<2> block() {
  fem::MeshOptions mo;
  mo.element_size = lc;
  mo.order = 2;
  mo.parameters["Parameters/width"] = width;
  mo.parameters["Parameters/height"] = height;
  return fem::Structure<2>(fem::mesh_from_geo<2>("lib/scene/tests/data/block.geo", mo), fem::StVenantKirchhoff{1e7, 0.4, 1100.0});
}

void translate(fem::Structure<2>& s, const Vec<2>& d) {
  Eigen::VectorXd u(s.num_dofs());
  for (int n = 0; n < s.num_nodes(); ++n) u.segment<2>(2 * n) = d;
  s.set_displacement(u);
}

// The same block in 3D, `depth` deep in y: hex27 (recombined) or tet10 (simplex), 2 x 4 x 8 elements for hexes.
fem::Structure<3> block3d(bool hexahedra) {
  fem::MeshOptions mo;
  mo.element_size = lc;
  mo.order = 2;
  mo.recombine = hexahedra;
  mo.parameters["Parameters/width"] = width;
  mo.parameters["Parameters/depth"] = 0.02;
  mo.parameters["Parameters/height"] = height;
  return fem::Structure<3>(fem::mesh_from_geo<3>("lib/scene/tests/data/block3d.geo", mo), fem::StVenantKirchhoff{1e7, 0.4, 1100.0});
}

}  // namespace

TEST(StructureOutline, KeepsOnlyTheOuterSegmentsAndMeasuresDepth) {
  const auto s = block();
  StructureOutline outline(s);
  // 2 + 2 elements along the bottom and top, 8 + 8 along the sides, 2 segments per quad9 side;
  // the 22 interior element sides are shared and dropped.
  EXPECT_EQ(outline.segment_count(), 40u);
  ASSERT_TRUE(outline.depth_inside({0.004, 0.02}).has_value());
  EXPECT_NEAR(*outline.depth_inside({0.004, 0.02}), 0.004, 1e-12);
  EXPECT_NEAR(*outline.depth_inside({0.005, 0.039}), 0.001, 1e-12);
  EXPECT_FALSE(outline.depth_inside({-0.001, 0.02}).has_value());
  EXPECT_FALSE(outline.depth_inside({0.005, 0.041}).has_value());
}

TEST(FluidInsideStructureCheck, FiresOnAFluidParticleInsideOnly) {
  const auto s = block();
  FluidInsideStructureCheck<2> check(s, "block", 0.25e-3);
  std::vector<Vec<2>> x = {{-0.0005, 0.02}, {0.004, 0.02}, {0.0001, 0.03}};
  std::vector<Type> t = {Type::fluid, Type::wall, Type::fluid};  // a wall particle inside is fine;
  EXPECT_FALSE(check.violation(x, t).has_value());               // 0.1 mm deep is within tolerance
  x.push_back({0.003, 0.01});
  t.push_back(Type::fluid);
  const auto v = check.violation(x, t);
  ASSERT_TRUE(v.has_value());
  EXPECT_NE(v->find("index 3"), std::string::npos) << *v;
  EXPECT_NE(v->find("'block'"), std::string::npos) << *v;
}

TEST(FluidInsideStructureCheck, FollowsTheDeformedConfiguration) {
  auto s = block();
  FluidInsideStructureCheck<2> check(s, "block", 0.25e-3);
  translate(s, {0.02, 0.0});
  // Inside the reference block but outside the moved one: silent; the reverse: fires. A check on
  // the reference configuration would get both wrong.
  EXPECT_FALSE(check.violation({{0.005, 0.02}}, {Type::fluid}).has_value());
  EXPECT_TRUE(check.violation({{0.025, 0.02}}, {Type::fluid}).has_value());
}

TEST(StructureSurface, KeepsOnlyTheOuterFacesAndMeasuresDepth) {
  for (const bool hex : {true, false}) {
    SCOPED_TRACE(hex ? "hex27" : "tet10");
    const auto s = block3d(hex);
    StructureSurface surface(s);
    // hex27: 2 x 4 x 8 elements, outer faces 2 (2 x 4 + 2 x 8 + 4 x 8) = 112, 8 triangles each; the
    // interior faces are shared and dropped
    if (hex) {
      EXPECT_EQ(surface.face_count(), 112u);
      EXPECT_EQ(surface.triangle_count(), 896u);
    }
    ASSERT_TRUE(surface.depth_inside({0.004, 0.01, 0.02}).has_value());
    EXPECT_NEAR(*surface.depth_inside({0.004, 0.01, 0.02}), 0.004, 1e-12);    // nearest: the face x = 0
    EXPECT_NEAR(*surface.depth_inside({0.005, 0.012, 0.039}), 0.001, 1e-12);  // the top
    EXPECT_NEAR(*surface.depth_inside({0.005, 0.0195, 0.02}), 0.0005, 1e-12); // the face y = depth
    EXPECT_FALSE(surface.depth_inside({-0.001, 0.01, 0.02}).has_value());
    EXPECT_FALSE(surface.depth_inside({0.005, 0.01, 0.041}).has_value());
    EXPECT_FALSE(surface.depth_inside({0.005, 0.0201, 0.02}).has_value());
    // a grid of points strictly inside and outside, away from the faces: the even-odd rule holds everywhere
    int wrong = 0;
    for (double x = -0.0013; x < 0.012; x += 0.0011)
      for (double y = -0.0017; y < 0.022; y += 0.0013)
        for (double z = -0.0019; z < 0.042; z += 0.0029) {
          const bool in = x > 0 && x < width && y > 0 && y < 0.02 && z > 0 && z < height;
          wrong += surface.depth_inside({x, y, z}).has_value() != in;
        }
    EXPECT_EQ(wrong, 0);
  }
}

TEST(FluidInsideStructureCheck, FollowsTheDeformedConfigurationIn3D) {
  auto s = block3d(true);
  FluidInsideStructureCheck<3> check(s, "block", 0.25e-3);
  EXPECT_TRUE(check.violation({{0.005, 0.01, 0.02}}, {Type::fluid}).has_value());
  EXPECT_FALSE(check.violation({{0.005, 0.01, 0.02}}, {Type::wall}).has_value());
  Eigen::VectorXd u(s.num_dofs());
  for (int n = 0; n < s.num_nodes(); ++n) u.segment<3>(3 * n) = Vec<3>(0.0, 0.0, 0.05);
  s.set_displacement(u);
  EXPECT_FALSE(check.violation({{0.005, 0.01, 0.02}}, {Type::fluid}).has_value());
  const auto v = check.violation({{0.005, 0.01, 0.07}}, {Type::fluid});
  ASSERT_TRUE(v.has_value());
  EXPECT_NE(v->find("(0.005, 0.01, 0.07)"), std::string::npos) << *v;
}

TEST(UnderpassCheck, FiresWhenParticlesPassTheClosedGateAndNotAfterItOpened) {
  auto s = block();
  const double dp = 1e-3;
  UnderpassCheck<2> check(s, "block", 0.0, dp);
  std::vector<Vec<2>> x = {{-0.001, 0.0005}};
  std::vector<Type> t = {Type::fluid};
  EXPECT_FALSE(check.violation(x, t).has_value());  // the baseline: nothing downstream
  EXPECT_DOUBLE_EQ(check.gap(), 0.0);
  x.push_back({0.012, 0.0005});
  t.push_back(Type::fluid);
  const auto v = check.violation(x, t);
  ASSERT_TRUE(v.has_value());
  EXPECT_NE(v->find("index 1"), std::string::npos) << *v;
  EXPECT_FALSE(check.opened());

  UnderpassCheck<2> lifted(s, "block", 0.0, dp);
  EXPECT_FALSE(lifted.violation({{-0.001, 0.0005}}, {Type::fluid}).has_value());
  translate(s, {0.0, 0.5 * dp});  // still closed: half the opening gap
  EXPECT_TRUE(lifted.violation(x, t).has_value());
  translate(s, {0.005, 0.5 * dp});  // the gate moved downstream past the particle: water follows it
  EXPECT_FALSE(lifted.violation(x, t).has_value());
  translate(s, {0.0, 2.0 * dp});  // open: water may now pass
  EXPECT_FALSE(lifted.violation(x, t).has_value());
  EXPECT_TRUE(lifted.opened());
}
