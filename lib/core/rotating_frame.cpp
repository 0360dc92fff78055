#include "core/rotating_frame.hpp"

#include <cmath>
#include <stdexcept>

namespace mpsfem {

RollState SineRoll::at(double t) const {
  const double s = std::sin(omega_ * t), c = std::cos(omega_ * t);
  return {theta0_ * s, theta0_ * omega_ * c, -theta0_ * omega_ * omega_ * s};
}

RollState RaisedCosineRoll::at(double t) const {
  const double s = std::sin(omega_ * t), c = std::cos(omega_ * t);
  return {0.5 * theta0_ * (1.0 - c), 0.5 * theta0_ * omega_ * s, 0.5 * theta0_ * omega_ * omega_ * c};
}

TabulatedRoll::TabulatedRoll(TimeSeries theta) : theta_(std::move(theta)) {
  const std::size_t n = theta_.size();
  if (n < 3) throw std::invalid_argument("TabulatedRoll: needs at least 3 samples");
  rate_.t = acceleration_.t = theta_.t;
  rate_.y.assign(n, 0.0);
  acceleration_.y.assign(n, 0.0);
  for (std::size_t k = 1; k + 1 < n; ++k) {
    const double h0 = theta_.t[k] - theta_.t[k - 1], h1 = theta_.t[k + 1] - theta_.t[k];
    if (!(h0 > 0 && h1 > 0)) throw std::invalid_argument("TabulatedRoll: times must increase");
    const double s0 = (theta_.y[k] - theta_.y[k - 1]) / h0, s1 = (theta_.y[k + 1] - theta_.y[k]) / h1;
    rate_.y[k] = (h1 * s0 + h0 * s1) / (h0 + h1);  // exact for a parabola on uneven spacing
    acceleration_.y[k] = 2.0 * (s1 - s0) / (h0 + h1);
  }
  // ends: one-sided, the neighbour's values
  rate_.y[0] = rate_.y[1], rate_.y[n - 1] = rate_.y[n - 2];
  acceleration_.y[0] = acceleration_.y[1], acceleration_.y[n - 1] = acceleration_.y[n - 2];
}

RollState TabulatedRoll::at(double t) const {
  if (t < theta_.t.front() || t > theta_.t.back()) return {theta_.at(t), 0.0, 0.0};
  return {theta_.at(t), rate_.at(t), acceleration_.at(t)};
}

template <int dim>
Vec<dim> RotatingFrame<dim>::body_acceleration(const RollState& s, const Vec<dim>& x, const Vec<dim>& v,
                                               bool with_gravity) const {
  constexpr int a = 0, b = dim - 1;  // the plane of the rotation
  const double c = std::cos(s.angle), sn = std::sin(s.angle);
  Vec<dim> f = Vec<dim>::Zero();
  if (with_gravity) {
    f = gravity_;  // R^T g: the in-plane part rotates back by theta
    f[a] = c * gravity_[a] + sn * gravity_[b];
    f[b] = -sn * gravity_[a] + c * gravity_[b];
  }
  const double ra = x[a] - centre_[a], rb = x[b] - centre_[b];
  const double w = s.rate, al = s.acceleration;
  // -alpha x r = alpha (r_b, -r_a); -omega x (omega x r) = omega^2 r; -2 omega x v = 2 omega (v_b, -v_a)
  f[a] += al * rb + w * w * ra + 2.0 * w * v[b];
  f[b] += -al * ra + w * w * rb - 2.0 * w * v[a];
  return f;
}

template <int dim>
Vec<dim> RotatingFrame<dim>::body_acceleration(const Vec<dim>& x, const Vec<dim>& v, double t, bool with_gravity) const {
  return body_acceleration(law_->at(t), x, v, with_gravity);
}

// x turned by `angle` about the centre, in the plane of the rotation
template <int dim> Vec<dim> RotatingFrame<dim>::rotated(const Vec<dim>& x, double angle) const {
  constexpr int a = 0, b = dim - 1;
  const double c = std::cos(angle), s = std::sin(angle);
  const double ra = x[a] - centre_[a], rb = x[b] - centre_[b];
  Vec<dim> y = x;
  y[a] = centre_[a] + c * ra - s * rb;
  y[b] = centre_[b] + s * ra + c * rb;
  return y;
}

template <int dim> Vec<dim> RotatingFrame<dim>::to_world(const Vec<dim>& x, double t) const {
  return rotated(x, law_->at(t).angle);
}

template <int dim> Vec<dim> RotatingFrame<dim>::to_frame(const Vec<dim>& x, double t) const {
  return rotated(x, -law_->at(t).angle);
}

template class RotatingFrame<2>;
template class RotatingFrame<3>;

}  // namespace mpsfem
