// Box walls with ghost_where_covered: the part of a wetted face that another solid covers is made
// of ghosts (as a tank's walls beyond its cavity), the rest stays wall particles; off, nothing changes.
#include <gtest/gtest.h>

#include "mps/fluid.hpp"
#include "still_water_fixture.hpp"

using namespace mpsfem::mps;
using mpsfem::Vec2;

namespace {
struct Counts {
  int walls = 0, ghosts = 0, walls_below_floor = 0;
};
Counts count(const Fluid<2>& f, int g) {
  Counts c;
  const auto& grp = f.group(g);
  for (std::size_t i = grp.first; i < grp.first + grp.count; ++i) {
    const bool wall = f.types()[i] == ParticleType::wall;
    (wall ? c.walls : c.ghosts)++;
    if (wall && f.positions()[i].y() < 0) ++c.walls_below_floor;
  }
  return c;
}
}  // namespace

TEST(mps_CoveredWalls, AWallLayerBesideAnotherSolidBecomesGhosts) {
  // A floor 3 dp thick (its top face wetted) and a side wall standing on the floor's level and
  // running 3 dp below it, its right face wetted: the side wall's wet layer beside the floor (3
  // particles, y < 0) faces the floor's particles, not water.
  for (const bool covered : {false, true}) {
    Fluid<2> f(test::still_water_parameters());  // dp = 10 mm
    const int floor = f.add_solid_box(Vec2(0.0, -0.03), Vec2(0.3, 0.0), "floor", 1u << 3, covered);  // y+
    const int side = f.add_solid_box(Vec2(-0.03, -0.03), Vec2(0.0, 0.2), "side", 1u << 1, covered);  // x+
    const Counts before = count(f, side), floor_before = count(f, floor);
    EXPECT_EQ(before.walls, 23);  // x = -dp/2, y = -25 mm ... 195 mm
    EXPECT_EQ(before.walls_below_floor, 3);
    const std::size_t retyped = f.apply_covered_faces();
    const Counts after = count(f, side), floor_after = count(f, floor);
    if (!covered) {
      EXPECT_EQ(retyped, 0u);
      EXPECT_EQ(after.walls, before.walls);
    } else {
      EXPECT_EQ(retyped, 3u);
      EXPECT_EQ(after.walls, 20);  // the layer that faces the open side
      EXPECT_EQ(after.walls_below_floor, 0);
      EXPECT_EQ(after.ghosts, before.ghosts + 3);
    }
    EXPECT_EQ(floor_after.walls, floor_before.walls);  // nothing covers the floor's top
    EXPECT_EQ(f.apply_covered_faces(), 0u);            // once
  }
}
