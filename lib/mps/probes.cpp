#include "mps/probes.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace mpsfem::mps {

template <int dim>
double water_level_at(const Particles<dim>& p, const Vec<dim>& base, double halfwidth, double max_gap, double dp) {
  std::vector<double> z;  // heights above base of the fluid particles in the strip
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.type[i] != ParticleType::fluid) continue;
    Vec<dim> d = p.position[i] - base;
    const double h = d[dim - 1];
    d[dim - 1] = 0;
    if (d.squaredNorm() < halfwidth * halfwidth) z.push_back(h);
  }
  std::sort(z.begin(), z.end());
  // Runs of particles with vertical gaps <= max_gap are wet segments, each dp/2 thicker than its
  // particle centres at both ends.
  double wet = 0;
  for (std::size_t k = 0; k < z.size();) {
    std::size_t e = k;
    while (e + 1 < z.size() && z[e + 1] - z[e] <= max_gap) ++e;
    wet += z[e] - z[k] + dp;
    k = e + 1;
  }
  return wet;
}

template <int dim> double pressure_at(const Particles<dim>& p, const Vec<dim>& x, const Kernel& w) {
  return pressure_at(p, x, w, [](std::size_t) { return true; });
}

template <int dim> double kinetic_energy(const Particles<dim>& p, double m) {
  double e = 0;
  const std::size_t n = p.size();
#pragma omp parallel for schedule(static) reduction(+ : e)
  for (std::size_t i = 0; i < n; ++i)
    if (p.type[i] == ParticleType::fluid) e += p.velocity[i].squaredNorm();
  return 0.5 * m * e;
}

template <int dim> double potential_energy(const Particles<dim>& p, double m, const Vec<dim>& g) {
  double e = 0;
  const std::size_t n = p.size();
#pragma omp parallel for schedule(static) reduction(+ : e)
  for (std::size_t i = 0; i < n; ++i)
    if (p.type[i] == ParticleType::fluid) e -= g.dot(p.position[i]);
  return m * e;
}

template double water_level_at<2>(const Particles<2>&, const Vec<2>&, double, double, double);
template double water_level_at<3>(const Particles<3>&, const Vec<3>&, double, double, double);
template double pressure_at<2>(const Particles<2>&, const Vec<2>&, const Kernel&);
template double pressure_at<3>(const Particles<3>&, const Vec<3>&, const Kernel&);
template double kinetic_energy<2>(const Particles<2>&, double);
template double kinetic_energy<3>(const Particles<3>&, double);
template double potential_energy<2>(const Particles<2>&, double, const Vec<2>&);
template double potential_energy<3>(const Particles<3>&, double, const Vec<3>&);

}  // namespace mpsfem::mps
