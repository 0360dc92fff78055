#pragma once
// MPS particle-interaction models at one particle i (eqs. 4-8 and 10), over the neighbour lists
// of a NeighborSearch. Header-only so the solver's loops inline them. `use(j)` selects which
// neighbours take part (e.g. skip ghosts in the PPE Laplacian).
//
// On a perfect interior lattice (the reference state) the odd lattice moments vanish and the
// second moments are isotropic (sum_j W r_a r_b / r^2 = n0/D delta_ab), hence:
//  - gradient (any of the forms) and divergence are exact for linear AND quadratic fields
//    (the quadratic term contributes third moments, which vanish);
//  - the Laplacian is exact for quadratic fields: sum_j (phi_j - phi_i) W = 1/2 tr(H) sum W r^2 / D,
//    and lambda (eq. 7) is defined as exactly sum W r^2 / n0, so 2D/(n0 lambda) cancels it.
// Errors appear with cubic (gradient) or quartic (Laplacian) terms, or a disordered lattice.
#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

#include <Eigen/LU>

#include "core/vec.hpp"
#include "mps/kernel.hpp"
#include "mps/neighbor_search.hpp"
#include "mps/parameters.hpp"

namespace mpsfem::mps {

template <int dim> struct OperatorContext {
  const std::vector<Vec<dim>>& x;   // positions [m]
  const NeighborSearch<dim>& nb;    // built with (re_density, re_laplacian)
  Kernel w_small, w_large;          // r_e for density/gradient, r_e for Laplacian
  double n0_small, n0_large;        // n0 at each radius [-]
  double lambda;                    // eq. 7 [m^2]
};

struct AllNeighbors {
  bool operator()(std::uint32_t) const { return true; }
};

/// Eq. 8: particle number density (radius r_e,density).
template <int dim, class Use = AllNeighbors>
double number_density(const OperatorContext<dim>& c, std::size_t i, Use use = {}) {
  const std::uint32_t* nb = c.nb.neighbors(i);
  double n = 0;
  for (int k = 0; k < c.nb.count_small(i); ++k)
    if (use(nb[k])) n += c.w_small((c.x[nb[k]] - c.x[i]).norm());
  return n;
}

/// Eq. 10: asymmetry of the neighbour arrangement (radius r_e,density) [-].
template <int dim, class Use = AllNeighbors>
Vec<dim> asymmetry(const OperatorContext<dim>& c, std::size_t i, Use use = {}) {
  const std::uint32_t* nb = c.nb.neighbors(i);
  Vec<dim> F = Vec<dim>::Zero();
  for (int k = 0; k < c.nb.count_small(i); ++k) {
    if (!use(nb[k])) continue;
    const Vec<dim> r = c.x[i] - c.x[nb[k]];
    const double d = r.norm();
    F += r / d * c.w_small(d);
  }
  return (dim / c.n0_small) * F;
}

/// Eq. 4 (GradientForm::paper_sum) or Koshizuka's (phi_j - phi_min) form, radius r_e,density.
/// phi_min is the minimum over i and its selected neighbours.
template <int dim, class Field, class Use = AllNeighbors>
Vec<dim> gradient(const OperatorContext<dim>& c, std::size_t i, const Field& phi, GradientForm form,
                  Use use = {}) {
  const std::uint32_t* nb = c.nb.neighbors(i);
  const int m = c.nb.count_small(i);
  double base = -phi[i];  // paper form: phi_j + phi_i
  if (form == GradientForm::minimum_pressure) {
    double pmin = phi[i];
    for (int k = 0; k < m; ++k)
      if (use(nb[k])) pmin = std::min(pmin, static_cast<double>(phi[nb[k]]));
    base = pmin;
  }
  Vec<dim> g = Vec<dim>::Zero();
  for (int k = 0; k < m; ++k) {
    const std::uint32_t j = nb[k];
    if (!use(j)) continue;
    const Vec<dim> r = c.x[j] - c.x[i];
    const double r2 = r.squaredNorm();
    g += (phi[j] - base) / r2 * c.w_small(std::sqrt(r2)) * r;
  }
  return (dim / c.n0_small) * g;
}

/// Corrective matrix of Khayyer & Gotoh (2011) / Randles & Libersky (1996) at particle i:
/// C_i = [(D/n0) sum_j W r_ij (x) r_ij / r_ij^2]^-1 over the selected neighbours (radius
/// r_e,density). On a full lattice C_i = I; with a truncated neighbourhood (free surface, wall
/// corners) it restores first-order consistency of the gradient. Returns false (C untouched) if
/// the moment matrix is singular or badly conditioned (isolated or collinear neighbours).
template <int dim, class Use = AllNeighbors>
bool gradient_correction_matrix(const OperatorContext<dim>& c, std::size_t i, Mat<dim>& C, Use use = {}) {
  const std::uint32_t* nb = c.nb.neighbors(i);
  Mat<dim> M = Mat<dim>::Zero();
  for (int k = 0; k < c.nb.count_small(i); ++k) {
    const std::uint32_t j = nb[k];
    if (!use(j)) continue;
    const Vec<dim> r = c.x[j] - c.x[i];
    const double r2 = r.squaredNorm();
    M += (c.w_small(std::sqrt(r2)) / r2) * (r * r.transpose());
  }
  M *= dim / c.n0_small;
  // a full lattice gives M = I; below ~0.2 of it in some direction the inverse amplifies noise
  const double det = M.determinant(), tr = M.trace();
  if (!(det > 0) || det < std::pow(0.2 * tr / dim, dim)) return false;
  C = M.inverse();
  return true;
}

/// Eq. 4 with (phi_j - phi_i): the difference form. Times the corrective matrix
/// (gradient_correction_matrix) it is the first-order consistent gradient of
/// Parameters::consistent_gradient; alone, the tests' reference of what the lattice does to the
/// other two forms.
template <int dim, class Field, class Use = AllNeighbors>
Vec<dim> gradient_difference(const OperatorContext<dim>& c, std::size_t i, const Field& phi, Use use = {}) {
  const std::uint32_t* nb = c.nb.neighbors(i);
  Vec<dim> g = Vec<dim>::Zero();
  for (int k = 0; k < c.nb.count_small(i); ++k) {
    if (!use(nb[k])) continue;
    const Vec<dim> r = c.x[nb[k]] - c.x[i];
    const double r2 = r.squaredNorm();
    g += (phi[nb[k]] - phi[i]) / r2 * c.w_small(std::sqrt(r2)) * r;
  }
  return (dim / c.n0_small) * g;
}

/// Dynamic stabilisation after Tsuruta, Khayyer & Gotoh (2013): every pair closer than d_min
/// gets the pressure-like repulsion dp_ij = rho/2 ((d_min - r_ij) / dt)^2 (the relative speed
/// that would restore d_min in one step), added to the pressure gradient in the eq. 4 pair form:
/// returns (D/n0) sum_j dp_ij / r_ij^2 W_ij r_ij [Pa/m]. With d_min = dp it is inactive on the
/// rest lattice and vanishes quadratically at the threshold: it adds no stiffness to the rest
/// state, only resistance to pairs compressed below the initial spacing.
template <int dim>
Vec<dim> dynamic_stabilisation(const OperatorContext<dim>& c, std::size_t i, double rho, double d_min, double dt) {
  const std::uint32_t* nb = c.nb.neighbors(i);
  Vec<dim> g = Vec<dim>::Zero();
  for (int k = 0; k < c.nb.count_small(i); ++k) {
    const Vec<dim> r = c.x[nb[k]] - c.x[i];
    const double d = r.norm();
    if (d >= d_min || d == 0) continue;
    const double du = (d_min - d) / dt;
    g += (0.5 * rho * du * du / (d * d) * c.w_small(d)) * r;
  }
  return (dim / c.n0_small) * g;
}

/// Eq. 5: divergence of a vector field (radius r_e,density).
template <int dim, class Field, class Use = AllNeighbors>
double divergence(const OperatorContext<dim>& c, std::size_t i, const Field& u, Use use = {}) {
  const std::uint32_t* nb = c.nb.neighbors(i);
  double s = 0;
  for (int k = 0; k < c.nb.count_small(i); ++k) {
    const std::uint32_t j = nb[k];
    if (!use(j)) continue;
    const Vec<dim> r = c.x[j] - c.x[i];
    const double r2 = r.squaredNorm();
    s += (u[j] - u[i]).dot(r) / r2 * c.w_small(std::sqrt(r2));
  }
  return dim / c.n0_small * s;
}

/// Eq. 5 at a wall particle i with free slip: the wall seen as moving with u_i plus the tangential
/// part of the fluid's slip over it, slip = ubar - u_i: ubar is kernel-weighted over the fluid
/// neighbours (`fluid(j)`), the normal n over the solid's own neighbours (pointing away from them:
/// exact on a straight wall lattice, whatever the fluid's arrangement). Sums over fluid neighbours
/// only (the wall's own particles move with it).
template <int dim, class Field, class IsFluid>
double wall_slip_divergence(const OperatorContext<dim>& c, std::size_t i, const Field& u, IsFluid fluid) {
  const std::uint32_t* nb = c.nb.neighbors(i);
  const int m = c.nb.count_small(i);
  Vec<dim> nrm = Vec<dim>::Zero(), ubar = Vec<dim>::Zero();
  double sw = 0;
  for (int k = 0; k < m; ++k) {
    const std::uint32_t j = nb[k];
    const Vec<dim> r = c.x[j] - c.x[i];
    const double w = c.w_small(r.norm());
    if (fluid(j)) ubar += w * u[j], sw += w;
    else nrm -= w * r;
  }
  if (!(sw > 0)) return 0.0;  // no fluid around: no flux
  if (!(nrm.squaredNorm() > 0)) return divergence(c, i, u, fluid);  // no solid around i to orient it
  nrm.normalize();
  const Vec<dim> slip = ubar / sw - u[i];
  const Vec<dim> ui = u[i] + slip - slip.dot(nrm) * nrm;
  double s = 0;
  for (int k = 0; k < m; ++k) {
    const std::uint32_t j = nb[k];
    if (!fluid(j)) continue;
    const Vec<dim> r = c.x[j] - c.x[i];
    const double r2 = r.squaredNorm();
    s += (u[j] - ui).dot(r) / r2 * c.w_small(std::sqrt(r2));
  }
  return dim / c.n0_small * s;
}

/// Friction velocity u_tau of the smooth-wall log law U / u_tau = ln(y u_tau / nu) / kappa + B
/// (kappa = 0.41, B = 5.2: Pope 2000, sec. 7.1), or of the viscous sublayer U = u_tau^2 y / nu
/// where that gives y+ = y u_tau / nu below 11 (the two meet near there). U, y > 0.
inline double friction_velocity(double U, double y, double nu) {
  constexpr double kappa = 0.41, B = 5.2, y_plus_sublayer = 11.0;
  const double laminar = std::sqrt(nu * U / y);
  if (laminar * y / nu < y_plus_sublayer) return laminar;
  double ut = U / 20.0;  // Newton on f = ut (ln(y ut / nu) / kappa + B) - U, increasing in ut
  for (int it = 0; it < 30; ++it) {
    const double l = std::log(y * ut / nu) / kappa + B;
    const double step = (ut * l - U) / (l + 1.0 / kappa);
    ut = std::max(0.5 * ut, ut - step);
    if (std::abs(step) < 1e-12 * ut) break;
  }
  return ut;
}

/// Wall function (off by default, Parameters::wall_function): the turbulent shear of a solid wall
/// on the fluid particle i next to it. The wall surface lies dp/2 in front of the nearest wall
/// particle (along the normal n, kernel-weighted from i's wall neighbours); a particle whose centre
/// is within dp of that surface (the first layer) carries the wall's stress tau = rho u_tau^2 over
/// its own wall length dp, i.e. the acceleration -u_tau^2 / dp along its tangential velocity
/// relative to the wall, with u_tau from the log law at y = its distance from the surface. Returns
/// the velocity change over dt, capped at the tangential velocity itself (friction cannot reverse
/// it). Zero for particles without wall neighbours or beyond the first layer.
template <int dim, class Field, class IsWall>
Vec<dim> wall_shear_velocity_change(const OperatorContext<dim>& c, std::size_t i, const Field& u, IsWall wall,
                                    double dp, double nu, double dt) {
  const std::uint32_t* nb = c.nb.neighbors(i);
  Vec<dim> nrm = Vec<dim>::Zero();
  std::uint32_t nearest = 0;
  double d_min = std::numeric_limits<double>::infinity();
  for (int k = 0; k < c.nb.count_small(i); ++k) {
    const std::uint32_t j = nb[k];
    if (!wall(j)) continue;
    const Vec<dim> r = c.x[i] - c.x[j];
    const double d = r.norm();
    nrm += c.w_small(d) * r;
    if (d < d_min) d_min = d, nearest = j;
  }
  if (!(nrm.squaredNorm() > 0)) return Vec<dim>::Zero();
  nrm.normalize();
  const double y = (c.x[i] - c.x[nearest]).dot(nrm) - 0.5 * dp;
  if (!(y > 1e-3 * dp) || y > dp) return Vec<dim>::Zero();
  Vec<dim> ut = u[i] - u[nearest];
  ut -= ut.dot(nrm) * nrm;
  const double U = ut.norm();
  if (!(U > 0)) return Vec<dim>::Zero();
  const double tau = friction_velocity(U, y, nu);
  return -std::min(dt * tau * tau / dp, U) / U * ut;
}

/// Eq. 6: Laplacian of a scalar or vector field (radius r_e,laplacian).
template <int dim, class Field, class Use = AllNeighbors>
auto laplacian(const OperatorContext<dim>& c, std::size_t i, const Field& phi, Use use = {}) {
  const std::uint32_t* nb = c.nb.neighbors(i);
  using T = std::decay_t<decltype(phi[i])>;  // double or Vec<dim>
  T acc = phi[i] * 0.0;
  for (int k = 0; k < c.nb.count_large(i); ++k) {
    const std::uint32_t j = nb[k];
    if (!use(j)) continue;
    acc += (phi[j] - phi[i]) * c.w_large((c.x[j] - c.x[i]).norm());
  }
  const T out = (2.0 * dim / (c.n0_large * c.lambda)) * acc;
  return out;
}

}  // namespace mpsfem::mps
