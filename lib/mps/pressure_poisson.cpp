#include "mps/pressure_poisson.hpp"

namespace mpsfem::mps {


template <int dim> void PressurePoisson<dim>::set_unknowns(const Particles<dim>& p, bool walls) {
  particle_.clear();
  unknown_.assign(p.size(), -1);
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.type[i] == ParticleType::fluid || (walls && p.type[i] == ParticleType::wall)) {
      unknown_[i] = static_cast<int>(particle_.size());
      particle_.push_back(static_cast<std::uint32_t>(i));
    }
  sys_.n = static_cast<int>(particle_.size());
  sys_.row_start.assign(sys_.n + 1, 0);
  sys_.rhs.assign(sys_.n, 0.0);
}

template <int dim>
void PressurePoisson<dim>::assemble(const OperatorContext<dim>& c, const Particles<dim>& p,
                                    const Parameters<dim>& prm, double dt, double n0,
                                    const std::vector<Vec<dim>>* body) {
  const int n = sys_.n;
  const auto& type = p.type;
  const auto& surf = p.surface;
  auto is_unknown_col = [&](std::uint32_t j) { return unknown_[j] >= 0 && !surf[j]; };
  const bool mirror_walls = prm.wall_pressure == WallPressure::extrapolated;
  const bool mirror_ghosts = mirror_walls || prm.ghost_neumann;
  // pass 1: row lengths
#pragma omp parallel for schedule(static)
  for (int r = 0; r < n; ++r) {
    const std::uint32_t i = particle_[r];
    int len = 1;
    if (!surf[i]) {
      const std::uint32_t* nb = c.nb.neighbors(i);
      for (int k = 0; k < c.nb.count_large(i); ++k) len += is_unknown_col(nb[k]);
    }
    sys_.row_start[r + 1] = len;
  }
  for (int r = 0; r < n; ++r) sys_.row_start[r + 1] += sys_.row_start[r];
  const std::size_t nnz = sys_.row_start[n];
  if (sys_.col.size() < nnz) sys_.col.resize(nnz + nnz / 8), sys_.val.resize(nnz + nnz / 8);  // grows rarely

  const double a = 2.0 * dim / (c.lambda * c.n0_large);  // eq. 6 coefficient [1/m^2]
  const double rho = prm.density;
  const double diag_shift = rho * prm.compressibility / (dt * dt);
#pragma omp parallel for schedule(static)
  for (int r = 0; r < n; ++r) {
    const std::uint32_t i = particle_[r];
    int* col = sys_.col.data() + sys_.row_start[r];
    double* val = sys_.val.data() + sys_.row_start[r];
    if (surf[i]) {
      col[0] = r, val[0] = 1.0, sys_.rhs[r] = 0.0;
      continue;
    }
    const std::uint32_t* nb = c.nb.neighbors(i);
    int m = 1;
    double diag = diag_shift, neumann = 0;
    double nl = 0;              // the Laplacian number density of i (for ppe_air_neighbours)
    bool near_surface = false;  // a surface particle among i's neighbours
    for (int k = 0; k < c.nb.count_large(i); ++k) {
      const std::uint32_t j = nb[k];
      const Vec<dim> rij = c.x[j] - c.x[i];
      const double wl = c.w_large(rij.norm());
      const double w = a * wl;
      nl += wl;
      near_surface = near_surface || surf[j];
      if (unknown_[j] < 0) {  // ghost, or wall when extrapolated
        // Ghost as a hydrostatic mirror of i: p_j - p_i = rho g.(x_j - x_i), a known term (wall
        // Neumann condition dp/dn = rho g.n). Keeps A symmetric, and a hydrostatic field is an
        // exact discrete solution at the wall layer (without it the wall rows see a one-sided
        // stencil and push the lowest fluid rows into compression).
        // (a dry wall particle, surface-flagged, is air-like: no mirror either)
        if ((type[j] == ParticleType::ghost ? mirror_ghosts : mirror_walls) && !surf[j])
          neumann += w * rho * (body ? (*body)[i] : prm.gravity).dot(rij);
        continue;
      }
      diag += w;  // surface neighbours (p = 0) still count on the diagonal
      if (!surf[j]) col[m] = unknown_[j], val[m] = -w, ++m;
    }
    if (prm.ppe_air_neighbours && type[i] == ParticleType::fluid) {
      // Near a free surface the missing neighbours are air at p = 0 (Dirichlet), not zero flux:
      // their share of n0_lap goes on the diagonal (Parameters::ppe_air_neighbours).
      if (near_surface && nl < c.n0_large) diag += a * (c.n0_large - nl);
    }
    col[0] = r, val[0] = diag;
    // insertion sort by column (lists are nearly sorted because particles are cell-ordered)
    for (int u = 1; u < m; ++u) {
      const int cu = col[u];
      const double vu = val[u];
      int v = u - 1;
      for (; v >= 0 && col[v] > cu; --v) col[v + 1] = col[v], val[v + 1] = val[v];
      col[v + 1] = cu, val[v + 1] = vu;
    }
    auto is_fluid = [&](std::uint32_t j) { return type[j] == ParticleType::fluid; };
    const double div = type[i] == ParticleType::wall && prm.wall_slip_divergence
                           ? wall_slip_divergence(c, i, p.velocity, is_fluid)
                           : divergence(c, i, p.velocity);
    const double dn = (p.number_density[i] - n0) / n0;
    // b = -rhs of eq. 9
    sys_.rhs[r] = -(1.0 - prm.gamma) * rho / dt * div + prm.gamma * rho / (dt * dt) * dn + neumann;
  }
}

template <int dim> void PressurePoisson<dim>::guess_from(const Particles<dim>& p, std::vector<double>& x) const {
  x.resize(sys_.n);
  for (int r = 0; r < sys_.n; ++r) x[r] = p.surface[particle_[r]] ? 0.0 : p.pressure[particle_[r]];
}

template <int dim>
void PressurePoisson<dim>::guess_from_solution(const Particles<dim>& p, const std::vector<double>& previous,
                                               std::vector<double>& x) const {
  if (previous.size() != static_cast<std::size_t>(sys_.n)) return guess_from(p, x);
  x.resize(sys_.n);
  for (int r = 0; r < sys_.n; ++r) x[r] = p.surface[particle_[r]] ? 0.0 : previous[r];
}

template <int dim> void PressurePoisson<dim>::scatter(const std::vector<double>& x, Particles<dim>& p) const {
  for (int r = 0; r < sys_.n; ++r) p.pressure[particle_[r]] = x[r];
}

template class PressurePoisson<2>;
template class PressurePoisson<3>;

}  // namespace mpsfem::mps
