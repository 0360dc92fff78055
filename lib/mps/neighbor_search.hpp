#pragma once
// Cell-linked-list neighbour search, O(N): cells of size r_large, a counting sort of particles
// into cells, then each particle scans its 3^dim surrounding cells (OpenMP over particles).
// Result: per particle a padded list of neighbours within r_large (i itself excluded), those
// within r_small first, so that the number-density/gradient operators read only that prefix.
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/state_archive.hpp"
#include "core/vec.hpp"

namespace mpsfem::mps {

template <int dim> class NeighborSearch {
public:
  /// Rebuilds all lists for positions x; r_small <= r_large [m].
  void build(const std::vector<Vec<dim>>& x, double r_small, double r_large);
  /// The same lists from a superset: `super` built with a radius R >= r_large at positions from
  /// which no particle of x has moved by more than (R - r_large) / 2 (the caller checks), so that
  /// every pair now within r_large is in it. Only the distances of listed pairs are computed.
  /// The order within a list is super's (not a fresh build's): sums over neighbours may differ
  /// from build()'s in the last bits.
  void build_from(const NeighborSearch& super, const std::vector<Vec<dim>>& x, double r_small, double r_large);
  double radius() const { return std::sqrt(r_large2_); }

  const std::uint32_t* neighbors(std::size_t i) const { return list_.data() + i * capacity_; }
  int count_small(std::size_t i) const { return n_small_[i]; }  // within r_small
  int count_large(std::size_t i) const { return n_large_[i]; }  // within r_large (includes small)
  std::size_t size() const { return n_large_.size(); }
  bool built() const { return built_; }
  void invalidate() { built_ = false; }

  /// Removes the neighbours j of i with drop(j) true, keeping the order (those within r_small
  /// first). Other particles' lists are untouched: the caller keeps the relation symmetric.
  template <class Drop> void drop_if(std::size_t i, Drop drop) {
    std::uint32_t* list = list_.data() + i * capacity_;
    int kept = 0, kept_small = 0;
    for (int k = 0; k < n_large_[i]; ++k) {
      if (drop(list[k])) continue;
      list[kept++] = list[k];
      if (k < n_small_[i]) ++kept_small;
    }
    n_small_[i] = kept_small;
    n_large_[i] = kept;
  }

  /// The lists and their grid, saved or loaded whole (a restarted run's viscous term reads the
  /// previous step's lists, and a fresh build would order them differently).
  void archive(StateArchive& a);

  /// Linear index of the cell of the last build's grid that contains x (for cache reordering).
  std::uint64_t cell_key(const Vec<dim>& x) const;

private:
  double cell_ = 1, r_small2_ = 0, r_large2_ = 0;
  Vec<dim> origin_;
  long ncell_[3] = {1, 1, 1};
  std::vector<std::uint32_t> cell_start_, sorted_, cell_of_, cursor_;
  std::vector<std::uint32_t> list_;
  std::vector<int> n_small_, n_large_;
  std::vector<std::vector<std::uint32_t>> tail_;  // per-thread buffer for the r_small..r_large part
  int capacity_ = 0;
  bool built_ = false;
  int scan(const std::vector<Vec<dim>>& x, std::size_t i, std::uint32_t* out, std::uint32_t* tail);
};

}  // namespace mpsfem::mps
