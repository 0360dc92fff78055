// Cell-linked list against brute force on random particles (2D and 3D), both radii.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "mps/neighbor_search.hpp"

using namespace mpsfem::mps;
using mpsfem::Vec;

namespace {
// skin > 0: the lists come from a superset of radius rl + skin built at positions from which x
// has since moved by up to (but less than) skin / 2 per particle (NeighborSearch::build_from).
template <int dim> void compare(int n, double rs, double rl, double skin = 0) {
  std::mt19937 gen(42);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Vec<dim>> x(n);
  for (auto& p : x)
    for (int d = 0; d < dim; ++d) p[d] = u(gen) * (d == 0 ? 1.0 : 0.5);
  NeighborSearch<dim> nb, super;
  if (skin > 0) {
    super.build(x, rs, rl + skin);
    for (auto& p : x) {
      Vec<dim> dir;
      for (int d = 0; d < dim; ++d) dir[d] = u(gen) - 0.5;
      p += 0.499 * skin * u(gen) * dir.normalized();
    }
    nb.build_from(super, x, rs, rl);
  } else {
    nb.build(x, rs, rl);
  }
  int mismatches = 0;
  for (int i = 0; i < n; ++i) {
    std::vector<std::uint32_t> small, large;
    for (int j = 0; j < n; ++j) {
      if (j == i) continue;
      const double r2 = (x[j] - x[i]).squaredNorm();
      if (r2 < rl * rl) large.push_back(j);
      if (r2 < rs * rs) small.push_back(j);
    }
    std::vector<std::uint32_t> got_small(nb.neighbors(i), nb.neighbors(i) + nb.count_small(i));
    std::vector<std::uint32_t> got_large(nb.neighbors(i), nb.neighbors(i) + nb.count_large(i));
    std::sort(got_small.begin(), got_small.end());
    std::sort(got_large.begin(), got_large.end());
    if (got_small != small || got_large != large) ++mismatches;
  }
  EXPECT_EQ(mismatches, 0);
}
}  // namespace

TEST(mps_NeighborSearch, MatchesBruteForce2D) { compare<2>(3000, 0.021, 0.0401); }
// dense enough that the initial list capacity (64 in 2D) overflows and must grow
TEST(mps_NeighborSearch, MatchesBruteForce2DOverflowingCapacity) { compare<2>(3000, 0.04, 0.08); }
TEST(mps_NeighborSearch, MatchesBruteForce3D) { compare<3>(3000, 0.06, 0.11); }
// pairs that came within r_large from beyond it, and pairs that left: the superset holds both
TEST(mps_NeighborSearch, FromASupersetMatchesBruteForce2D) { compare<2>(3000, 0.021, 0.0401, 0.01); }
TEST(mps_NeighborSearch, FromASupersetMatchesBruteForce3D) { compare<3>(3000, 0.06, 0.11, 0.02); }
TEST(mps_NeighborSearch, FromASupersetRefusesATooSmallOne) {
  std::vector<Vec<2>> x = {Vec<2>(0, 0), Vec<2>(0.01, 0)};
  NeighborSearch<2> super, nb;
  super.build(x, 0.02, 0.04);
  EXPECT_THROW(nb.build_from(super, x, 0.02, 0.05), std::logic_error);
  x.push_back(Vec<2>(0.02, 0));
  EXPECT_THROW(nb.build_from(super, x, 0.02, 0.04), std::logic_error);
}
