// Thin structures must not leak (thin_structure_filter.hpp): a 4 mm plate at dp = 1 mm (thinner
// than r_e,lap = 4.01 dp) and at dp = 2 mm (thinner than r_e,lap - dp), with the paper's radii
// 2.1 / 4.01. Each leak check is also run with the filter off, where it must find the leak.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "core/error.hpp"
#include "coupling/fluid_structure_interface.hpp"
#include "coupling_test_meshes.hpp"
#include "mps/fluid.hpp"
#include "mps/kernel.hpp"

using namespace mpsfem;
using namespace mpsfem::coupling;

namespace {

constexpr double T = 0.004;   // plate thickness [m] (the paper's gates and baffles: 4-5 mm)
constexpr double L = 0.06;    // plate length [m]
constexpr double Hw = 0.02;   // water depth on the plate [m]
constexpr double rho = 1000, g = 9.81;

mps::Parameters<2> fluid_parameters(double dp) {
  mps::Parameters<2> prm;
  prm.dp = dp;
  prm.dt_fixed = 1e-4;  // a few steps only: particles move < 1e-6 m
  return prm;           // radii 2.1 / 4.01 dp (Parameters defaults = the paper's)
}

// One plate (whole boundary wetted: both faces and the ends) coupled to a fluid; the plate
// [0, L] x [y0, y0 + thickness].
struct Set {
  fem::Structure<2> s;
  FluidStructureInterface<2> iface;
  mps::Fluid<2> fluid;
  int group;
  Set(double dp, double thickness, bool filter)
      : s(test::plate(0.001, L, thickness)), iface(s, "all", options(dp, filter)), fluid(fluid_parameters(dp)),
        group(iface.attach(fluid, "plate")) {}
  static CouplingOptions options(double dp, bool filter) {
    CouplingOptions o;
    o.particles.dp = dp;
    o.thin_structure_filter = filter;
    return o;
  }
  /// k fluid steps with the interface at the structure's state: as the staggered scheme moves it,
  /// or (subiterated) as a sub-iteration does, through a trial state (here the state itself).
  void steps(int k, bool subiterated = false) {
    for (int i = 0; i < k; ++i) {
      if (subiterated) iface.move_particles_to(s, s.displacements(), s.velocities(), fluid);
      else iface.move_particles(s, fluid);
      fluid.step();
    }
  }
  std::size_t first() const { return fluid.group(group).first; }
  bool is_interface(std::size_t i) const { return i >= first() && i < first() + iface.particles().size(); }
  /// Outward normal of the patch that generated interface particle i.
  Vec2 normal(std::size_t i) const {
    const auto& ip = iface.particles();
    return ip.patches()[ip.particles()[i - first()].patch].normal;
  }
  /// Interface particle of the face with outward normal (0, ny), away from the ends by more than
  /// r_e,lap (there the end face's particles legitimately see both faces).
  bool on_face(std::size_t i, double ny) const {
    if (!is_interface(i) || std::abs(normal(i).y() - ny) > 1e-12) return false;
    const double x = fluid.positions()[i].x(), margin = 5 * fluid.parameters().dp;
    return x > margin && x < L - margin;
  }
};

// Sum of the kernel weights (radius r_e,density, the number density eq. 8) and count of the
// Laplacian pairs (radius r_e,lap) that particle i has with particles for which from(j) holds.
template <class From>
std::pair<double, int> contributions(const mps::Fluid<2>& f, std::size_t i, From from) {
  const auto& nb = f.neighbors();
  const mps::Kernel w{f.parameters().re_density * f.parameters().dp};
  double n = 0;
  int pairs = 0;
  for (int k = 0; k < nb.count_large(i); ++k) {
    const std::uint32_t j = nb.neighbors(i)[k];
    if (!from(j)) continue;
    ++pairs;
    if (k < nb.count_small(i)) n += w((f.positions()[j] - f.positions()[i]).norm());
  }
  return {n, pairs};
}

struct DrySide {
  double number_density = 0;  // from the wet side, summed over the dry face's particles
  int pairs = 0;              // Laplacian pairs with the wet side
  double max_pressure = 0;    // over the dry face's walls and ghosts [Pa]
};

// Water on the top face only: what the bottom (dry) face's wall and ghost particles get from the
// wet side (fluid, and the particles of the top face).
DrySide dry_side(const Set& set) {
  DrySide d;
  const auto& f = set.fluid;
  auto wet = [&](std::uint32_t j) { return f.types()[j] == mps::ParticleType::fluid || set.on_face(j, 1.0); };
  for (std::size_t i = 0; i < f.particles().size(); ++i) {
    if (!set.on_face(i, -1.0)) continue;
    const auto [n, pairs] = contributions(f, i, wet);
    d.number_density += n;
    d.pairs += pairs;
    d.max_pressure = std::max(d.max_pressure, f.pressure()[i]);
  }
  return d;
}

/// Pressures of the top face's wall particles, by x.
std::vector<std::pair<double, double>> top_wall_pressures(const Set& set) {
  std::vector<std::pair<double, double>> out;
  for (std::size_t i = set.first(); i < set.first() + set.iface.particles().wall_count(); ++i)
    if (set.on_face(i, 1.0)) out.push_back({set.fluid.positions()[i].x(), set.fluid.pressure()[i]});
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

// Opposite faces of the 4 mm plate at dp = 1 mm: their layers coincide (bottom ghosts at 1.5 and
// 2.5 mm, top ghosts at 2.5 and 1.5 mm). With separate_sides both faces keep two full ghost
// layers, and each ghost copies its own patch's wall; the nearest wall of a bottom ghost at depth
// 2.5 mm is a top wall (1 mm away vs 2 mm): the nearest-wall rule would mirror the other side.
TEST(couplingThin, OppositeFacesKeepTheirOwnParticles) {
  const double dp = 0.001;
  const fem::Structure<2> s = test::plate(0.001, L, T);
  InterfaceOptions o;
  o.dp = dp;
  const InterfaceParticles<2> ip(s, "all", o);
  const auto b = ip.block();
  ASSERT_EQ(b.source.size(), ip.size());
  int far_source = 0, nearest_other_side = 0;
  for (std::size_t k = ip.wall_count(); k < ip.size(); ++k) {
    const auto& q = ip.particles()[k];
    ASSERT_EQ(b.source[k], q.source);
    const auto& w = ip.particles()[q.source];
    EXPECT_EQ(w.type, mps::ParticleType::wall);
    // the source carries the ghost's own patch (merged corner walls carry two)
    EXPECT_EQ(ip.patches()[q.patch].particle, q.source);
    if ((q.reference - w.reference).norm() > q.depth - w.depth + 1e-12) ++far_source;
    std::size_t nearest = 0;
    double best = INFINITY;
    for (std::size_t j = 0; j < ip.wall_count(); ++j)
      if (double d = (ip.particles()[j].reference - q.reference).norm(); d < best) best = d, nearest = j;
    const auto& nn = ip.patches()[ip.particles()[nearest].patch].normal;
    if (opposite_sides(nn.dot(ip.patches()[q.patch].normal))) ++nearest_other_side;
  }
  EXPECT_EQ(far_source, 0);  // straight faces: the source is straight above, depth - wall depth away
  EXPECT_GT(nearest_other_side, 50);  // ~L/dp ghosts at 2.5 mm on each face
  // per face: (L/dp) walls, 2 (L/dp) ghosts away from the ends
  int top_ghosts = 0, bottom_ghosts = 0;
  for (const auto& q : ip.particles()) {
    if (q.type != mps::ParticleType::ghost || q.reference.x() < 3 * dp || q.reference.x() > L - 3 * dp) continue;
    const double ny = ip.patches()[q.patch].normal.y();
    top_ghosts += ny > 0.5;
    bottom_ghosts += ny < -0.5;
  }
  const int columns = static_cast<int>(std::lround((L - 6 * dp) / dp));
  EXPECT_EQ(top_ghosts, 2 * columns);
  EXPECT_EQ(bottom_ghosts, 2 * columns);
  // the earlier merging: the bottom face loses the candidates that coincide with top ghosts
  o.separate_sides = false;
  const InterfaceParticles<2> merged(s, "all", o);
  EXPECT_LT(merged.ghost_count(), ip.ghost_count());
  EXPECT_TRUE(merged.block().source.empty());
}

// Water on one side of the 4 mm plate (dp = 1 mm, the paper's radii). With the filter the dry
// face's walls and ghosts get no number density and no Laplacian pair from the wet side and no
// pressure; the wet face's walls carry hydrostatic pressure, the same as on a thick plate, where
// no leak is possible. Without the filter the same check finds the leak.
TEST(couplingThin, WaterOnOneSideDoesNotReachTheDryFace) {
  const double dp = 0.001;
  auto run = [&](double thickness, bool filter) {
    auto set = std::make_unique<Set>(dp, thickness, filter);
    set->fluid.add_fluid_box(Vec2(0, thickness), Vec2(L, thickness + Hw));
    set->steps(3);
    return set;
  };
  const auto on = run(T, true), off = run(T, false), thick = run(0.02, true);
  const DrySide d_on = dry_side(*on), d_off = dry_side(*off);
  std::printf("dry face, filter on : n from wet side %.3g, pairs %d, max p %.3g Pa\n", d_on.number_density, d_on.pairs,
              d_on.max_pressure);
  std::printf("dry face, filter off: n from wet side %.3g, pairs %d, max p %.3g Pa\n", d_off.number_density,
              d_off.pairs, d_off.max_pressure);
  EXPECT_EQ(d_on.number_density, 0.0);
  EXPECT_EQ(d_on.pairs, 0);
  // (with the nearest-wall ghost rule instead of BoundaryBlock::source this fails: the bottom
  // ghosts at 2.5 mm copy the top walls, max p = 176 Pa, measured)
  EXPECT_EQ(d_on.max_pressure, 0.0);
  EXPECT_GT(d_off.number_density, 0.0);  // the leak exists without the filter
  EXPECT_GT(d_off.pairs, 0);
  // (the dry walls are free-surface particles, p = 0, and the earlier merging left the bottom face
  // only its 1.5 mm ghosts, which copy the bottom walls: no dry-side pressure without the filter
  // either, in this set-up; the merged-away 2.5 mm ghosts are the top face's)
  // wet face: hydrostatic order, and the thick plate's pressures
  const auto p_thin = top_wall_pressures(*on), p_thick = top_wall_pressures(*thick);
  ASSERT_EQ(p_thin.size(), p_thick.size());
  const double p_hyd = rho * g * (Hw + 0.5 * dp);  // at the wall layer, dp/2 below the surface
  double worst_hyd = 0, worst_thick = 0;
  for (std::size_t k = 0; k < p_thin.size(); ++k) {
    const double x = p_thin[k].first;
    if (x < L / 2 - Hw / 2 || x > L / 2 + Hw / 2) continue;  // mid-span, away from the slumping ends
    worst_hyd = std::max(worst_hyd, std::abs(p_thin[k].second / p_hyd - 1));
    worst_thick = std::max(worst_thick, std::abs(p_thin[k].second - p_thick[k].second) / p_hyd);
  }
  std::printf("wet face mid-span: max |p/p_hyd - 1| = %.3g, max |p_thin - p_thick|/p_hyd = %.3g\n", worst_hyd,
              worst_thick);
  // why 0.5: "hydrostatic order"; at step 3 of a column released at rest the wall pressure is
  // still in its start-up transient (measured 0.22, the same on the thick plate)
  EXPECT_LT(worst_hyd, 0.5);
  // why 1e-3: the two set-ups differ only at the plate ends (end faces 4 vs 20 mm high), whose
  // effect on the mid-span pressure decays over the water depth; PPE tolerance 1e-8 (measured 1.6e-5)
  EXPECT_LT(worst_thick, 1e-3);
}

// dp = 2 mm: the 4 mm plate is thinner than r_e,lap - dp = 6.02 mm, so the first fluid rows on the
// two sides (1 mm from each face, 6 mm apart) are within r_e,lap = 8.02 mm of each other. Water on both
// sides at different levels: with the filter no pair of the lists joins the two sides (fluid or
// face particles); without it there are such pairs. The filtered lists stay symmetric. The
// barrier follows the FE state: with the plate displaced by 10 mm (more than its thickness, so a
// barrier left at the reference position would lie inside the lower water) nothing crosses either,
// also when the interface is moved the sub-iterations' way (move_particles_to: its barrier was
// once left at the reference position: the displaced plate then had 3628 pairs across).
TEST(couplingThin, NoPairAcrossAPlateThinnerThanTheLaplacianRadius) {
  const double dp = 0.002;
  struct Variant {
    bool filter;
    double shift;      // rigid displacement of the plate along y [m]
    bool subiterated;  // interface moved by move_particles_to
  };
  for (const Variant v : {Variant{true, 0.0, false}, Variant{false, 0.0, false}, Variant{true, 0.01, false},
                          Variant{true, 0.01, true}}) {
    const bool filter = v.filter;
    Set set(dp, T, filter);
    Eigen::VectorXd u = Eigen::VectorXd::Zero(set.s.num_dofs());
    for (int n = 0; n < set.s.num_nodes(); ++n) u[2 * n + 1] = v.shift;
    set.s.set_displacement(u);
    set.fluid.add_fluid_box(Vec2(0, T + v.shift), Vec2(L, T + v.shift + 0.02));  // above: 20 mm
    set.fluid.add_fluid_box(Vec2(0, v.shift - 0.012), Vec2(L, v.shift));       // below: 12 mm
    set.steps(2, v.subiterated);
    const auto& f = set.fluid;
    const auto& nb = f.neighbors();
    auto side = [&](std::uint32_t i) {  // +1 above, -1 below, 0: end region / end face
      if (f.types()[i] == mps::ParticleType::fluid) {
        const Vec2 x = f.positions()[i];
        if (x.x() < 5 * dp || x.x() > L - 5 * dp) return 0;
        return x.y() > 0.5 * T + v.shift ? 1 : -1;
      }
      if (set.on_face(i, 1.0)) return 1;
      if (set.on_face(i, -1.0)) return -1;
      return 0;
    };
    int across_fluid = 0, across_any = 0, asymmetric = 0;
    for (std::size_t i = 0; i < f.particles().size(); ++i) {
      const int si = side(i);
      for (int k = 0; k < nb.count_large(i); ++k) {
        const std::uint32_t j = nb.neighbors(i)[k];
        if (si * side(j) < 0) {
          ++across_any;
          across_fluid += f.types()[i] == mps::ParticleType::fluid && f.types()[j] == mps::ParticleType::fluid;
        }
        bool back = false;
        for (int m = 0; m < nb.count_large(j) && !back; ++m) back = nb.neighbors(j)[m] == i;
        asymmetric += !back;
      }
    }
    std::printf("filter %s, plate shifted %g m%s: fluid-fluid pairs across %d, all pairs across %d, asymmetric %d\n",
                filter ? "on " : "off", v.shift, v.subiterated ? " (sub-iteration)" : "", across_fluid, across_any,
                asymmetric);
    EXPECT_EQ(asymmetric, 0);
    if (filter) {
      EXPECT_EQ(across_any, 0);
    } else {
      EXPECT_GT(across_fluid, 0);  // the leak exists without the filter
    }
  }
}

// 3D (hex27 mesh, barrier = triangles of the exterior quad faces): a 4 mm plate at dp = 2 mm, wetted
// on its top face only, water above and below. No pair joins the water below to the water or the
// interface particles above; without the filter there are such pairs.
TEST(couplingThin, NoPairAcrossAThinPlate3D) {
  const double dp = 0.002, a = 0.03;
  fem::MeshOptions mo;
  mo.element_size = 0.002;
  mo.order = 2;
  mo.recombine = true;
  mo.parameters["Parameters/a"] = a;
  mo.parameters["Parameters/b"] = a;
  mo.parameters["Parameters/c"] = T;
  const fem::Structure<3> s(fem::mesh_from_geo<3>(test::box_geo, mo), fem::StVenantKirchhoff{1e7, 0.3, 1000.0});
  for (bool filter : {true, false}) {
    CouplingOptions o;
    o.particles.dp = dp;
    o.thin_structure_filter = filter;
    FluidStructureInterface<3> iface(s, "top", o);
    mps::Parameters<3> prm;
    prm.dp = dp;
    prm.dt_fixed = 1e-4;
    mps::Fluid<3> fluid(prm);
    const int g = iface.attach(fluid, "plate");
    fluid.add_fluid_box(Vec3(0, 0, T), Vec3(a, a, T + 0.01));
    fluid.add_fluid_box(Vec3(0, 0, -0.006), Vec3(a, a, 0));
    iface.move_particles(s, fluid);
    fluid.step();
    const auto& nb = fluid.neighbors();
    const std::size_t first = fluid.group(g).first, last = first + fluid.group(g).count;
    auto below = [&](std::uint32_t i) { return fluid.types()[i] == mps::ParticleType::fluid && fluid.positions()[i].z() < 0; };
    auto above = [&](std::uint32_t i) {
      return (i >= first && i < last) || (fluid.types()[i] == mps::ParticleType::fluid && fluid.positions()[i].z() > T);
    };
    int across = 0;
    for (std::size_t i = 0; i < fluid.particles().size(); ++i) {
      if (!below(i)) continue;
      // away from the plate's edges (there the water wraps around legitimately)
      const Vec3 x = fluid.positions()[i];
      if (x.x() < 5 * dp || x.x() > a - 5 * dp || x.y() < 5 * dp || x.y() > a - 5 * dp) continue;
      for (int k = 0; k < nb.count_large(i); ++k) across += above(nb.neighbors(i)[k]);
    }
    std::printf("3D, filter %s: pairs across the plate %d (barrier facets %zu)\n", filter ? "on " : "off", across,
                iface.filter() ? iface.filter()->barrier_facets() : std::size_t{0});
    if (filter) {
      EXPECT_EQ(across, 0);
    } else {
      EXPECT_GT(across, 0);  // the leak exists without the filter
    }
  }
}

// BoundaryBlock::source is checked when the block is added: one entry per particle, a ghost
// names a wall particle of the block, a wall has -1.
TEST(couplingThin, GhostSourcesAreChecked) {
  mps::BoundaryBlock<2> b;
  b.position = {Vec2(0, 0), Vec2(0, -0.001)};
  b.type = {mps::ParticleType::wall, mps::ParticleType::ghost};
  mps::Fluid<2> fluid(fluid_parameters(0.001));
  b.source = {-1, 0};
  EXPECT_NO_THROW(fluid.add_boundary(b, "ok"));
  for (const std::vector<std::int32_t>& bad : {std::vector<std::int32_t>{-1}, {-1, 1}, {-1, 2}, {0, 0}}) {
    b.source = bad;
    EXPECT_THROW(fluid.add_boundary(b, "bad"), InputError);
  }
}

// A pressure sensor (Fluid::pressure_at, radius r_e,density = 4.2 mm at dp = 2 mm) half a spacing
// below the dry face of the 4 mm plate reaches the wet face's walls (4 mm away) by distance; with
// the filter it reads only what a fluid particle there could see: 0 (without: 2.9 Pa, measured
// after 10 steps). One above the wet face reads the water's pressure either way.
TEST(couplingThin, ProbeOnTheDrySideReadsNoWetPressure) {
  const double dp = 0.002;
  for (bool filter : {true, false}) {
    Set set(dp, T, filter);
    set.fluid.add_fluid_box(Vec2(0, T), Vec2(L, T + Hw));
    set.steps(10);  // at 2 steps the top walls of the unfiltered set-up are still at 0 Pa
    const double dry = set.fluid.pressure_at(Vec2(L / 2, -0.5 * dp));
    const double wet = set.fluid.pressure_at(Vec2(L / 2, T + 0.5 * dp));
    double pw = 0;
    const auto tw = top_wall_pressures(set);
    for (const auto& [x, p] : tw) pw += p / tw.size();
    std::printf("filter %s: probe below the plate %.3g Pa, above %.3g Pa, mean top wall %.3g Pa\n", filter ? "on " : "off", dry, wet, pw);
    EXPECT_GT(wet, 0.0);
    if (filter) {
      EXPECT_EQ(dry, 0.0);
    } else {
      EXPECT_GT(dry, 0.0);  // the leak exists without the filter
    }
  }
}

// The clamp extension: a plate clamped at its left end to a rigid wall, water above and below it.
// The wall's particles beyond the clamp (x < 0) see both sides round the plate's corners (a pair
// from a wall particle above the plate's mid-plane to water below it passes under the corner at
// (0, 0)); through them the two sides would meet (liao_2d: the floor under its plate). With the
// extension, no wall particle sees the water of the other half; each still sees its own half's.
TEST(couplingThin, TheClampExtensionKeepsTheSupportsHalvesApart) {
  const double dp = 0.002;
  for (const bool extension : {false, true}) {
    fem::Structure<2> s = test::plate(0.001, L, T);
    s.prescribe_displacement("left", [](const Vec2&) { return Vec2(0, 0); });  // the clamp
    CouplingOptions o = Set::options(dp, true);
    o.clamp_extension = extension;
    FluidStructureInterface<2> iface(s, "gate", o);  // bottom, free end, top: the clamped end is not wetted
    mps::Fluid<2> fluid(fluid_parameters(dp));
    const int wall = fluid.add_solid_box(Vec2(-3 * dp, -0.012), Vec2(0, T + 0.02), "wall");
    iface.attach(fluid, "plate");
    fluid.add_fluid_box(Vec2(0, T), Vec2(L, T + 0.02));  // above
    fluid.add_fluid_box(Vec2(0, -0.012), Vec2(L, 0));    // below
    iface.move_particles(s, fluid);
    fluid.step();
    ASSERT_EQ(iface.filter()->clamp_extensions(), extension ? 1u : 0u);
    const auto& g = fluid.group(wall);
    const auto& nb = fluid.neighbors();
    int across = 0, own_side = 0;
    for (std::size_t i = g.first; i < g.first + g.count; ++i) {
      const double yi = fluid.positions()[i].y();
      for (int k = 0; k < nb.count_large(i); ++k) {
        const std::uint32_t j = nb.neighbors(i)[k];
        if (fluid.types()[j] != mps::ParticleType::fluid) continue;
        const double yj = fluid.positions()[j].y();
        const bool other = (yi > 0.5 * T && yj < 0) || (yi < 0.5 * T && yj > T);
        across += other;
        own_side += !other;
      }
    }
    std::printf("clamp extension %s: wall-fluid pairs across the mid-plane %d, on the own side %d\n",
                extension ? "on " : "off", across, own_side);
    if (extension) EXPECT_EQ(across, 0);
    else EXPECT_GT(across, 0);  // the leak exists without it
    EXPECT_GT(own_side, 100);   // the wall keeps its water
  }
}
