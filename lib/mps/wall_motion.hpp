#pragma once
// Prescribed rigid motions of a boundary group: a map from a particle's reference position to
// its position and velocity at time t. Velocities are the analytical time derivatives, so the
// PPE divergence source and the viscous term see the wall's true velocity.
#include <cmath>
#include <vector>

#include "core/time_series.hpp"
#include "core/vec.hpp"

namespace mpsfem::mps {

template <int dim> class Motion {
public:
  virtual ~Motion() = default;
  /// Position x [m] and velocity v [m/s] at time t [s] of the particle at x_ref at rest.
  virtual void state(double t, const Vec<dim>& x_ref, Vec<dim>& x, Vec<dim>& v) const = 0;
};

/// Translation along `direction` by d(t) = max(0, sum_k c_k t^k) for t in [t0, t1]; before t0 the
/// displacement is d(t0), after t1 it stays d(t1) (velocity 0 outside the interval or where the
/// clamp is active). Example: the lifted gate H_g(t) = -285.115 t^3 + 72.305 t^2 + 0.1463 t.
template <int dim> class PolynomialTranslation : public Motion<dim> {
public:
  PolynomialTranslation(std::vector<double> coefficients, Vec<dim> direction, double t0, double t1);
  void state(double t, const Vec<dim>& x_ref, Vec<dim>& x, Vec<dim>& v) const override;
  double displacement(double t) const;  // [m]
  double speed(double t) const;         // d'(t) [m/s]

private:
  std::vector<double> c_;
  Vec<dim> dir_;
  double t0_, t1_;
};

/// Translation along `direction` by a tabulated d(t), piecewise linear between the samples and held
/// at its first and last values outside them (a measured gate lift). The velocity is the slope of
/// the segment holding t (0 outside the table).
template <int dim> class TabulatedTranslation : public Motion<dim> {
public:
  TabulatedTranslation(TimeSeries d, Vec<dim> direction);
  void state(double t, const Vec<dim>& x_ref, Vec<dim>& x, Vec<dim>& v) const override;
  double displacement(double t) const { return d_.at(t); }  // [m]
  double speed(double t) const;                             // [m/s]

private:
  TimeSeries d_;
  Vec<dim> dir_;
};

/// Rotation theta(t) = theta0 sin(omega t) [rad] about `centre` (and, in 3D, the unit `axis`;
/// in 2D the rotation is in the plane, counter-clockwise positive). Rolling tank.
template <int dim> class SinusoidalRotation : public Motion<dim> {
public:
  SinusoidalRotation(double theta0, double omega, Vec<dim> centre, Vec<3> axis = Vec<3>(0, 0, 1));
  void state(double t, const Vec<dim>& x_ref, Vec<dim>& x, Vec<dim>& v) const override;
  double angle(double t) const { return theta0_ * std::sin(omega_ * t); }
  double angular_velocity(double t) const { return theta0_ * omega_ * std::cos(omega_ * t); }

private:
  double theta0_, omega_;  // [rad], [rad/s]
  Vec<dim> centre_;        // [m]
  Vec<3> axis_;
};

}  // namespace mpsfem::mps
