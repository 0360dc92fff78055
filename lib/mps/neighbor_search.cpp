#include "mps/neighbor_search.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "core/error.hpp"

namespace mpsfem::mps {

template <int dim> std::uint64_t NeighborSearch<dim>::cell_key(const Vec<dim>& x) const {
  std::uint64_t key = 0;
  for (int d = dim - 1; d >= 0; --d) {
    long c = static_cast<long>(std::floor((x[d] - origin_[d]) / cell_));
    c = std::clamp(c, 0L, ncell_[d] - 1);
    key = key * static_cast<std::uint64_t>(ncell_[d]) + static_cast<std::uint64_t>(c);
  }
  return key;
}

// Writes neighbours within r_small to out[0..s) and those in [r_small, r_large) to tail; returns
// the total count (which may exceed capacity_: then nothing beyond capacity_ is written).
template <int dim>
int NeighborSearch<dim>::scan(const std::vector<Vec<dim>>& x, std::size_t i, std::uint32_t* out,
                              std::uint32_t* tail) {
  long c[3] = {0, 0, 0};
  for (int d = 0; d < dim; ++d)
    c[d] = std::clamp(static_cast<long>(std::floor((x[i][d] - origin_[d]) / cell_)), 0L, ncell_[d] - 1);
  int ns = 0, nt = 0;
  const Vec<dim> xi = x[i];
  const long zlo = dim == 3 ? std::max(0L, c[2] - 1) : 0, zhi = dim == 3 ? std::min(ncell_[2] - 1, c[2] + 1) : 0;
  for (long z = zlo; z <= zhi; ++z)
    for (long y = std::max(0L, c[1] - 1); y <= std::min(ncell_[1] - 1, c[1] + 1); ++y) {
      // cells x-1..x+1 of one row are contiguous in the linear index: one range of sorted_
      const long row = (z * ncell_[1] + y) * ncell_[0];
      const long a = row + std::max(0L, c[0] - 1), b = row + std::min(ncell_[0] - 1, c[0] + 1);
      for (std::uint32_t k = cell_start_[a]; k < cell_start_[b + 1]; ++k) {
        const std::uint32_t j = sorted_[k];
        if (j == i) continue;
        const double r2 = (x[j] - xi).squaredNorm();
        if (r2 >= r_large2_) continue;
        if (r2 < r_small2_) {
          if (ns < capacity_) out[ns] = j;
          ++ns;
        } else {
          if (nt < capacity_) tail[nt] = j;
          ++nt;
        }
      }
    }
  n_small_[i] = ns;
  n_large_[i] = ns + nt;
  if (ns + nt <= capacity_) std::copy(tail, tail + nt, out + ns);
  return ns + nt;
}

template <int dim>
void NeighborSearch<dim>::build(const std::vector<Vec<dim>>& x, double r_small, double r_large) {
  const std::size_t n = x.size();
  cell_ = r_large;
  r_small2_ = r_small * r_small;
  r_large2_ = r_large * r_large;
  Vec<dim> lo = Vec<dim>::Constant(1e300), hi = Vec<dim>::Constant(-1e300);
  for (const auto& p : x) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  if (n == 0) lo.setZero(), hi.setZero();
  origin_ = lo;
  long ncells = 1;
  for (int d = 0; d < dim; ++d) {
    const double extent = (hi[d] - lo[d]) / cell_;
    if (!std::isfinite(extent) || extent > 1e7)
      throw NumericalError("neighbour search: particle bounding box is not finite or too large");
    ncell_[d] = static_cast<long>(extent) + 1;
    ncells *= ncell_[d];
  }
  if (ncells > 64 * static_cast<long>(n) + (1L << 20))
    throw NumericalError("neighbour search: " + std::to_string(ncells) + " cells for " + std::to_string(n) +
                         " particles: the particles are spread far beyond their spacing");
  // Counting sort of particles into cells (serial: O(N + cells), a small share of the search).
  cell_of_.resize(n);
  cell_start_.assign(ncells + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    cell_of_[i] = static_cast<std::uint32_t>(cell_key(x[i]));
    ++cell_start_[cell_of_[i] + 1];
  }
  for (long c = 0; c < ncells; ++c) cell_start_[c + 1] += cell_start_[c];
  sorted_.resize(n);
  cursor_.assign(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i) sorted_[cursor_[cell_of_[i]]++] = static_cast<std::uint32_t>(i);
  n_small_.resize(n);
  n_large_.resize(n);
  // Initial guess (grown on overflow): 2D r_e = 4.01 dp has 48 lattice neighbours, 3D 304.
  if (capacity_ == 0) capacity_ = dim == 2 ? 64 : 320;
  for (;;) {
    list_.resize(n * capacity_);
    const int nthreads = omp_get_max_threads();
    if (static_cast<int>(tail_.size()) < nthreads) tail_.resize(nthreads);
    for (auto& t : tail_) t.resize(capacity_);
    int max_count = 0;
#pragma omp parallel for schedule(static) reduction(max : max_count)
    for (std::size_t i = 0; i < n; ++i) {
      const int c = scan(x, i, list_.data() + i * capacity_, tail_[omp_get_thread_num()].data());
      max_count = std::max(max_count, c);
    }
    if (max_count <= capacity_) break;
    capacity_ = max_count + max_count / 4;  // grow and redo (rare: only under strong compression)
  }
  built_ = true;
}

template <int dim>
void NeighborSearch<dim>::build_from(const NeighborSearch& super, const std::vector<Vec<dim>>& x, double r_small,
                                     double r_large) {
  const std::size_t n = x.size();
  if (super.size() != n || !super.built_ || r_large > super.radius())
    throw std::logic_error("NeighborSearch::build_from: the superset is not of these particles or too small");
  cell_ = super.cell_, origin_ = super.origin_;  // cell_key() answers with the superset's grid
  std::copy(std::begin(super.ncell_), std::end(super.ncell_), std::begin(ncell_));
  r_small2_ = r_small * r_small;
  r_large2_ = r_large * r_large;
  capacity_ = super.capacity_;  // a subset: never more neighbours than the superset's
  list_.resize(n * capacity_);
  n_small_.resize(n);
  n_large_.resize(n);
  const int nthreads = omp_get_max_threads();
  if (static_cast<int>(tail_.size()) < nthreads) tail_.resize(nthreads);
  for (auto& t : tail_) t.resize(capacity_);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t* in = super.neighbors(i);
    std::uint32_t* out = list_.data() + i * capacity_;
    std::uint32_t* tail = tail_[omp_get_thread_num()].data();
    const Vec<dim> xi = x[i];
    int ns = 0, nt = 0;
    for (int k = 0; k < super.n_large_[i]; ++k) {
      const std::uint32_t j = in[k];
      const double r2 = (x[j] - xi).squaredNorm();
      if (r2 >= r_large2_) continue;
      if (r2 < r_small2_) out[ns++] = j;
      else tail[nt++] = j;
    }
    std::copy(tail, tail + nt, out + ns);
    n_small_[i] = ns;
    n_large_[i] = ns + nt;
  }
  built_ = true;
}

template <int dim> void NeighborSearch<dim>::archive(StateArchive& a) {
  a.value("cell", cell_);
  a.value("r_small2", r_small2_);
  a.value("r_large2", r_large2_);
  a.value<dim>("origin", origin_);
  std::vector<long> ncell(ncell_, ncell_ + 3);
  a.integers("ncell", ncell);
  a.expect_size("ncell", ncell.size(), 3);
  std::copy(ncell.begin(), ncell.end(), ncell_);
  a.uint32s("cell_start", cell_start_);
  a.uint32s("sorted", sorted_);
  a.uint32s("cell_of", cell_of_);
  a.uint32s("list", list_);
  a.integers("n_small", n_small_);
  a.integers("n_large", n_large_);
  a.value("capacity", capacity_);
  a.value("built", built_);
  if (a.loading()) {
    a.expect_size("n_large", n_large_.size(), n_small_.size());
    a.expect_size("list", list_.size(), n_small_.size() * static_cast<std::size_t>(capacity_));
  }
}

template class NeighborSearch<2>;
template class NeighborSearch<3>;

}  // namespace mpsfem::mps
